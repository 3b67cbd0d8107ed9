// Gain schedule from the identified inner loop (issue 17): the position
// loop's gains are chosen for the vehicle the controller actually flies.
//
// The candidates run from Table I (the paper's gains, tuned to a 14 rad/s,
// 20 ms inner loop) down to the robust gains (crossover ~3.5 rad/s) in
// steps of a quarter; the schedule flies the highest whose phase margin on
// the identified model (plus the position feedback's own age) is at least
// min_phase_margin_deg. Every candidate carries the robust integral gain
// (free flight only, frozen in contact), so a mass or thrust-model error
// leaves no steady offset. When even the robust gains keep less than
// refuse_phase_margin_deg, the vehicle is outside what this controller can
// fly in contact and contact is refused; it then flies home and lands on
// the robust gains softened until the margin holds (down to kMinSoftScale). The pivot compensation, which feeds
// the inner loop's attitude law forward and so needs it prompt, stays on
// only when the identified inner loop lags at most pivot_max_lag_deg at
// kPivotRockRadps, the frequency a vehicle pinned at its probe tip rocks at
// (the phase there, not the fitted delay alone: a faster loop behind a
// longer dead time fits the same recording about as well); it then uses the
// identified bandwidth and damping. A fit that explains less than
// min_r2 of the tilt is not trusted: the robust gains, no pivot compensation.
#pragma once

#include "aerondt/calibration/inner_loop.hpp"

#include <Eigen/Core>

#include <string>

namespace aerondt::contact_controller {

struct Gains {
  Eigen::Vector3d kp = Eigen::Vector3d::Zero();
  Eigen::Vector3d kv = Eigen::Vector3d::Zero();
  Eigen::Vector3d ki = Eigen::Vector3d::Zero();
};

struct ScheduleConfig {
  double min_phase_margin_deg = 0.0;
  double refuse_phase_margin_deg = 0.0;
  double min_r2 = 0.0;
  double pivot_max_lag_deg = 0.0;
  double feedback_delay_s = 0.0;  ///< position feedback age beyond the tilt's
};

/// The pinned vehicle's rocking frequency (7.7x the free pitch inertia:
/// ~14 / 2.8 rad/s on the Elios 3 class).
inline constexpr double kPivotRockRadps = 5.0;

/// Softest horizontal bandwidth, relative to the robust gains', that a
/// vehicle refused contact flies home and lands on.
inline constexpr double kMinSoftScale = 0.55;

struct GainChoice {
  Gains gains;
  double share = 0.0;  ///< 1 = Table I, 0 = robust
  double scale = 1.0;  ///< < 1: the robust gains softened (contact refused: free flight only)
  calibration::LoopMargins margins;
  bool pivot = false;
  double lag_deg = 0.0;  ///< calibration::innerLoopLagDeg at kPivotRockRadps
  bool contact_allowed = true;
  std::string refusal;
  std::string label;  ///< e.g. "0.75 Table I (kp 12 12 18, kv 3.8 3.8 7.4)"
};

/// The robust gains with the horizontal loop's bandwidth scaled by `scale`
/// (kp by its square, kv by it, ki by its cube: the same damping and
/// integral share); the vertical loop, which does not go through the
/// attitude, keeps them.
[[nodiscard]] Gains softenedGains(const Gains& robust, double scale);

/// The supervisor's robust mode (an oscillation fault) on a vehicle whose
/// schedule already flies the robust gains: their bandwidth x this (phase
/// margin +10-16 deg over the envelope's loops) for the back-off, the hold
/// and the landing; never at a surface.
inline constexpr double kRobustModeScale = 0.7;

[[nodiscard]] GainChoice scheduleGains(const calibration::InnerLoopFit& fit, const Gains& table,
                                       const Gains& robust, const ScheduleConfig& cfg);

}  // namespace aerondt::contact_controller
