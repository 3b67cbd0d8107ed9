#include "aerondt/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
  if (!(p_.rotor_speed_rate_hz > 0.0)) {  // none reported
    out->fill(0.0);
    return false;
  }
  if (t_s + 1e-9 < next_t_) return false;
  const double dt = 1.0 / std::min(p_.imu_rate_hz, p_.rotor_speed_rate_hz);
  next_t_ += dt;
  if (next_t_ < t_s) next_t_ = t_s + dt;
  for (std::size_t i = 0; i < 4; ++i) (*out)[i] = truth[i] + p_.rotor_speed_noise_radps * n_(rng_);
  return true;
}

RangeSensor::RangeSensor(const VehicleParams& p, unsigned seed) : p_(p), rng_(seed) {
  const int side = static_cast<int>(p.range_zones_per_side);
  zones_ = std::clamp(side * side, 0, RangeFrame::kMaxZones);
  origin_body_ = Eigen::Vector3d(p.range_x_m, 0.0, p.range_z_m);
  // Zone centres on a square grid of angles (tan-spaced like an imager).
  const double half = std::tan(0.5 * p.range_fov_deg * M_PI / 180.0);
  for (int r = 0; r < side && r * side < zones_; ++r) {
    for (int c = 0; c < side; ++c) {
      const double u = side > 1 ? half * (2.0 * (c + 0.5) / side - 1.0) : 0.0;
      const double v = side > 1 ? half * (2.0 * (r + 0.5) / side - 1.0) : 0.0;
      dirs_[static_cast<std::size_t>(r * side + c)] = Eigen::Vector3d(1.0, u, v).normalized();
    }
  }
}

bool RangeSensor::update(double t_s, const BodyState& x, const World& world, RangeFrame* out) {
  if (zones_ == 0 || t_s + 1e-9 < next_t_) return false;
  next_t_ += 1.0 / p_.range_rate_hz;
  if (next_t_ < t_s) next_t_ = t_s + 1.0 / p_.range_rate_hz;
  out->t_s = t_s;
  out->zones = zones_;
  out->origin_body = origin_body_;
  const Eigen::Vector3d o = x.p + x.q * origin_body_;
  for (int i = 0; i < zones_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out->direction_body[k] = dirs_[k];
    const Hit h = world.raycast(o, x.q * dirs_[k], p_.range_max_m + 0.5);
    double r = std::numeric_limits<double>::quiet_NaN();
    const double noise = n_(rng_);  // drawn for every zone: the stream does not depend on the scene
    if (std::isfinite(h.t)) {
      const double m = h.t + (p_.range_noise_m + p_.range_noise_fraction * h.t) * noise;
      if (m >= p_.range_min_m && m <= p_.range_max_m) r = m;
    }
    out->range_m[k] = r;
  }
  return true;
}

}  // namespace aerondt::sim
