// Sustained overforce: the force estimate above the mission's MaxForce for
// longer than kSustainS, in any phase (the MaxForce guard only watches while a
// step runs, and trips on a single sample; this one also watches the
// back-off, the release and the way home; not the landing, where the ground
// carries the vehicle).
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <optional>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class OverforceDetector {
 public:
  /// The ground-truth verdict allows 50 ms above MaxForce; the estimate lags
  /// the truth by its 0.13 s observer, so act within 40 ms of the estimate
  /// crossing.
  static constexpr double kSustainS = 0.04;

  void reset() { above_since_ = -1.0; }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    const double f = s.force_est_world.norm();
    // Landing: the ground carries the vehicle, which the estimate sees as
    // a large external force; that is the point of landing, not a fault.
    if (s.state == InspectionState::Land || !(f > s.force_limit_n)) {
      above_since_ = -1.0;
      return std::nullopt;
    }
    if (above_since_ < 0.0) above_since_ = s.t_s;
    if (s.t_s - above_since_ < kSustainS) return std::nullopt;
    return Fault{Detector::Overforce,
                 fmt::format("force estimate {:.1f} N above MaxForce {:.1f} N for {:.2f} s", f,
                             s.force_limit_n, s.t_s - above_since_),
                 s.t_s};
  }

 private:
  double above_since_ = -1.0;
};

}  // namespace aerondt::mission::supervisor
