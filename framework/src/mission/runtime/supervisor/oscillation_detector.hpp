// Growing oscillation or instability of the attitude, from the body rates and
// the attitude (IMU and odometry). A slower or later inner loop than the
// controller assumes (bandwidth below ~12 rad/s, +40 ms of latency) turns the
// tip-pinned vehicle into an oscillator whose amplitude grows until the cage
// strikes; the force estimate stays low, so no force guard sees it.
//
// The roll/pitch rate is summarised per window of kWindowS by its peak; the
// detector trips when kGrowingWindows windows in a row each grow by
// kGrowthRatio and the newest is above kGrowingRateRadps (an oscillation that
// builds up), or at once above kUnstableRateRadps or a tilt beyond the
// vehicle's max_tilt_rad + kTiltMarginRad (already unstable).
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <cmath>
#include <optional>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class OscillationDetector {
 public:
  /// 0.25 s holds one period of the 3-5 rad/s... 2-4 Hz oscillation seen when
  /// the inner loop is too slow, so each window carries one peak.
  static constexpr double kWindowS = 0.25;
  /// Nominal flight and contact (campaign, nominal.xml) stay below 0.5 rad/s.
  static constexpr double kGrowingRateRadps = 0.8;
  static constexpr double kGrowthRatio = 1.15;
  static constexpr int kGrowingWindows = 3;
  /// Far beyond anything a Table I trajectory asks (0.25 m/s^2 needs < 0.2 rad/s).
  static constexpr double kUnstableRateRadps = 2.5;
  static constexpr double kTiltMarginRad = 0.15;

  explicit OscillationDetector(double max_tilt_rad = 0.6) : max_tilt_rad_(max_tilt_rad) {}
  void reset() {
    window_start_s_ = -1.0;
    peak_ = 0.0;
    growing_ = 0;
    last_peak_ = 0.0;
  }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    const Eigen::Vector3d& w = s.tel->twist.angular_body;
    const double rate = std::hypot(w.x(), w.y());
    const Eigen::Vector3d z = s.tel->pose.orientation * Eigen::Vector3d::UnitZ();
    const double tilt = std::acos(std::clamp(z.z(), -1.0, 1.0));
    if (rate > kUnstableRateRadps) {
      return Fault{Detector::Oscillation,
                   fmt::format("roll/pitch rate {:.2f} rad/s > {:.2f} rad/s (unstable)", rate,
                               kUnstableRateRadps),
                   s.t_s};
    }
    if (tilt > max_tilt_rad_ + kTiltMarginRad) {
      return Fault{Detector::Oscillation,
                   fmt::format("tilt {:.2f} rad > {:.2f} rad (unstable)", tilt,
                               max_tilt_rad_ + kTiltMarginRad),
                   s.t_s};
    }
    if (window_start_s_ < 0.0) window_start_s_ = s.t_s;
    peak_ = std::max(peak_, rate);
    if (s.t_s - window_start_s_ < kWindowS) return std::nullopt;
    growing_ = peak_ > kGrowthRatio * last_peak_ && last_peak_ > 0.0 ? growing_ + 1 : 0;
    last_peak_ = peak_;
    const double peak = peak_;
    peak_ = 0.0;
    window_start_s_ = s.t_s;
    if (growing_ >= kGrowingWindows && peak > kGrowingRateRadps) {
      return Fault{Detector::Oscillation,
                   fmt::format("growing oscillation: roll/pitch rate peaks grew {} windows in a "
                               "row to {:.2f} rad/s (> {:.2f} rad/s)",
                               growing_, peak, kGrowingRateRadps),
                   s.t_s};
    }
    return std::nullopt;
  }

 private:
  double max_tilt_rad_;
  double window_start_s_ = -1.0;
  double peak_ = 0.0;
  double last_peak_ = 0.0;
  int growing_ = 0;
};

}  // namespace aerondt::mission::supervisor
