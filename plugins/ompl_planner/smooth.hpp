// Smooth, checked trajectory through a collision-free polyline: minimum-snap
// through the waypoints (aerondt::trajectory::generateMinSnap), every sample
// interval checked as a swept sphere; where the polynomial cuts a corner into
// an obstacle the offending polyline segments get their midpoints added as
// waypoints and the trajectory is regenerated, a bounded number of times.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/map/collision_checker.hpp"
#include "aerondt/trajectory/min_snap.hpp"

#include <string>
#include <vector>

namespace aerondt::ompl_planner {

struct SmoothOptions {
  trajectory::MinSnapOptions min_snap;
  double radius_m = 0.3;     ///< swept sphere the trajectory must keep free
  int max_iterations = 12;   ///< regenerations before giving up
};

struct SmoothResult {
  bool ok = false;
  std::string reason;
  SampledTrajectory trajectory;
  std::vector<Eigen::Vector3d> waypoints;  ///< the polyline with added points
  int iterations = 0;
};

/// Yaw goes from yaw_start to yaw_goal (shortest way) in proportion to the
/// distance flown.
[[nodiscard]] SmoothResult smoothTrajectory(const CollisionChecker& checker,
                                            std::vector<Eigen::Vector3d> path, double yaw_start_rad,
                                            double yaw_goal_rad, const SmoothOptions& options,
                                            const Deadline& deadline);

/// Index of the first sample whose interval to the next is not free, or -1.
[[nodiscard]] long firstBlockedSample(const CollisionChecker& checker,
                                      const SampledTrajectory& trajectory, double radius_m);

}  // namespace aerondt::ompl_planner
