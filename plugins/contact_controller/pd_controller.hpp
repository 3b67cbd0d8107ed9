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

/// Pure function of its inputs; no allocation, no throw. `integral_accel`
/// (Ki times the integrated position error, already limited) is added to the
/// commanded acceleration.
[[nodiscard]] Setpoint pdSetpoint(const PdConfig& cfg, const ReferenceState& ref,
                                  const Telemetry& tel, const Eigen::Vector3d& force_feedforward_n,
                                  double mass_kg,
                                  const Eigen::Vector3d& integral_accel = Eigen::Vector3d::Zero());

}  // namespace aerondt::contact_controller
