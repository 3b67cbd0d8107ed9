// ApproachPlanner: start, goal pose, map -> collision-free path and smooth
// trajectory, or a Status with a reason. An approximate solution is a failure.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/core/status.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/component.hpp"
#include "aerondt/map/world_map.hpp"
#include "aerondt/trajectory/reference.hpp"

#include <memory>
#include <string>
#include <vector>

namespace aerondt {

/// Outcome of ApproachPlanner::plan. `status` codes, after OMPL's PlannerStatus:
///   ok            exact solution, trajectory checked
///   InvalidStart  start in collision / too close / outside the map / not finite
///   InvalidGoal   goal in collision / too close / outside the map / not finite
///   Timeout       no exact solution before the deadline
///   NoSolution    the planner gave up, or found only an approximate solution
///   Unavailable   no map (with an octree) was set
/// An approximate solution is a failure (NoSolution), never ok.
struct PlanResult {
  Status status = Status::noSolution("not planned");
  /// When ok: what the planner did beyond the plain plan (e.g. escaped a start
  /// in collision first); may be empty.
  std::string note;
  std::vector<Eigen::Vector3d> waypoints;  ///< simplified, re-checked path
  SampledTrajectory trajectory;            ///< smooth, checked at sample resolution
  double length_m = 0.0;
  double planning_time_s = 0.0;
  [[nodiscard]] bool ok() const { return status.ok(); }
};

class ApproachPlanner : public Component {
 public:
  virtual void setMap(std::shared_ptr<const WorldMap> map) = 0;
  /// Plans start -> goal (positions; yaw interpolated along the trajectory).
  [[nodiscard]] virtual PlanResult plan(const Pose& start, const Pose& goal,
                                        const Deadline& deadline) = 0;
  /// Distance from p to the nearest occupied (or unknown, if so configured)
  /// voxel, capped at max_m. <= 1 ms.
  [[nodiscard]] virtual double clearance(const Eigen::Vector3d& p, double max_m) const = 0;
};

}  // namespace aerondt
