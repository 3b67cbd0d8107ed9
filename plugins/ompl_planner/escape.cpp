#include "escape.hpp"

namespace aerondt::ompl_planner {

std::optional<Eigen::Vector3d> escapePoint(const CollisionChecker& checker,
                                           const Eigen::AlignedBox3d& bounds,
                                           const Eigen::Vector3d& start, const EscapeOptions& o) {
  if (!start.allFinite() || !(o.step_m > 0.0)) return std::nullopt;
  const double probe = o.radius_m + 0.3;  // tie-break on clearance beyond the radius
  const double c0 = checker.clearance(start, probe);
  if (c0 < o.cage_radius_m - o.tolerance_m) return std::nullopt;
  const double step = 0.02;
  for (double d = o.step_m; d <= o.max_m + 1e-9; d += o.step_m) {
    std::optional<Eigen::Vector3d> best;
    double best_c = -1.0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Eigen::Vector3d u = Eigen::Vector3d(dx, dy, dz).normalized();
          const Eigen::Vector3d q = start + d * u;
          if (!bounds.contains(q) || !checker.sphereFree(q, o.radius_m)) continue;
          bool away = true;
          for (double t = step; t < d && away; t += step) {
            away = checker.clearance(start + t * u, probe) >= c0 - 1e-3;
          }
          if (!away) continue;
          const double c = checker.clearance(q, probe);
          if (c > best_c) {
            best_c = c;
            best = q;
          }
        }
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

}  // namespace aerondt::ompl_planner
