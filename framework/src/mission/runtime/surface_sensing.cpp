#include "surface_sensing.hpp"

#include "aerondt/map/plane_fit.hpp"

#include <algorithm>
#include <array>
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
    points_.push_back({i, sensor_ + q * (d.normalized() * r)});
  }
}

SurfaceFit SurfaceSensing::fit(const Eigen::Vector3d& expected, double radius_m) const {
  SurfaceFit f;
  f.returns = static_cast<int>(points_.size());
  // Zone means of the returns near the target (noise averaged over frames).
  std::array<Eigen::Vector3d, RangeFrame::kMaxZones> sum;
  std::array<int, RangeFrame::kMaxZones> count{};
  sum.fill(Eigen::Vector3d::Zero());
  for (const auto& r : points_) {
    if ((r.p - expected).norm() > radius_m) continue;
    sum[static_cast<std::size_t>(r.zone)] += r.p;
    ++count[static_cast<std::size_t>(r.zone)];
  }
  std::vector<Eigen::Vector3d> means;
  for (int z = 0; z < RangeFrame::kMaxZones; ++z) {
    const auto k = static_cast<std::size_t>(z);
    if (count[k] > 0) means.push_back(sum[k] / count[k]);
  }
  if (means.size() < 3) {
    f.why = "too few zones with returns near the target (" + std::to_string(means.size()) + ")";
    return f;
  }
  // Consensus: the plane through three zone means that most zone means lie on.
  constexpr double kVoteM = 0.02, kKeepM = 0.03, kMinExtent = 0.03;
  int best_votes = 0;
  double best_err = 0.0;
  Eigen::Vector3d best_n = Eigen::Vector3d::Zero(), best_c = Eigen::Vector3d::Zero();
  const std::size_t m = means.size();
  for (std::size_t a = 0; a < m; ++a) {
    for (std::size_t b = a + 1; b < m; ++b) {
      for (std::size_t c = b + 1; c < m; ++c) {
        const Eigen::Vector3d nn = (means[b] - means[a]).cross(means[c] - means[a]);
        if (!(nn.norm() > 1e-4)) continue;  // (nearly) collinear
        const Eigen::Vector3d n = nn.normalized();
        int votes = 0;
        double err = 0.0;
        for (const auto& p : means) {
          const double d = std::abs((p - means[a]).dot(n));
          if (d <= kVoteM) {
            ++votes;
            err += d;
          }
        }
        if (votes > best_votes || (votes == best_votes && err < best_err)) {
          best_votes = votes;
          best_err = err;
          best_n = n;
          best_c = means[a];
        }
      }
    }
  }
  if (best_votes < 3) {
    f.why = "the returns near the target do not span a plane";
    return f;
  }
  std::vector<Eigen::Vector3d> in;
  in.reserve(points_.size());
  for (const auto& r : points_) {
    if ((r.p - expected).norm() <= radius_m && std::abs((r.p - best_c).dot(best_n)) <= kKeepM) {
      in.push_back(r.p);
    }
  }
  // The returns must span 3 cm (1 sigma) across: a line of them is no plane.
  const PlaneFit pf = fitPlanePca(in.size(), [&](std::size_t k) -> const Eigen::Vector3d& { return in[k]; });
  if (!pf.ok || !(pf.spread_m() >= kMinExtent)) {
    f.why = "the returns near the target do not span a plane";
    return f;
  }
  Eigen::Vector3d n = pf.normal;
  if ((sensor_ - pf.centroid).dot(n) < 0.0) n = -n;  // outward: towards the sensor
  f.valid = true;
  f.point = pf.centroid;
  f.normal = n;
  f.rms_m = pf.rms_m();
  f.inliers = static_cast<int>(in.size());
  return f;
}

}  // namespace aerondt::mission::detail
