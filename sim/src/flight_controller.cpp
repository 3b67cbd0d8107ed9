#include "aerondt/sim/flight_controller.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace aerondt::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;

double wrapPi(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a < -M_PI) a += 2 * M_PI;
  return a;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& S) { return {S(2, 1), S(0, 2), S(1, 0)}; }
}  // namespace

FlightController::FlightController(const VehicleParams& p) : p_(p) {
  cf_est_ = p.thrust_coefficient * (1.0 + p.fc_thrust_model_error);
  // Allocation [T; tau] = A f, rows: thrust, roll, pitch, yaw.
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = VehicleDynamics::rotorPosition(p, i);
    A(0, i) = 1.0;
    A(1, i) = r.y();
    A(2, i) = -r.x();
    A(3, i) = -VehicleDynamics::rotorDirection(i) * p.moment_constant_m;
  }
  mix_inv_ = A.inverse();
}

void FlightController::receive(const Setpoint& sp, double t_s) {
  if (!sp.thrust_acceleration_world.allFinite() || !std::isfinite(sp.yaw_rate_radps)) return;
  if (size_ == kQueue) {  // drop the oldest rather than allocate
    head_ = (head_ + 1) % kQueue;
    --size_;
  }
  queue_[static_cast<std::size_t>((head_ + size_) % kQueue)] = Pending{sp, t_s};
  ++size_;
}

std::array<double, 4> FlightController::update(double t_s, double dt, const BodyState& x) {
  while (size_ > 0 && queue_[static_cast<std::size_t>(head_)].arrival_s + p_.fc_latency_s <= t_s + 1e-9) {
    active_ = queue_[static_cast<std::size_t>(head_)].sp;
    head_ = (head_ + 1) % kQueue;
    --size_;
  }
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  if (!yaw_init_) {
    yaw_ref_ = yaw;
    yaw_init_ = true;
  }
  const double yaw_rate = std::clamp(active_.yaw_rate_radps, -p_.fc_max_yaw_rate_radps,
                                     p_.fc_max_yaw_rate_radps);
  yaw_ref_ = wrapPi(yaw_ref_ + yaw_rate * dt);
  // Anti-windup: the reference never runs more than 0.5 rad ahead (blocked yaw).
  const double ahead = wrapPi(yaw_ref_ - yaw);
  if (std::abs(ahead) > 0.5) yaw_ref_ = wrapPi(yaw + std::copysign(0.5, ahead));

  // Thrust direction with the tilt limit.
  Eigen::Vector3d a = active_.thrust_acceleration_world;
  if (a.z() < 0.1 * kGravity) a.z() = 0.1 * kGravity;  // never command a flip
  Eigen::Vector3d z_des = a.normalized();
  const double max_tilt = p_.fc_max_tilt_deg * kDeg;
  const double tilt = std::acos(std::clamp(z_des.z(), -1.0, 1.0));
  if (tilt > max_tilt) {
    const Eigen::Vector2d h = z_des.head<2>().normalized();
    z_des = Eigen::Vector3d(h.x() * std::sin(max_tilt), h.y() * std::sin(max_tilt), std::cos(max_tilt));
  }
  const Eigen::Vector3d x_c(std::cos(yaw_ref_), std::sin(yaw_ref_), 0.0);
  const Eigen::Vector3d y_des = z_des.cross(x_c).normalized();
  const Eigen::Vector3d x_des = y_des.cross(z_des);
  R_des_.col(0) = x_des;
  R_des_.col(1) = y_des;
  R_des_.col(2) = z_des;

  // Attitude PD on SO(3): second-order closed loop with the given bandwidth.
  const Eigen::Vector3d e_R = 0.5 * vee(R_des_.transpose() * R - R.transpose() * R_des_);
  const Eigen::Vector3d w_des(0, 0, yaw_rate);
  const Eigen::Vector3d e_w = x.w - R.transpose() * R_des_ * w_des;
  const double wn = p_.fc_attitude_bandwidth_radps, wy = p_.fc_yaw_bandwidth_radps;
  const double z = p_.fc_attitude_damping;
  const Eigen::Vector3d J(p_.inertia_xx_kgm2, p_.inertia_yy_kgm2, p_.inertia_zz_kgm2);
  const Eigen::Vector3d kR(wn * wn, wn * wn, wy * wy), kw(2 * z * wn, 2 * z * wn, 2 * z * wy);
  // Integral action (anti-windup clamp) against steady moments, e.g. the
  // contact force acting at the probe tip.
  e_int_ = (e_int_ + e_R * dt).cwiseMax(-0.1).cwiseMin(0.1);
  const Eigen::Vector3d ki = p_.fc_attitude_integral_rate * kR;
  const Eigen::Vector3d tau =
      J.cwiseProduct(-kR.cwiseProduct(e_R) - kw.cwiseProduct(e_w) - ki.cwiseProduct(e_int_)) +
      x.w.cross(J.cwiseProduct(x.w));

  // Collective thrust from the FC's own mass along the current body z.
  const double thrust = std::max(0.0, p_.mass_kg * active_.thrust_acceleration_world.dot(R.col(2)));
  const Eigen::Vector4d f = mix_inv_ * Eigen::Vector4d(thrust, tau.x(), tau.y(), tau.z());
  std::array<double, 4> cmd{};
  saturated_ = false;
  const double f_min = cf_est_ * p_.rotor_speed_min_radps * p_.rotor_speed_min_radps;
  const double f_max = cf_est_ * p_.rotor_speed_max_radps * p_.rotor_speed_max_radps;
  for (int i = 0; i < 4; ++i) {
    double fi = f(i);
    if (fi < f_min || fi > f_max) saturated_ = true;
    fi = std::clamp(fi, f_min, f_max);
    cmd[static_cast<std::size_t>(i)] = std::sqrt(fi / cf_est_);
  }
  return cmd;
}

}  // namespace aerondt::sim
