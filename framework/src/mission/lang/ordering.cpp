// Target visiting order for ForEachTarget: as listed, greedy nearest
// neighbour from the vehicle, or the planner's optimized tour (when the
// planning module is part of the SDK; nearest neighbour otherwise).
#include "aerondt/mission/runner.hpp"

#if __has_include("aerondt/planning/tour.hpp")
#include "aerondt/planning/tour.hpp"
#define AERONDT_MISSION_HAVE_TOUR 1
// Weak, so the framework links (and falls back to nearest neighbour) while
// the planning module's implementation is not part of the build.
namespace aerondt::planning {
[[gnu::weak]] TourResult orderTour(const std::vector<Eigen::Vector3d>& points,
                                   const TourOptions& options, const Deadline& deadline);
}  // namespace aerondt::planning
#endif

#include <limits>
#include <numeric>

namespace aerondt::mission {
namespace {

std::vector<std::size_t> nearestNeighbour(const std::vector<Target>& targets,
                                          const Eigen::Vector3d& start) {
  std::vector<std::size_t> out;
  std::vector<bool> used(targets.size(), false);
  Eigen::Vector3d at = start;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    std::size_t best = targets.size();
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < targets.size(); ++i) {
      if (used[i]) continue;
      const double d = (targets[i].position - at).norm();
      if (d < best_d || best == targets.size()) {  // ties keep the listed order
        best_d = d;
        best = i;
      }
    }
    used[best] = true;
    out.push_back(best);
    at = targets[best].position;
  }
  return out;
}

}  // namespace

std::vector<std::size_t> orderTargets(const std::vector<Target>& targets, TargetOrder order,
                                      const Eigen::Vector3d& start) {
  std::vector<std::size_t> listed(targets.size());
  std::iota(listed.begin(), listed.end(), 0);
  if (targets.size() < 2 || order == TargetOrder::AsListed) return listed;
  if (order == TargetOrder::Nearest) return nearestNeighbour(targets, start);
#ifdef AERONDT_MISSION_HAVE_TOUR
  if (&planning::orderTour == nullptr) return nearestNeighbour(targets, start);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& t : targets) pts.push_back(t.position);
  planning::TourOptions o;
  o.start = start;
  auto r = planning::orderTour(pts, o, Deadline::in(0.5));
  if (r.order.size() == targets.size()) return r.order;
#endif
  return nearestNeighbour(targets, start);
}

}  // namespace aerondt::mission
