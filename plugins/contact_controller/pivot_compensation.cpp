#include "pivot_compensation.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace aerondt::contact_controller {

void PivotCompensator::configure(const PivotConfig& cfg) {
  cfg_ = cfg;
  hp_k_ = cfg_.highpass_hz > 0.0 ? 1.0 - std::exp(-2.0 * M_PI * cfg_.highpass_hz * cfg_.dt_s) : 0.0;
  tip_k_ = 1.0 - std::exp(-cfg_.dt_s / kTipTimeConstantS);
  reset();
}

void PivotCompensator::reset() {
  a_lp_ = 0.0;
  primed_ = false;
  engagement_ = 0.0;
  pinned_ = true;
  tracking_ = false;
}

Eigen::Vector3d PivotCompensator::pinnedAcceleration(const Eigen::Matrix3d& attitude,
                                                     const Eigen::Vector3d& omega_body,
                                                     const Eigen::Vector3d& thrust_cmd_world,
                                                     const Eigen::Vector3d& tip_body) const {
  const double tn = thrust_cmd_world.norm();
  if (!(tn > 1e-6) || !thrust_cmd_world.allFinite() || !attitude.allFinite() ||
      !omega_body.allFinite() || !tip_body.allFinite()) {
    return Eigen::Vector3d::Zero();
  }
  // The attitude the inner loop turns to: thrust along the command, heading
  // kept (the yaw loop is not modelled: its acceleration is left out below).
  const Eigen::Vector3d b3 = thrust_cmd_world / tn;
  const double yaw = std::atan2(attitude(1, 0), attitude(0, 0));
  const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d b2u = b3.cross(heading);
  if (!(b2u.norm() > 1e-6)) return Eigen::Vector3d::Zero();
  Eigen::Matrix3d rc;
  rc.col(1) = b2u.normalized();
  rc.col(0) = rc.col(1).cross(b3);
  rc.col(2) = b3;
  // Geometric attitude error e_R = vee(R_c^T R - R^T R_c) / 2 and the second
  // order law of the inner loop.
  const Eigen::Matrix3d e = 0.5 * (rc.transpose() * attitude - attitude.transpose() * rc);
  const Eigen::Vector3d e_r(e(2, 1), e(0, 2), e(1, 0));
  const double wn = cfg_.bandwidth_radps;
  Eigen::Vector3d alpha = -wn * wn * e_r - 2.0 * cfg_.damping * wn * omega_body;
  alpha.z() = 0.0;
  return -(attitude * alpha.cross(tip_body));
}

Eigen::Vector3d PivotCompensator::update(const Eigen::Matrix3d& attitude,
                                         const Eigen::Vector3d& omega_body,
                                         const Eigen::Vector3d& thrust_cmd_world,
                                         const Eigen::Vector3d& tip_body, double push_n,
                                         const Eigen::Vector3d& position_world) {
  if (!(cfg_.gain > 0.0)) return Eigen::Vector3d::Zero();
  const double a = pinnedAcceleration(attitude, omega_body, thrust_cmd_world, tip_body).z();
  // High-pass: the filter runs whether engaged or not, so engaging starts
  // from the current steady value without a step.
  if (!primed_) {
    a_lp_ = a;
    primed_ = true;
  }
  a_lp_ += hp_k_ * (a - a_lp_);
  const double ramp = std::max(cfg_.engage_ramp_n, 1e-9);
  const double by_force =
      std::isfinite(push_n) ? std::clamp((push_n - cfg_.engage_force_n) / ramp, 0.0, 1.0) : 0.0;
  // Pinned? The tip (odometry) from where the push engaged, across the probe.
  const Eigen::Vector3d tip = position_world + attitude * tip_body;
  if (by_force <= 0.0 || !tip.allFinite()) {
    pinned_ = true;
    tracking_ = false;
  } else if (!tracking_) {
    tracking_ = true;
    tip0_ = tip;
    tip_lp_ = tip;
  } else {
    tip_lp_ += tip_k_ * (tip - tip_lp_);
    const Eigen::Vector3d u = (attitude * tip_body).normalized();
    const Eigen::Vector3d d = tip_lp_ - tip0_;
    if ((d - u.dot(d) * u).norm() > cfg_.release_slip_m) pinned_ = false;
  }
  engagement_ = pinned_ ? by_force : 0.0;
  double out = cfg_.gain * engagement_ * (a - a_lp_);
  if (cfg_.max_accel_mps2 > 0.0) out = std::clamp(out, -cfg_.max_accel_mps2, cfg_.max_accel_mps2);
  return std::isfinite(out) ? Eigen::Vector3d(0.0, 0.0, out) : Eigen::Vector3d::Zero();
}

}  // namespace aerondt::contact_controller
