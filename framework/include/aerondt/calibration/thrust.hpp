// Thrust-coefficient calibration, the paper's Eq. (3): in steady hover with
// mass m_j, m_j g e3 = c_f R_j sum_i |w_ij| w_ij z_Pi. Each hover gives a pair
// (weight m_j g e3, rotor term b_j = R_j sum |w| w z_P) and c_f is the least-
// squares scalar over all pairs: c_f = sum y_j . b_j / sum |b_j|^2.
// Used by `aerondt calibrate-thrust` on hover logs with added masses.
#pragma once

#include "aerondt/core/status.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace aerondt::calibration {

/// One telemetry sample of a hover.
struct HoverSample {
  double mass_kg = 0.0;  ///< total: vehicle + added
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< R_world_body
  std::array<double, 4> rotor_speed_radps{};
};

/// One data pair of Eq. (3).
struct ThrustPair {
  Eigen::Vector3d weight_n = Eigen::Vector3d::Zero();   ///< m g e3
  Eigen::Vector3d rotor_term = Eigen::Vector3d::Zero(); ///< R sum |w| w z_P, (rad/s)^2
};

struct ThrustCalibration {
  /// InvalidInput for too few, non-finite or degenerate pairs.
  Status status = Status::internal("not calibrated");
  [[nodiscard]] bool ok() const { return status.ok(); }
  double thrust_coefficient = 0.0;  ///< c_f, N/(rad/s)^2
  double residual_rms_n = 0.0;      ///< rms of |m g e3 - c_f b| over the pairs
  double relative_residual = 0.0;   ///< residual_rms_n / mean weight
  std::size_t pairs = 0;
};

using RotorAxes = std::array<Eigen::Vector3d, 4>;
[[nodiscard]] RotorAxes defaultRotorAxes();  ///< all along body z

/// Pair of one sample.
[[nodiscard]] ThrustPair pairOf(const HoverSample& s, const RotorAxes& axes = defaultRotorAxes());
/// Pair of a whole hover: mean weight and mean rotor term (the paper averages
/// over each 10 s hover). False if `samples` is empty or not finite.
[[nodiscard]] bool averagePair(const std::vector<HoverSample>& samples, ThrustPair& out,
                               const RotorAxes& axes = defaultRotorAxes());

/// Least squares over the pairs. Never throws; bad data -> ok = false.
[[nodiscard]] ThrustCalibration estimateThrustCoefficient(const std::vector<ThrustPair>& pairs);

}  // namespace aerondt::calibration
