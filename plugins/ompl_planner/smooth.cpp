// Minimum-snap smoothing with corner-cut repair (see smooth.hpp).
#include "smooth.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

namespace aerondt::ompl_planner {
namespace {

double wrapPi(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

std::vector<trajectory::Waypoint> withYaw(const std::vector<Eigen::Vector3d>& path, double yaw0,
                                          double yaw1) {
  std::vector<double> s(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) s[i] = s[i - 1] + (path[i] - path[i - 1]).norm();
  const double total = s.back();
  const double dyaw = wrapPi(yaw1 - yaw0);
  std::vector<trajectory::Waypoint> w(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    w[i].position = path[i];
    const double f = total > 0 ? s[i] / total : double(i) / double(std::max<std::size_t>(1, path.size() - 1));
    w[i].yaw_rad = yaw0 + f * dyaw;
  }
  return w;
}

/// Polyline segment nearest to p.
std::size_t nearestSegment(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p) {
  std::size_t best = 0;
  double best_d = 1e300;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d ab = path[i + 1] - path[i];
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - path[i]).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const double d = (path[i] + t * ab - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace

long firstBlockedSample(const CollisionChecker& checker, const SampledTrajectory& traj,
                        double radius_m) {
  const auto& s = traj.samples;
  if (s.empty()) return -1;
  if (!checker.sphereFree(s.front().position, radius_m)) return 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (!checker.capsuleFree(s[k - 1].position, s[k].position, radius_m)) {
      return static_cast<long>(k);
    }
  }
  return -1;
}

SmoothResult smoothTrajectory(const CollisionChecker& checker, std::vector<Eigen::Vector3d> path,
                              double yaw_start_rad, double yaw_goal_rad, const SmoothOptions& o,
                              const Deadline& deadline) {
  SmoothResult r;
  if (path.size() < 2) {
    r.reason = "fewer than two waypoints";
    return r;
  }
  for (int it = 0; it <= o.max_iterations; ++it) {
    r.iterations = it;
    if (it > 0 && deadline.expired()) {
      r.reason = "deadline expired while repairing the trajectory (" + std::to_string(it) +
                 " regenerations)";
      return r;
    }
    const trajectory::MinSnapResult ms =
        trajectory::generateMinSnap(withYaw(path, yaw_start_rad, yaw_goal_rad), o.min_snap);
    if (!ms.ok()) {
      r.reason = "minimum-snap generation failed: " + ms.status.reason();
      return r;
    }
    // Collect every polyline segment the trajectory leaves the free space
    // next to, then split each at its midpoint (the midpoint is on the
    // checked polyline, so it is free).
    const auto& smp = ms.trajectory.samples;
    std::set<std::size_t> bad;
    std::vector<double> seg_end;
    const bool times_match = ms.segment_times_s.size() + 1 == path.size();
    if (times_match) {
      double t = 0;
      for (double d : ms.segment_times_s) seg_end.push_back(t += d);
    }
    for (std::size_t k = 0; k < smp.size(); ++k) {
      const bool free = k == 0 ? checker.sphereFree(smp[0].position, o.radius_m)
                               : checker.capsuleFree(smp[k - 1].position, smp[k].position,
                                                     o.radius_m);
      if (free) continue;
      std::size_t seg = 0;
      if (times_match) {
        const double t = ms.trajectory.dt_s * static_cast<double>(k);
        seg = static_cast<std::size_t>(
            std::lower_bound(seg_end.begin(), seg_end.end(), t) - seg_end.begin());
        seg = std::min(seg, path.size() - 2);
      } else {
        seg = nearestSegment(path, smp[k].position);
      }
      bad.insert(seg);
      // A corner cut also involves the neighbouring segment.
      if (times_match && seg + 1 < path.size() - 1) {
        const double t = ms.trajectory.dt_s * static_cast<double>(k);
        if (seg_end[seg] - t < 0.25 * ms.segment_times_s[seg]) bad.insert(seg + 1);
      }
    }
    if (bad.empty()) {
      r.ok = true;
      r.trajectory = ms.trajectory;
      r.waypoints = std::move(path);
      return r;
    }
    std::vector<Eigen::Vector3d> next;
    next.reserve(path.size() + bad.size());
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      next.push_back(path[i]);
      if (bad.count(i) != 0) next.push_back(0.5 * (path[i] + path[i + 1]));
    }
    next.push_back(path.back());
    path = std::move(next);
  }
  r.reason = "trajectory still cuts into obstacles after " + std::to_string(o.max_iterations) +
             " regenerations with added waypoints";
  r.waypoints = std::move(path);
  return r;
}

}  // namespace aerondt::ompl_planner
