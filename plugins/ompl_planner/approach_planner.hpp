// The "ompl" ApproachPlanner: validity of the cage sphere (+ margin) by the
// CollisionChecker (FCL + unknown voxels), search with OMPL (search.hpp),
// minimum-snap smoothing with corner repair (smooth.hpp), and an early
// "no path" answer from the free-space components (reachability.hpp).
//
// Lifecycle: construct with validated params -> activate (seeds OMPL with
// ComponentContext::seed; the first planner of a process sets it) -> setMap
// (builds the collision checker and the components: O(map size), once per
// map) -> plan() and clearance() any number of times. plan() never throws;
// clearance() <= 1 ms.
#pragma once

#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/map/collision_checker.hpp"

#include "lattice_search.hpp"
#include "reachability.hpp"
#include "search.hpp"
#include "smooth.hpp"

#include <memory>
#include <vector>

namespace aerondt::ompl_planner {

struct PlannerConfig {
  SearchOptions search;
  SmoothOptions smooth;
  CollisionOptions collision;
  double cage_radius_m = 0.25;
  double clearance_margin_m = 0.10;
  double trajectory_margin_m = 0.05;
  bool reachability_check = true;
  bool lattice_search = true;     ///< also try lattice A* (shorter route wins)
  double lattice_time_s = 0.05;
};

[[nodiscard]] std::vector<ParamDecl> plannerParams();
[[nodiscard]] PlannerConfig configFromParams(const ParamSet& p);

class OmplApproachPlanner final : public ApproachPlanner {
 public:
  explicit OmplApproachPlanner(PlannerConfig config);

  void activate(const ComponentContext& ctx) override;
  void setMap(std::shared_ptr<const WorldMap> map) override;
  [[nodiscard]] PlanResult plan(const Pose& start, const Pose& goal,
                                const Deadline& deadline) override;
  [[nodiscard]] double clearance(const Eigen::Vector3d& p, double max_m) const override;

  [[nodiscard]] const PlannerConfig& config() const { return config_; }
  [[nodiscard]] const CollisionChecker* checker() const { return checker_.get(); }
  [[nodiscard]] const Eigen::AlignedBox3d& bounds() const { return bounds_; }

 private:
  /// A start inside the margin: the straight escape to `via`, then the plan.
  PlanResult planWithEscape(const Pose& start, const Eigen::Vector3d& via, const Pose& goal,
                            const Deadline& deadline, const std::string& why);

  PlannerConfig config_;
  unsigned seed_ = 1;  ///< ComponentContext::seed; seeds OMPL once per process
  std::shared_ptr<const WorldMap> map_;
  std::unique_ptr<CollisionChecker> checker_;
  Eigen::AlignedBox3d bounds_;
  FreeSpaceComponents components_;
  LatticeSearch lattice_;
};

}  // namespace aerondt::ompl_planner
