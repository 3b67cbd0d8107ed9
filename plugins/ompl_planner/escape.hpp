// Escaping a start inside the clearance margin. Contact work ends next to a
// surface by design, and a back-off cut short (or a map 10 cm coarse) can
// leave the vehicle where the cage + margin sphere overlaps the map. Refusing
// to plan from there would strand the rest of a survey; flying straight would
// ignore the map. The escape is the shortest straight move (5 cm steps up to
// max_m, 26 directions) to a point with the full clearance along which the
// clearance never falls below the start's: moving away cannot hit anything
// the start did not already touch. Only for a start the map puts within
// `tolerance_m` (its resolution) of the cage itself, not inside an obstacle.
#pragma once

#include "aerondt/map/collision_checker.hpp"

#include <Eigen/Geometry>

#include <optional>

namespace aerondt::ompl_planner {

struct EscapeOptions {
  double radius_m = 0.35;     ///< clearance wanted at the end (cage + margin)
  double cage_radius_m = 0.25;
  double tolerance_m = 0.1;   ///< the start may overlap the cage by this (map resolution)
  double max_m = 0.6;
  double step_m = 0.05;
};

/// The escape point, or nothing (start inside an obstacle or boxed in).
[[nodiscard]] std::optional<Eigen::Vector3d> escapePoint(const CollisionChecker& checker,
                                                         const Eigen::AlignedBox3d& bounds,
                                                         const Eigen::Vector3d& start,
                                                         const EscapeOptions& o);

}  // namespace aerondt::ompl_planner
