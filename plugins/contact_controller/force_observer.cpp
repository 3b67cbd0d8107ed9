#include "force_observer.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::contact_controller {
namespace {
Eigen::Vector3d clampNorm(const Eigen::Vector3d& v, double max) {
  const double n = v.norm();
  return (n > max && n > 0.0) ? Eigen::Vector3d(v * (max / n)) : v;
}
}  // namespace

Eigen::Vector3d rotorForceBody(double c_f, const std::array<double, 4>& w,
                               const std::array<Eigen::Vector3d, 4>& axes) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < 4; ++i) f += (std::abs(w[i]) * w[i]) * axes[i];
  return c_f * f;
}

void ForceObserver::configure(const ObserverConfig& cfg) {
  cfg_ = cfg;
  discretize();
  reset();
}

void ForceObserver::discretize() {
  for (int i = 0; i < 3; ++i) alpha_(i) = std::exp(-cfg_.gain(i) * cfg_.dt_s);
  beta_ = std::exp(-cfg_.cutoff_radps * cfg_.dt_s);
}

void ForceObserver::setBandwidth(const Eigen::Vector3d& gain, double cutoff_radps) {
  if (!gain.allFinite() || !(gain.minCoeff() > 0.0) || !(cutoff_radps > 0.0)) return;
  cfg_.gain = gain;
  cfg_.cutoff_radps = cutoff_radps;
  discretize();
}

void ForceObserver::reset() {
  observer_.setZero();
  filtered_.setZero();
  estimate_ = clampNorm(-bias_, cfg_.saturation_n);
}

void ForceObserver::forget() {
  observer_ = bias_;
  filtered_ = bias_;
  estimate_.setZero();
}

void ForceObserver::update(const Telemetry& tel) {
  // Without a thrust model the estimate would be the whole weight: report
  // nothing rather than a 20 N phantom that the PD would feed forward.
  if ((!cfg_.commanded_thrust && !(cfg_.thrust_coefficient > 0.0)) || !(cfg_.mass_kg > 0.0)) return;
  const Eigen::Matrix3d R = tel.pose.orientation.normalized().toRotationMatrix();
  Eigen::Vector3d f_rot_body;
  if (cfg_.commanded_thrust) {
    // What the inner loop was asked for, as far as it has come (its latency
    // and the motors' lag as one first-order lag); its thrust-model and mass
    // errors are a force bias, taken in Prepare Contact as with c_f's.
    if (lagged_n_ < 0.0) lagged_n_ = commanded_n_;
    lagged_n_ += (1.0 - std::exp(-cfg_.dt_s / std::max(cfg_.thrust_lag_s, 1e-3))) * (commanded_n_ - lagged_n_);
    f_rot_body = Eigen::Vector3d(0.0, 0.0, lagged_n_);
  } else {
    f_rot_body = rotorForceBody(cfg_.thrust_coefficient, tel.rotor_speed_radps, cfg_.rotor_axis_body);
  }
  // m a + m g e3 - f_rot with a = R a_imu - g e3: gravity cancels exactly.
  const Eigen::Vector3d u = R * (cfg_.mass_kg * tel.imu_specific_force_body - f_rot_body);
  if (!u.allFinite()) return;  // bad sample: keep the previous estimate
  thrust_world_ = R * f_rot_body;
  // Saturating the input too keeps one wild sample (a collision spike, a
  // rotor-speed glitch) from dominating the estimate for several 1/L.
  const Eigen::Vector3d u_sat = clampNorm(u, 2.0 * cfg_.saturation_n);
  observer_ = alpha_.cwiseProduct(observer_) +
              (Eigen::Vector3d::Ones() - alpha_).cwiseProduct(u_sat);
  observer_ = clampNorm(observer_, cfg_.saturation_n);
  filtered_ = beta_ * filtered_ + (1.0 - beta_) * observer_;
  if (bias_active_) {
    bias_sum_ += filtered_;
    ++bias_count_;
  }
  estimate_ = clampNorm(filtered_ - bias_, cfg_.saturation_n);
}

void ForceObserver::beginBias() {
  bias_sum_.setZero();
  bias_count_ = 0;
  bias_active_ = true;
}

void ForceObserver::endBias() {
  if (bias_active_ && bias_count_ > 0) {
    bias_ = bias_sum_ / static_cast<double>(bias_count_);
    estimate_ = clampNorm(filtered_ - bias_, cfg_.saturation_n);
  }
  bias_active_ = false;
}

}  // namespace aerondt::contact_controller
