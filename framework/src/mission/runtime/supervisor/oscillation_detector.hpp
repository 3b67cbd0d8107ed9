// Growing oscillation or instability of the attitude, from the body rates and
// the attitude (IMU and odometry). A slower or later inner loop than the
// controller assumes (bandwidth below ~12 rad/s, +40 ms of latency) turns the
// vehicle into an oscillator whose amplitude grows until the cage strikes;
// the force estimate stays low, so no force guard sees it.
//
// The roll and pitch rates are each cut into half-cycles (between sign
// changes beyond a hysteresis of kHysteresisRadps); the detector trips when
// kGrowingHalfCycles half-cycles in a row, each shorter than kMaxHalfCycleS,
// have peaks that grow by kGrowthRatio and the newest is above
// kGrowingRateRadps: an oscillation that builds up. A single transient (the
// magnet letting go in Detach, a gust) rings down instead: its peaks shrink.
// It trips at once above kUnstableRateRadps or a tilt beyond the vehicle's
// max_tilt_rad + kTiltMarginRad (already unstable).
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class OscillationDetector {
 public:
  /// Rate noise (odometry and IMU) stays below this; smaller swings are no
  /// half-cycle.
  static constexpr double kHysteresisRadps = 0.2;
  /// A too-slow or late inner loop destabilises the position loop around its
  /// crossover, 4-5 rad/s (0.7 Hz, half-cycles of ~0.7 s, measured in the
  /// robustness campaign at bandwidth 9-12 rad/s); faster rings are the
  /// attitude loop's own. A half-cycle longer than this is a manoeuvre.
  static constexpr double kMaxHalfCycleS = 1.0;
  /// Four half-cycles growing in a row: a damped ring-down never does that.
  /// Three did, often, in turbulence x2: a probe bouncing on touch-down
  /// (contact made and lost 2-13 times in the last 3 s) and gusts rang up
  /// three peaks by chance (paper campaign, seeds 1-200: 20 targets ended by
  /// an oscillation fault, 14 of them bouncing, 3 before any contact; with
  /// four, 8 fewer targets failed, and over 1600 runs the unsafe runs went
  /// from 1 to 0). A position loop the inner loop destabilises grows on
  /// (30 % a period: SupervisorOscillation.GrowingRollOscillationTrips).
  static constexpr int kGrowingHalfCycles = 4;
  /// ... and one more while the probe presses (a contact phase, the force
  /// along the target normal above kPressingN within kPressingHoldS): a
  /// stiff, fast vehicle bouncing on the wall in turbulence x2 grew four
  /// peaks by chance (paper campaign, seeds 1 and 1001: 4 and 9 targets
  /// ended by it, none unsafe with five).
  /// The wall holds a pressing vehicle, and the contact runaway detector
  /// watches its tilt and yaw. Five in free flight came too late: the
  /// envelope's slowest corner struck the rods at 90 N
  /// (SupervisorFault.SlowInnerLoopOscillationEndsLandedAndSafe).
  static constexpr int kPressingExtraHalfCycles = 1;
  static constexpr double kPressingN = 0.5;
  static constexpr double kPressingHoldS = 1.0;
  static constexpr double kGrowthRatio = 1.1;
  /// Nominal flight and contact (campaign, nominal.xml) stay below 0.5 rad/s
  /// apart from release transients, which ring down.
  static constexpr double kGrowingRateRadps = 0.6;
  /// Far beyond anything a Table I trajectory asks (0.25 m/s^2 needs < 0.2 rad/s).
  static constexpr double kUnstableRateRadps = 2.5;
  static constexpr double kTiltMarginRad = 0.15;

  /// What counts as a growing oscillation. The defaults are the safety
  /// detector's; the runtime's gain check watches the same pattern much
  /// earlier (Thresholds::early()).
  struct Thresholds {
    double hysteresis_radps = kHysteresisRadps;
    double growing_rate_radps = kGrowingRateRadps;
    int growing_half_cycles = kGrowingHalfCycles;
    int pressing_extra_half_cycles = kPressingExtraHalfCycles;
    /// The early warning: half-cycles beyond 0.08 rad/s (4x the rate noise),
    /// 3 growing in a row, the newest above 0.2 rad/s (3-4 deg of swing at
    /// 0.7 Hz): the position loop has started to ring, long before the cage
    /// is in danger.
    static Thresholds early() {
      Thresholds t;
      t.hysteresis_radps = 0.08;
      t.growing_rate_radps = 0.2;
      t.growing_half_cycles = 3;
      t.pressing_extra_half_cycles = 0;
      return t;
    }
  };

  explicit OscillationDetector(double max_tilt_rad = 0.6) : max_tilt_rad_(max_tilt_rad) {}
  OscillationDetector(double max_tilt_rad, Thresholds th) : max_tilt_rad_(max_tilt_rad), th_(th) {}
  void reset() {
    axes_ = {};
    pressed_s_.reset();
  }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    const Eigen::Vector3d& w = s.tel->twist.angular_body;
    const double rate = std::hypot(w.x(), w.y());
    const double tilt = tiltRad(*s.tel);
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
    Thresholds th = th_;
    if (pressing(s)) th.growing_half_cycles += th.pressing_extra_half_cycles;
    for (int a = 0; a < 2; ++a) {
      if (auto f = axes_[static_cast<std::size_t>(a)].update(w[a], s.t_s, a == 0 ? "roll" : "pitch", th))
        return f;
    }
    return std::nullopt;
  }

 private:
  struct Axis {
    int sign = 0;          ///< side of the current half-cycle (0: none yet)
    double peak = 0.0;     ///< its peak |rate|
    double start_s = 0.0;
    double last_peak = 0.0;
    int growing = 0;

    std::optional<Fault> update(double r, double t, const char* name, const Thresholds& th) {
      const int side = r > th.hysteresis_radps ? 1 : (r < -th.hysteresis_radps ? -1 : 0);
      if (sign == 0) {
        if (side != 0) {
          sign = side;
          peak = std::abs(r);
          start_s = t;
        }
        return std::nullopt;
      }
      if (t - start_s > kMaxHalfCycleS) {  // too slow to be an oscillation
        growing = 0;
        last_peak = 0.0;
        sign = side;
        peak = std::abs(r);
        start_s = t;
        return std::nullopt;
      }
      if (side == 0 || side == sign) {
        peak = std::max(peak, std::abs(r));
        return std::nullopt;
      }
      // The rate crossed over: the half-cycle is complete.
      growing = last_peak > 0.0 && peak > kGrowthRatio * last_peak ? growing + 1 : 0;
      last_peak = peak;
      const double closed = peak;
      sign = side;
      peak = std::abs(r);
      start_s = t;
      if (growing >= th.growing_half_cycles && closed > th.growing_rate_radps) {
        return Fault{Detector::Oscillation,
                     fmt::format("growing oscillation: {} rate peaks grew {} half-cycles in a "
                                 "row to {:.2f} rad/s (> {:.2f} rad/s)",
                                 name, growing, closed, th.growing_rate_radps),
                     t};
      }
      return std::nullopt;
    }
  };
  /// In a contact phase and pressed within kPressingHoldS (a bouncing probe
  /// leaves the wall between the peaks it rings up).
  [[nodiscard]] bool pressing(const Sample& s) {
    if (!contactWanted(s) || !s.has_target) {
      pressed_s_.reset();
      return false;
    }
    if (s.target_normal.dot(s.force_est_world) > kPressingN) pressed_s_ = s.t_s;
    return pressed_s_ && s.t_s - *pressed_s_ <= kPressingHoldS;
  }
  std::optional<double> pressed_s_;
  double max_tilt_rad_;
  Thresholds th_;
  std::array<Axis, 2> axes_{};
};

}  // namespace aerondt::mission::supervisor
