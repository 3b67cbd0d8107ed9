#include "surface_sensing.hpp"

#include "aerondt/map/plane_fit.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace aerondt::mission::detail {

void SurfaceSensing::reset() {
  points_.clear();
  last_t_s_ = -1.0;
  frames_ = 0;
}

void SurfaceSensing::add(const RangeFrame& frame, const Pose& pose, double max_range_m, int group) {
  if (frame.t_s < 0.0 || frame.t_s == last_t_s_ || frame.zones <= 0) return;
  group = std::clamp(group, 0, kGroups - 1);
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
    points_.push_back({i + group * RangeFrame::kMaxZones, sensor_ + q * (d.normalized() * r)});
  }
}

std::vector<Eigen::Vector3d> SurfaceSensing::zoneMeans(const Eigen::Vector3d& expected, double radius_m) const {
  // Zone means of the returns near the target (noise averaged over frames).
  std::array<Eigen::Vector3d, kGroups * RangeFrame::kMaxZones> sum;
  std::array<int, kGroups * RangeFrame::kMaxZones> count{};
  sum.fill(Eigen::Vector3d::Zero());
  for (const auto& r : points_) {
    if ((r.p - expected).norm() > radius_m) continue;
    sum[static_cast<std::size_t>(r.zone)] += r.p;
    ++count[static_cast<std::size_t>(r.zone)];
  }
  std::vector<Eigen::Vector3d> means;
  for (int z = 0; z < kGroups * RangeFrame::kMaxZones; ++z) {
    const auto k = static_cast<std::size_t>(z);
    if (count[k] > 0) means.push_back(sum[k] / count[k]);
  }
  return means;
}

namespace {

/// Zone means within this of the fitted section count as on it.
constexpr double kKeepM = 0.02;

/// The section's points q in (u, v) about the believed axis; n2 the target's
/// normal and t2 the direction across it, in the same plane.
struct Section {
  std::vector<Eigen::Vector2d> q;
  Eigen::Vector2d n2;
  Eigen::Vector2d t2;
  double radius_m;
};

/// One row of zones across the pipe (the others pass above and below it)
/// sees one point of the section: it fixes the depth for the believed
/// position across, nothing more. Sets f (valid or why) and the centre.
void fitDepthOnly(const Section& s, CylinderFit& f, Eigen::Vector2d& c) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : s.q) mean += p;
  mean /= static_cast<double>(s.q.size());
  const double x = mean.dot(s.t2);  // across, from the believed axis
  if (std::abs(x) >= s.radius_m) {
    f.why = "the returns lie beside the pipe";
    return;
  }
  // The front of the section at that offset: mean = c + (x, sqrt(R^2 - x^2)) in (t2, n2).
  const double depth = mean.dot(s.n2) - std::sqrt(s.radius_m * s.radius_m - x * x);
  c = depth * s.n2;
  double ss = 0.0;
  for (const auto& p : s.q) ss += std::pow((p - c).norm() - s.radius_m, 2);
  f.rms_m = std::sqrt(ss / static_cast<double>(s.q.size()));
  f.valid = true;
  f.across_observed = false;
  f.inliers = static_cast<int>(s.q.size());
}

/// A start the zone means agree with: the axis moved on a grid, 1 cm steps,
/// up to `search_m` toward or away from the vehicle (a map error of 0.15 m
/// along the normal is far outside Gauss-Newton's reach from the believed
/// axis) and 0.1 m across; the most zone means within kKeepM of the surface
/// wins, then the smallest residual.
Eigen::Vector2d gridStart(const Section& s, double search_m) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  int best = -1;
  double best_ss = 0.0;
  const int na = static_cast<int>(std::ceil(search_m / 0.01));
  for (int ia = -na; ia <= na; ++ia) {
    for (int ic = -10; ic <= 10; ++ic) {
      const Eigen::Vector2d cc = 0.01 * ia * s.n2 + 0.01 * ic * s.t2;
      int votes = 0;
      double ss = 0.0;
      for (const auto& p : s.q) {
        // only the side facing the sensor returns: the mirror solution
        // (the axis in front of the returns) is no fit
        if ((p - cc).dot(s.n2) <= 0.0) continue;
        const double r = (p - cc).norm() - s.radius_m;
        if (std::abs(r) <= kKeepM) {
          ++votes;
          ss += r * r;
        }
      }
      ss += 1e-6 * cc.squaredNorm();  // ties: the start nearest the belief
      if (votes > best || (votes == best && ss < best_ss)) {
        best = votes;
        best_ss = ss;
        c = cc;
      }
    }
  }
  return c;
}

