// Runaway tracking error: the odometry leaves the reference p_r (after the
// admittance, so compliant contact motion is not an error) and keeps going.
// Nominal tracking stays within 5 cm (README: RMSE 1-2 cm); a vehicle that
// cannot follow at all (thrust far off, a rotor failing, a wrong sign) drifts
// away at tens of cm/s.
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <optional>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class TrackingDetector {
 public:
  /// Beyond any error of a working controller (10x the nominal RMSE).
  static constexpr double kErrorM = 0.3;
  /// ...for this long: a gust or a magnet snap gives a short excursion.
  static constexpr double kSustainS = 1.0;
  /// At once: the cage (0.2 m) would be well past any planned clearance.
  static constexpr double kRunawayM = 0.6;

  void reset() { above_since_ = -1.0; }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    const double e = (s.tel->pose.position - s.p_reference).norm();
    if (e > kRunawayM) {
      return Fault{Detector::Tracking,
                   fmt::format("tracking error {:.2f} m > {:.2f} m", e, kRunawayM), s.t_s};
    }
    if (!(e > kErrorM)) {
      above_since_ = -1.0;
      return std::nullopt;
    }
    if (above_since_ < 0.0) above_since_ = s.t_s;
    if (s.t_s - above_since_ < kSustainS) return std::nullopt;
    return Fault{Detector::Tracking,
                 fmt::format("tracking error {:.2f} m above {:.2f} m for {:.1f} s", e, kErrorM,
                             s.t_s - above_since_),
                 s.t_s};
  }

 private:
  double above_since_ = -1.0;
};

}  // namespace aerondt::mission::supervisor
