// A reference state and a trajectory sampled at a fixed rate (the paper
// samples its minimum-snap trajectories at 50 Hz). Planners produce these;
// controllers track them.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace aerondt {

struct ReferenceState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
};

struct SampledTrajectory {
  double dt_s = 0.02;                  ///< sample period (50 Hz)
  std::vector<ReferenceState> samples; ///< samples[k] at k * dt_s from start

  [[nodiscard]] bool empty() const { return samples.empty(); }
  [[nodiscard]] double duration_s() const {
    return samples.empty() ? 0.0 : dt_s * static_cast<double>(samples.size() - 1);
  }
  /// Linear interpolation between samples; holds the end state (zero
  /// velocity/acceleration kept as sampled) outside [0, duration].
  [[nodiscard]] ReferenceState at(double t_s) const;
};

}  // namespace aerondt
