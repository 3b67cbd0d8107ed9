#include "aerondt/sim/dynamics.hpp"

#include "aerondt/core/types.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::sim {

Eigen::Vector3d VehicleDynamics::rotorPosition(const VehicleParams& p, int i) {
  // X layout: 0 front-left, 1 rear-left, 2 rear-right, 3 front-right.
  const double a = M_PI / 4.0 + M_PI / 2.0 * i;
  return {p.arm_length_m * std::cos(a), p.arm_length_m * std::sin(a), 0.0};
}

VehicleDynamics::VehicleDynamics(const VehicleParams& p, double mass_kg)
    : p_(p), mass_(mass_kg), inertia_(p.inertia_xx_kgm2, p.inertia_yy_kgm2, p.inertia_zz_kgm2) {
  for (int i = 0; i < 4; ++i) rotor_pos_[static_cast<std::size_t>(i)] = rotorPosition(p, i);
  omega_.fill(std::sqrt(mass_ * kGravity / (4.0 * p.thrust_coefficient)));
}

double VehicleDynamics::totalThrust() const {
  double t = 0;
  for (double w : omega_) t += p_.thrust_coefficient * w * std::abs(w);
  return t;
}

VehicleDynamics::Deriv VehicleDynamics::derivative(const BodyState& s, const Eigen::Vector3d& wind,
                                                   const Eigen::Vector3d& f_ext,
                                                   const Eigen::Vector3d& tau_body) const {
  Deriv d;
  const Eigen::Matrix3d R = s.q.toRotationMatrix();
  const Eigen::Vector3d v_air = s.v - wind;
  const Eigen::Vector3d drag =
      -p_.drag_linear_nspm * v_air - p_.drag_quadratic_ns2pm2 * v_air.norm() * v_air;
  d.dp = s.v;
  d.dv = (R.col(2) * thrust_ + drag + f_ext) / mass_ - Eigen::Vector3d(0, 0, kGravity);
  const Eigen::Vector3d Jw = inertia_.cwiseProduct(s.w);
  const Eigen::Vector3d tau = rotor_torque_ + tau_body - p_.drag_angular_nmspr * s.w - s.w.cross(Jw);
  d.dw = tau.cwiseQuotient(inertia_);
  const Eigen::Quaterniond wq(0, s.w.x(), s.w.y(), s.w.z());
  d.dq.coeffs() = 0.5 * (s.q * wq).coeffs();
  return d;
}

void VehicleDynamics::step(double dt, const std::array<double, 4>& cmd,
                           const Eigen::Vector3d& wind, const Eigen::Vector3d& f_ext,
                           const Eigen::Vector3d& tau_ext_body) {
  // Motors: exact first-order response over the step, then clamp.
  thrust_ = 0.0;
  rotor_torque_.setZero();
  for (std::size_t i = 0; i < 4; ++i) {
    const double c = std::clamp(cmd[i], p_.rotor_speed_min_radps, p_.rotor_speed_max_radps);
    const double tau = c > omega_[i] ? p_.motor_tau_up_s : p_.motor_tau_down_s;
    const double w_old = omega_[i];
    omega_[i] = c + (w_old - c) * std::exp(-dt / tau);
    // Thrust over the step uses the mean of the two speeds (trapezoid).
    const double w = 0.5 * (w_old + omega_[i]);
    const double f = p_.thrust_coefficient * w * w;
    thrust_ += f;
    rotor_torque_ += rotor_pos_[i].cross(Eigen::Vector3d(0, 0, f));
    rotor_torque_.z() += -rotorDirection(static_cast<int>(i)) * p_.moment_constant_m * f;
  }
  const BodyState x0 = x_;
  auto add = [](const BodyState& s, const Deriv& k, double h) {
    BodyState r;
    r.p = s.p + h * k.dp;
    r.v = s.v + h * k.dv;
    r.w = s.w + h * k.dw;
    r.q.coeffs() = s.q.coeffs() + h * k.dq.coeffs();
    r.q.normalize();
    return r;
  };
  const Deriv k1 = derivative(x0, wind, f_ext, tau_ext_body);
  const Deriv k2 = derivative(add(x0, k1, 0.5 * dt), wind, f_ext, tau_ext_body);
  const Deriv k3 = derivative(add(x0, k2, 0.5 * dt), wind, f_ext, tau_ext_body);
  const Deriv k4 = derivative(add(x0, k3, dt), wind, f_ext, tau_ext_body);
  const double h6 = dt / 6.0;
  x_.p = x0.p + h6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
  x_.v = x0.v + h6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
  x_.w = x0.w + h6 * (k1.dw + 2 * k2.dw + 2 * k3.dw + k4.dw);
  x_.q.coeffs() = x0.q.coeffs() + h6 * (k1.dq.coeffs() + 2 * k2.dq.coeffs() +
                                        2 * k3.dq.coeffs() + k4.dq.coeffs());
  x_.q.normalize();
  accel_ = (x_.v - x0.v) / dt;
}

}  // namespace aerondt::sim
