#include "pd_controller.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::contact_controller {

StateLead tiltLead(const Telemetry& tel, const ReferenceState& ref, double thrust_accel_mps2,
                    double lead_s, const Eigen::Vector3d& external_accel) {
  StateLead out;
  if (!(lead_s > 0.0) || !std::isfinite(lead_s)) return out;
  const Eigen::Vector3d b3 = tel.pose.orientation.normalized() * Eigen::Vector3d::UnitZ();
  if (!b3.allFinite() || !(b3.z() > 0.1)) return out;
  const double thrust = thrust_accel_mps2 > 0.0 ? thrust_accel_mps2 : kGravity / b3.z();
  // Horizontal differences, vehicle minus reference.
  const Eigen::Vector2d da =
      thrust * b3.head<2>() + external_accel.head<2>() - ref.acceleration.head<2>();
  const Eigen::Vector2d dv = tel.twist.linear_world.head<2>() - ref.velocity.head<2>();
  if (!da.allFinite() || !dv.allFinite()) return out;
  out.velocity.head<2>() = lead_s * da;
  out.position.head<2>() = lead_s * dv + 0.5 * lead_s * lead_s * da;
  return out;
}

Setpoint pdSetpoint(const PdConfig& cfg, const ReferenceState& ref, const Telemetry& tel,
                    const Eigen::Vector3d& f_hat, double mass_kg,
                    const Eigen::Vector3d& integral_accel, const StateLead& lead) {
  Setpoint sp;
  sp.t_s = tel.t_s;
  const Eigen::Vector3d p = tel.pose.position + lead.position;
  const Eigen::Vector3d v = tel.twist.linear_world + lead.velocity;
  Eigen::Vector3d a = ref.acceleration + cfg.kp.cwiseProduct(ref.position - p) +
                      cfg.kv.cwiseProduct(ref.velocity - v) - f_hat / mass_kg + integral_accel;
  if (!a.allFinite()) a.setZero();  // bad telemetry: hover thrust, no tilt
  const double an = a.norm();
  if (an > cfg.max_accel_mps2) a *= cfg.max_accel_mps2 / an;

  Eigen::Vector3d thrust = a + Eigen::Vector3d(0, 0, kGravity);
  thrust.z() = std::max(thrust.z(), cfg.min_thrust_accel_mps2);
  // Tilt limit: keep the vertical part (altitude first), shorten the horizontal.
  const double h = thrust.head<2>().norm();
  const double h_max = std::tan(cfg.max_tilt_rad) * thrust.z();
  if (h > h_max && h > 0.0) thrust.head<2>() *= h_max / h;
  sp.thrust_acceleration_world = thrust;

  const double yaw = tel.pose.yaw_rad();
  double rate = ref.yaw_rate_radps + cfg.k_yaw * std::remainder(ref.yaw_rad - yaw, 2.0 * M_PI);
  if (!std::isfinite(rate)) rate = 0.0;
  sp.yaw_rate_radps = std::clamp(rate, -cfg.max_yaw_rate_radps, cfg.max_yaw_rate_radps);
  return sp;
}

}  // namespace aerondt::contact_controller
