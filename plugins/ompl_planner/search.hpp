// The OMPL part of the "ompl" approach planner: geometric search in R^3 from
// start to goal with a sphere (cage + margin) checked by the CollisionChecker,
// time-bounded simplification and a dense re-check of the final polyline.
// OMPL headers stay in search.cpp.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/map/collision_checker.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace aerondt::ompl_planner {

enum class Simplify { None, TimeBounded, Max };

struct SearchOptions {
  std::string planner = "rrtconnect";  ///< rrtconnect | informed_rrtstar | bitstar
  double time_budget_s = 1.0;          ///< search time (optimizing planners use all of it)
  double radius_m = 0.35;              ///< cage radius + clearance margin
  Eigen::AlignedBox3d bounds;          ///< sampling bounds (the map's known space)
  double range_m = 0.0;                ///< RRT extension length; 0 = OMPL default
  /// true: every motion is a swept sphere checked exactly (capsuleFree);
  /// false: OMPL's discrete motion validator at motion_resolution_m (stock).
  bool continuous_motion = true;
  double motion_resolution_m = 0.05;
  Simplify simplify = Simplify::TimeBounded;
  double simplify_time_s = 0.02;
  double recheck_step_m = 0.02;        ///< dense re-check sample spacing
  /// RRTConnect: further runs after the first solution (within
  /// improve_time_s), keeping the shortest simplified path.
  int attempts = 8;
  double improve_time_s = 0.01;
  bool recheck = true;                 ///< false: return the path unchecked (stock baseline)
};

struct SearchResult {
  Status status = Status::noSolution("not searched");  ///< as PlanResult::status
  std::vector<Eigen::Vector3d> path;   ///< start ... goal, re-checked
  double solve_time_s = 0.0;
  double simplify_time_s = 0.0;
  double length_m = 0.0;
};

/// Seeds OMPL's RNG. Only the first call in a process has effect (OMPL can
/// only be seeded before its first random number generator exists).
void seedOmplOnce(unsigned seed);

/// Start and goal must already be known valid (the caller classifies bad
/// ones); this function still never returns a path it did not re-check.
[[nodiscard]] SearchResult search(const CollisionChecker& checker, const Eigen::Vector3d& start,
                                  const Eigen::Vector3d& goal, const SearchOptions& options,
                                  const Deadline& deadline);

/// Every segment as a swept sphere and as spheres `step_m` apart.
[[nodiscard]] bool polylineFree(const CollisionChecker& checker,
                                const std::vector<Eigen::Vector3d>& path, double radius_m,
                                double step_m);

[[nodiscard]] double polylineLength(const std::vector<Eigen::Vector3d>& path);

}  // namespace aerondt::ompl_planner
