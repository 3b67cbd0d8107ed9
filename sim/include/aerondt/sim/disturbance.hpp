// Aerodynamic disturbances: constant wind plus gusts (Ornstein-Uhlenbeck air
// velocity per axis) and a random force that grows near walls, as in a
// confined duct site: std = turbulence_force_std_n * exp(-clearance / decay),
// clearance = cage surface to the nearest primitive. Seeded, no allocation.
#pragma once

#include "aerondt/sim/world.hpp"

#include <random>

namespace aerondt::sim {

class DisturbanceModel {
 public:
  DisturbanceModel(const Disturbance& d, unsigned seed);
  /// Advances by dt; `clearance_m` is the cage's distance to the nearest surface.
  void update(double dt, double clearance_m);
  [[nodiscard]] Eigen::Vector3d wind() const { return d_.wind_mps + gust_; }
  [[nodiscard]] const Eigen::Vector3d& turbulenceForce() const { return force_; }
  Disturbance& params() { return d_; }

 private:
  Disturbance d_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d unit_force_ = Eigen::Vector3d::Zero();  ///< unit-std OU process
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
};

}  // namespace aerondt::sim
