// ApproachPlanner: start, goal pose, map -> collision-free path and smooth
// trajectory, or a status with a reason. An approximate solution is a failure.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/component.hpp"
#include "aerondt/map/world_map.hpp"
#include "aerondt/trajectory/reference.hpp"

#include <memory>
#include <string>
#include <vector>

namespace aerondt {

enum class PlanStatus {
  Success,
  InvalidStart,    ///< start in collision / too close
  InvalidGoal,     ///< goal in collision / too close
  GoalOutsideMap,  ///< goal outside the map bounds
  Timeout,         ///< no exact solution before the deadline
  NoSolution,      ///< planner gave up / approximate only
  NoMap,
};
[[nodiscard]] const char* toString(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::NoSolution;
  std::string reason;
  std::vector<Eigen::Vector3d> waypoints;  ///< simplified, re-checked path
  SampledTrajectory trajectory;            ///< smooth, checked at sample resolution
  double length_m = 0.0;
  double planning_time_s = 0.0;
  [[nodiscard]] bool ok() const { return status == PlanStatus::Success; }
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
