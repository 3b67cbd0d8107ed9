// Minimum-snap polynomial trajectories through waypoints (Richter, Bry, Roy,
// "Polynomial trajectory planning for aggressive quadrotor flight in dense
// indoor environments", ISRR 2013 / STAR 2016), position in x, y, z and yaw as
// a fourth dimension, rest-to-rest by default. Segment times are allocated
// from max_vel / max_acc, then the sampled maxima are verified and the times
// rescaled until the limits hold. Sampled at 50 Hz for the controller.
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/trajectory/reference.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace aerondt::trajectory {

struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  /// Optional fixed velocity at this waypoint (default: free inside, zero at ends).
  std::optional<Eigen::Vector3d> velocity;
};

struct MinSnapOptions {
  double max_vel_mps = 0.5;          ///< Table I
  double max_acc_mps2 = 0.25;        ///< Table I
  double max_yaw_rate_radps = 0.8;
  double sample_dt_s = 0.02;         ///< 50 Hz
  int max_rescale_iterations = 30;
};

/// The optimized piecewise polynomial itself (degree 9, coefficients in each
/// segment's local time t in [0, T_s]; column j is dimension x, y, z, yaw).
/// Exposed so callers and tests can evaluate any derivative exactly.
struct PiecewisePolynomial {
  static constexpr int kCoefficients = 10;
  using Coefficients = Eigen::Matrix<double, kCoefficients, 4>;  ///< row k: coefficient of t^k
  std::vector<double> segment_times_s;
  std::vector<Coefficients> segments;

  [[nodiscard]] double duration_s() const;
  /// Derivative `derivative` (0..9) of (x, y, z, yaw) at t_s, clamped to [0, duration].
  /// Yaw is unwrapped (continuous) here; the sampled trajectory wraps it.
  [[nodiscard]] Eigen::Vector4d evaluate(double t_s, int derivative) const;
};

struct MinSnapResult {
  /// InvalidInput for bad waypoints or limits, NoSolution when no time
  /// allocation meets the limits.
  Status status = Status::internal("not generated");
  [[nodiscard]] bool ok() const { return status.ok(); }
  SampledTrajectory trajectory;
  std::vector<double> segment_times_s;
  double max_speed_mps = 0.0;   ///< sampled maximum
  double max_acc_mps2 = 0.0;    ///< sampled maximum
  double max_yaw_rate_radps = 0.0;  ///< sampled maximum
  int rescale_iterations = 0;   ///< time-allocation rescalings performed
  PiecewisePolynomial polynomial;
};

/// At least two waypoints; consecutive duplicates are merged. Never throws.
[[nodiscard]] MinSnapResult generateMinSnap(const std::vector<Waypoint>& waypoints,
                                            const MinSnapOptions& options = {});

}  // namespace aerondt::trajectory