/// Gauss-Newton on the section's centre from `c`, with Levenberg damping: a
/// direction the zones do not fix (one row of zones across the pipe sees its
/// depth only) stays where it was believed. Returns the last J^T J (empty
/// with f.why set when it fails).
std::optional<Eigen::Matrix2d> refineCentre(const Section& s, Eigen::Vector2d& c, CylinderFit& f) {
  Eigen::Matrix2d jtj = Eigen::Matrix2d::Zero();
  for (int it = 0; it < 20; ++it) {
    jtj.setZero();
    Eigen::Vector2d jtr = Eigen::Vector2d::Zero();
    int n = 0;
    for (const auto& p : s.q) {
      const Eigen::Vector2d d = p - c;
      const double rho = d.norm();
      if (!(rho > 1e-6 && std::abs(rho - s.radius_m) <= kKeepM && d.dot(s.n2) > 0.0)) continue;
      const Eigen::Vector2d j = -d / rho;  // d(rho - R)/dc
      jtj += j * j.transpose();
      jtr += j * (rho - s.radius_m);
      ++n;
    }
    if (n < 3) {
      f.why = "fewer than 3 zones on a cylinder of the target's radius near it";
      return std::nullopt;
    }
    const Eigen::Vector2d step = -(jtj + 1e-3 * n * Eigen::Matrix2d::Identity()).ldlt().solve(jtr);
    if (!step.allFinite()) {
      f.why = "the cylinder fit did not converge";
      return std::nullopt;
    }
    c += step;
    if (step.norm() < 1e-5 && it > 0) break;
  }
  return jtj;
}

}  // namespace

CylinderFit SurfaceSensing::fitCylinder(const Eigen::Vector3d& expected, const Eigen::Vector3d& expected_center,
                                        const Eigen::Vector3d& axis, double radius_m, double search_m) const {
  CylinderFit f;
  f.returns = static_cast<int>(points_.size());
  if (!(axis.norm() > 0.5) || !(radius_m > 0.0)) {
    f.why = "no axis or radius";
    return f;
  }
  const std::vector<Eigen::Vector3d> means = zoneMeans(expected, search_m);
  if (means.size() < 3) {
    f.why = "too few zones with returns near the target (" + std::to_string(means.size()) + ")";
    return f;
  }
  // The cross-section plane: (u, v) across the axis, origin on the believed axis.
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d u = a.unitOrthogonal();
  const Eigen::Vector3d v = a.cross(u);
  Section sec;
  sec.radius_m = radius_m;
  sec.q.reserve(means.size());
  for (const auto& m : means) sec.q.emplace_back((m - expected_center).dot(u), (m - expected_center).dot(v));
  sec.n2 = Eigen::Vector2d((expected - expected_center).dot(u), (expected - expected_center).dot(v)).normalized();
  sec.t2 = Eigen::Vector2d(-sec.n2.y(), sec.n2.x());
  double lo = 1e9, hi = -1e9;
  for (const auto& p : sec.q) {
    lo = std::min(lo, p.dot(sec.t2));
    hi = std::max(hi, p.dot(sec.t2));
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  if (hi - lo < 0.01) {
    fitDepthOnly(sec, f, c);
    if (f.valid) f.shift = c.x() * u + c.y() * v;
    return f;
  }
  c = gridStart(sec, search_m);
  const std::optional<Eigen::Matrix2d> jtj = refineCentre(sec, c, f);
  if (!jtj) return f;
  double ss = 0.0;
  int n = 0;
  for (const auto& p : sec.q) {
    const double r = (p - c).norm() - radius_m;
    if (std::abs(r) > kKeepM) continue;
    ss += r * r;
    ++n;
  }
  if (n < 3) {
    f.why = "fewer than 3 zones on a cylinder of the target's radius near it";
    return f;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(*jtj);
  f.across_observed = es.eigenvalues()(0) > 0.05 * es.eigenvalues()(1);
  f.valid = true;
  f.shift = c.x() * u + c.y() * v;
  f.rms_m = std::sqrt(ss / n);
  f.inliers = n;
  return f;
}

SurfaceFit SurfaceSensing::fit(const Eigen::Vector3d& expected, double radius_m) const {
  SurfaceFit f;
  f.returns = static_cast<int>(points_.size());
  const std::vector<Eigen::Vector3d> means = zoneMeans(expected, radius_m);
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
