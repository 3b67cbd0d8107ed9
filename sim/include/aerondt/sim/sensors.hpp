// Sensor models, all seeded: SLAM odometry (rate, latency, white noise, slow
// random-walk drift in position and yaw), IMU specific force (white noise +
// Gauss-Markov bias + turn-on bias, ADIS16448 figures as in RotorS), measured
// rotor speeds with noise. Fixed-size buffers: sample() never allocates.
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/sim/dynamics.hpp"
#include "aerondt/sim/world.hpp"

#include <array>
#include <random>

namespace aerondt::sim {

class Odometry {
 public:
  Odometry(const VehicleParams& p, unsigned seed);
  /// Called every physics step with the true state; returns true when a new
  /// (delayed) estimate was published into `out`.
  bool update(double t_s, const BodyState& truth, Pose* pose_out, Twist* twist_out,
              double* stamp_out);
  [[nodiscard]] const Eigen::Vector3d& drift() const { return drift_; }

 private:
  struct Sample {
    double t = 0;
    Pose pose;
    Twist twist;
  };
  static constexpr int kBuf = 64;
  VehicleParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  std::array<Sample, kBuf> buf_{};
  int head_ = 0, size_ = 0;
  double next_t_ = 0.0;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();
  double yaw_drift_ = 0.0;
};

class Imu {
 public:
  Imu(const VehicleParams& p, unsigned seed);
  /// Returns true when a new sample is due; writes specific force (body).
  bool update(double t_s, const BodyState& truth, const Eigen::Vector3d& accel_world,
              Eigen::Vector3d* specific_force_body);
  [[nodiscard]] const Eigen::Vector3d& bias() const { return bias_; }

 private:
  VehicleParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  double next_t_ = 0.0;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();       ///< Gauss-Markov part
  Eigen::Vector3d turn_on_ = Eigen::Vector3d::Zero();
};

class RotorSpeedSensor {
 public:
  RotorSpeedSensor(const VehicleParams& p, unsigned seed);
  bool update(double t_s, const std::array<double, 4>& truth, std::array<double, 4>* out);

 private:
  VehicleParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  double next_t_ = 0.0;
};

/// Multi-zone time-of-flight range sensor looking along body x (the probe):
/// zones_per_side^2 square zones over the field of view, each one ray through
/// its centre cast against the enabled primitives; the radial distance with
/// Gaussian noise, NaN outside [range_min_m, range_max_m]. Taken from the true
/// pose (the frame is what the sensor sees when it is taken).
class RangeSensor {
 public:
  RangeSensor(const VehicleParams& p, unsigned seed);
  [[nodiscard]] int zones() const { return zones_; }
  /// True when a new frame was written into `out`.
  bool update(double t_s, const BodyState& truth, const World& world, RangeFrame* out);

 private:
  VehicleParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  double next_t_ = 0.0;
  int zones_ = 0;
  Eigen::Vector3d origin_body_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, RangeFrame::kMaxZones> dirs_{};
};

}  // namespace aerondt::sim
