#include "aerondt/sim/sensors.hpp"

#include <cmath>

namespace aerondt::sim {

Odometry::Odometry(const VehicleParams& p, unsigned seed) : p_(p), rng_(seed) {}

bool Odometry::update(double t_s, const BodyState& x, Pose* pose_out, Twist* twist_out,
                      double* stamp_out) {
  const double period = 1.0 / p_.odom_rate_hz;
  if (t_s + 1e-9 >= next_t_) {
    next_t_ += period;
    if (next_t_ < t_s) next_t_ = t_s + period;
    const double sq = std::sqrt(period);
    for (int i = 0; i < 3; ++i) drift_(i) += p_.odom_drift_mps_sqrt_s * sq * n_(rng_);
    yaw_drift_ += p_.odom_yaw_drift_rad_sqrt_s * sq * n_(rng_);
    Sample s;
    s.t = t_s;
    const Eigen::Quaterniond q_drift(Eigen::AngleAxisd(yaw_drift_, Eigen::Vector3d::UnitZ()));
    s.pose.position = q_drift * x.p + drift_ +
                      p_.odom_position_noise_m * Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_));
    const Eigen::Vector3d da = p_.odom_attitude_noise_rad * Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_));
    s.pose.orientation =
        (q_drift * x.q * Eigen::Quaterniond(Eigen::AngleAxisd(da.norm(), da.norm() > 0 ? Eigen::Vector3d(da.normalized()) : Eigen::Vector3d::UnitZ())))
            .normalized();
    s.twist.linear_world = q_drift * x.v + p_.odom_velocity_noise_mps *
                                               Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_));
    const double gyro = p_.imu_gyro_noise_density * std::sqrt(p_.odom_rate_hz);
    s.twist.angular_body = x.w + gyro * Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_));
    if (size_ == kBuf) {
      head_ = (head_ + 1) % kBuf;
      --size_;
    }
    buf_[static_cast<std::size_t>((head_ + size_) % kBuf)] = s;
    ++size_;
  }
  bool published = false;
  while (size_ > 0 && buf_[static_cast<std::size_t>(head_)].t + p_.odom_latency_s <= t_s + 1e-9) {
    const Sample& s = buf_[static_cast<std::size_t>(head_)];
    *pose_out = s.pose;
    *twist_out = s.twist;
    *stamp_out = s.t;
    head_ = (head_ + 1) % kBuf;
    --size_;
    published = true;
  }
  return published;
}

Imu::Imu(const VehicleParams& p, unsigned seed) : p_(p), rng_(seed) {
  for (int i = 0; i < 3; ++i) turn_on_(i) = p_.imu_accel_turn_on_bias_std * n_(rng_);
}

bool Imu::update(double t_s, const BodyState& x, const Eigen::Vector3d& accel_world,
                 Eigen::Vector3d* f_body) {
  if (t_s + 1e-9 < next_t_) return false;
  const double dt = 1.0 / p_.imu_rate_hz;
  next_t_ += dt;
  if (next_t_ < t_s) next_t_ = t_s + dt;
  // RotorS' discrete Gauss-Markov bias and white noise.
  const double tau = p_.imu_accel_bias_corr_time_s;
  const double phi = std::exp(-dt / tau);
  const double sigma_b = p_.imu_accel_bias_random_walk;
  const double sigma_bd = std::sqrt(-sigma_b * sigma_b * tau / 2.0 * (phi * phi - 1.0));
  const double sigma_d = p_.imu_accel_noise_density / std::sqrt(dt);
  for (int i = 0; i < 3; ++i) bias_(i) = phi * bias_(i) + sigma_bd * n_(rng_);
  const Eigen::Vector3d f = x.q.conjugate() * (accel_world + Eigen::Vector3d(0, 0, kGravity));
  *f_body = f + bias_ + turn_on_ + sigma_d * Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_));
  return true;
}

RotorSpeedSensor::RotorSpeedSensor(const VehicleParams& p, unsigned seed) : p_(p), rng_(seed) {}

bool RotorSpeedSensor::update(double t_s, const std::array<double, 4>& truth,
                              std::array<double, 4>* out) {
  if (t_s + 1e-9 < next_t_) return false;
  const double dt = 1.0 / p_.imu_rate_hz;
  next_t_ += dt;
  if (next_t_ < t_s) next_t_ = t_s + dt;
  for (std::size_t i = 0; i < 4; ++i) (*out)[i] = truth[i] + p_.rotor_speed_noise_radps * n_(rng_);
  return true;
}

}  // namespace aerondt::sim
