// Least-squares plane of a point set (principal component analysis): the
// centroid, the eigenvector of the smallest covariance eigenvalue as the
// normal (sign arbitrary: the caller orients it), and the eigenvalues, whose
// square roots are the residual rms (smallest) and the in-plane spread
// (middle: ~0 for points on a line). Used by the target extractor's surface
// models and by PrepareContact's range-sensor fit.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace aerondt {

struct PlaneFit {
  bool ok = false;  ///< at least 3 points and the eigen solver converged
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();       ///< unit, sign arbitrary
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  ///< of the covariance, ascending
  [[nodiscard]] double rms_m() const { return std::sqrt(std::max(0.0, eigenvalues(0))); }
  [[nodiscard]] double spread_m() const { return std::sqrt(std::max(0.0, eigenvalues(1))); }
};

/// The plane of the `n` points `at(0) .. at(n - 1)` (each an Eigen::Vector3d).
template <class PointAt>
[[nodiscard]] PlaneFit fitPlanePca(std::size_t n, PointAt&& at) {
  PlaneFit f;
  if (n < 3) return f;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) c += at(i);
  c /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = at(i) - c;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / static_cast<double>(n));
  if (es.info() != Eigen::Success) return f;
  f.ok = true;
  f.centroid = c;
  f.normal = es.eigenvectors().col(0).normalized();
  f.eigenvalues = es.eigenvalues();
  return f;
}

}  // namespace aerondt
