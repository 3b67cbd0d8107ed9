// Loop margins of the position PD(+I) against an identified inner loop, and the
// gains scheduled from them. The outer loop sees, per horizontal axis,
//   L(s) = (kv s^2 + kp s + ki) / s^3 * wn^2 / (s^2 + 2 zeta wn s + wn^2) * e^{-sT}
// (thrust-direction command -> attitude as a second-order response, tilt ->
// horizontal acceleration, T = latency + odometry age + half a PD period) and
// vertically the same without the attitude response. Table I's gains have a
// phase margin of ~8 deg on the nominal vehicle (14 rad/s, 0.8, ~50 ms) and
// none at 11 rad/s or +40 ms, which is where the simulator starts to
// oscillate; the schedule scales them down until the margin is met.
#pragma once

#include <Eigen/Core>

namespace aerondt::contact_controller {

/// The inner loop as the controller identified (or was told) it.
struct InnerLoopModel {
  double bandwidth_radps = 14.0;
  double damping = 0.8;
  double delay_s = 0.05;  ///< setpoint to measured attitude, odometry age included
};

struct LoopMargins {
  double phase_margin_deg = 0.0;
  double gain_margin_db = 0.0;   ///< +inf-like (99) when the phase never crosses -180
  double crossover_radps = 0.0;
};

/// Pure; ~400 frequency points, no allocation. `attitude` false: the vertical
/// loop (no attitude response in the path).
[[nodiscard]] LoopMargins loopMargins(double kp, double kv, double ki, const InnerLoopModel& m,
                                      bool attitude);

struct ScheduleConfig {
  Eigen::Vector3d kp_max = Eigen::Vector3d(14, 14, 20);  ///< Table I (alpha = 1)
  Eigen::Vector3d kv_max = Eigen::Vector3d(4, 4, 8);
  double keep_table_margin_deg = 5.0;    ///< Table I kept while its margin is at least this
  double target_margin_deg = 15.0;       ///< otherwise the largest scale with this margin
  double target_margin_z_deg = 25.0;     ///< vertical loop
  double integral_fraction = 0.03;       ///< ki = fraction * kp * crossover (phase cost ~2 deg)
  double min_scale = 0.15;
};

struct ScheduledGains {
  Eigen::Vector3d kp, kv, ki;
  LoopMargins xy, z;
  double scale_xy = 1.0, scale_z = 1.0;  ///< kp = scale^2 kp_max, kv = sqrt(scale) kv_max
};

/// Not a hot method (a few hundred margin evaluations).
[[nodiscard]] ScheduledGains scheduleGains(const ScheduleConfig& cfg, const InnerLoopModel& m,
                                           bool integral);

}  // namespace aerondt::contact_controller
