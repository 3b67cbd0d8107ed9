// PD pose controller, the paper's Eq. (5) and (6):
//   a_cmd = a_r + Kp (p_r - p) + Kv (v_r - v) + g e3 - f_hat / m
//   yaw_rate_cmd = yaw_rate_r + K_psi (psi_r - psi)
// with command limits: |a_cmd - g e3| <= max_accel, a vertical thrust floor,
// and the vehicle's tilt limit; |yaw_rate_cmd| <= max_yaw_rate. The yaw
// error is wrapped to (-pi, pi] so a reference across +-pi turns the short way.
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/trajectory/reference.hpp"

#include <Eigen/Core>

namespace aerondt::contact_controller {

struct PdConfig {
  Eigen::Vector3d kp = Eigen::Vector3d(14, 14, 20);  ///< Table I, 1/s^2
  Eigen::Vector3d kv = Eigen::Vector3d(4, 4, 8);     ///< Table I, 1/s
  double k_yaw = 3.0;                                ///< Table I, 1/s
  double max_accel_mps2 = 5.0;
  double min_thrust_accel_mps2 = 0.3 * kGravity;
  double max_tilt_rad = 0.6;
  double max_yaw_rate_radps = 1.0;
  Eigen::Vector3d ki = Eigen::Vector3d::Zero();  ///< integral gain, 1/s^3 (not in the paper)
  double integral_limit_mps2 = 1.5;              ///< |Ki * integral| per axis
};

/// The error `lead_s` ahead (not in the paper): the PD compares the state
/// the vehicle will have, p + v T + a T^2 / 2 and v + a T, with the
/// reference's then, p_r + v_r T + a_r T^2 / 2 and v_r + a_r T,
/// horizontally; a is the acceleration the measured tilt gives at the
/// commanded collective plus the external force's. The inner loop (latency,
/// motors, attitude loop: ~0.1 s identified over the robustness envelope)
/// delivers a command that late; feeding back the error it will leave adds
/// the phase the lag takes (the robust gains on the envelope's identified
/// loops, linear model: phase margin p50 25 -> 46 deg, p5 12 -> 32 deg at
/// 0.1 s). Returned as what to add to the odometry's position and velocity.
struct StateLead {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};
/// `thrust_accel_mps2`: the collective (|thrust acceleration|) commanded last;
/// <= 0 takes the one that holds the weight at this tilt. Zero lead for a
/// lead <= 0, a tilt beyond the horizon or anything not finite.
[[nodiscard]] StateLead tiltLead(const Telemetry& tel, const ReferenceState& ref,
                                 double thrust_accel_mps2, double lead_s,
                                 const Eigen::Vector3d& external_accel = Eigen::Vector3d::Zero());

/// Pure function of its inputs; no allocation, no throw. `integral_accel`
/// (Ki times the integrated position error, already limited) is added to the
/// commanded acceleration; `lead` to the odometry state fed back.
[[nodiscard]] Setpoint pdSetpoint(const PdConfig& cfg, const ReferenceState& ref,
                                  const Telemetry& tel, const Eigen::Vector3d& force_feedforward_n,
                                  double mass_kg,
                                  const Eigen::Vector3d& integral_accel = Eigen::Vector3d::Zero(),
                                  const StateLead& lead = {});

}  // namespace aerondt::contact_controller
