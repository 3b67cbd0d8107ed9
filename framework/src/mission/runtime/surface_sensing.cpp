#include "surface_sensing.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace aerondt::mission::detail {

void SurfaceSensing::reset() {
  points_.clear();
  last_t_s_ = -1.0;
  frames_ = 0;
}

void SurfaceSensing::add(const RangeFrame& frame, const Pose& pose, double max_range_m) {
  if (frame.t_s < 0.0 || frame.t_s == last_t_s_ || frame.zones <= 0) return;
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite()) return;
  last_t_s_ = frame.t_s;
  ++frames_;
  const Eigen::Quaterniond q = pose.orientation.normalized();
  sensor_ = pose.position + q * frame.origin_body;
  const int n = std::min(frame.zones, RangeFrame::kMaxZones);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double r = frame.range_m[k];
    if (!std::isfinite(r) || r <= 0.0 || r > max_range_m) continue;
    const Eigen::Vector3d d = frame.direction_body[k];
    if (!d.allFinite() || !(d.norm() > 0.5)) continue;
    points_.push_back(sensor_ + q * (d.normalized() * r));
  }
}

bool fitPlane(const std::vector<Eigen::Vector3d>& pts, double min_extent_m,
              Eigen::Vector3d* centroid, Eigen::Vector3d* normal, double* rms_m) {
  if (pts.size() < 3) return false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) C += (p - c) * (p - c).transpose();
  C /= static_cast<double>(pts.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  if (es.info() != Eigen::Success) return false;
  // Eigenvalues ascending: the smallest is the normal's, the middle one says
  // whether the points span a plane at all (a line of returns does not).
  if (!(std::sqrt(std::max(0.0, es.eigenvalues()(1))) >= min_extent_m)) return false;
  *centroid = c;
  *normal = es.eigenvectors().col(0).normalized();
  *rms_m = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
  return true;
}

SurfaceFit SurfaceSensing::fit(const Eigen::Vector3d& expected, double radius_m) const {
  SurfaceFit f;
  f.returns = static_cast<int>(points_.size());
  std::vector<Eigen::Vector3d> in;
  in.reserve(points_.size());
  for (const auto& p : points_) {
    if ((p - expected).norm() <= radius_m) in.push_back(p);
  }
  Eigen::Vector3d c, n;
  double rms = 0.0;
  constexpr double kMinExtent = 0.03;  // the returns must span 3 cm (1 sigma) across
  for (int pass = 0; pass < 3; ++pass) {
    if (!fitPlane(in, kMinExtent, &c, &n, &rms)) {
      f.why = in.size() < 3 ? "too few returns near the target (" + std::to_string(in.size()) + " of " +
                                  std::to_string(points_.size()) + ")"
                            : "the returns near the target do not span a plane";
      return f;
    }
    if (pass == 2) break;
    // Drop outliers beyond 3 robust sigmas (median absolute residual), but
    // never inside 1 cm: sensor noise alone reaches that.
    std::vector<double> res;
    res.reserve(in.size());
    for (const auto& p : in) res.push_back(std::abs((p - c).dot(n)));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double mad = sorted[sorted.size() / 2];
    const double keep = std::max(0.01, 3.0 * 1.4826 * mad);
    std::vector<Eigen::Vector3d> next;
    next.reserve(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (res[i] <= keep) next.push_back(in[i]);
    }
    in.swap(next);
  }
  if ((sensor_ - c).dot(n) < 0.0) n = -n;  // outward: towards the sensor
  f.valid = true;
  f.point = c;
  f.normal = n;
  f.rms_m = rms;
  f.inliers = static_cast<int>(in.size());
  return f;
}

}  // namespace aerondt::mission::detail
