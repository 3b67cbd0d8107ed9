// Feasibility of a contact target against the map, before flight: the cage
// sphere (VehicleInfo::cage_radius_m, centred on the body) must clear the map
// by a margin at the contact pose with the probe compressed, along the
// approach corridor (standoff -> contact, straight along the normal, as
// MoveForward flies it) and through the detach swing (the body's arc about
// the held probe tip, capped as flyDetach caps it, then its back/side move and
// the way back to the standoff).
//
// The target's own surface is in the map too, so it is taken out of the map
// by its model and checked exactly instead: the model is the tangent plane
// (any surface but a cylinder) or the cylinder (radius_m, axis; centre
// position - radius_m * normal, as seatedTarget takes it); map voxels whose
// centre lies inside the model or less than half a voxel diagonal plus
// `surface_band_m` outside it are the target's own, and the cage must keep
// `cage_margin_m` off the model as off the rest of the map. So a seat 5 cm
// below the crest of a 0.8 m pipe fails on the pipe itself (model), a pipe or
// a wall beside the seat fails on the map, and unknown voxels in front of the
// surface count as occupied (CollisionChecker's default).
//
// The margin (default 5 mm) is on top of the voxel boxes: a blocked voxel is
// its whole cube, as for the CollisionChecker, which already puts the
// structure in it up to one voxel nearer than it is (the rod beside the
// duct's duct_a is 0.010 m from the cage in its detach back-move by 5 cm
// boxes, 0.06 m in truth). On a flat wall the compressed cage keeps
// reach - stroke - radius = 0.27 - 0.03 - 0.20 = 0.04 m (Elios 3).
//
// Cost: one octree look-up per voxel of the box around the swept volume
// (~15k at 5 cm, ~2 ms) plus point-box distances; no planner, no deadline.
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/map/world_map.hpp"
#include "aerondt/mission/mission.hpp"
#include "aerondt/plugin/registry.hpp"

#include <string>

namespace aerondt::mission {

/// What the mission's inspection procedure does near the surface (its first
/// <Approach> and first <Detach> in the ForEachTarget body, through Calls).
struct ContactManeuver {
  double standoff_m = 0.5;        ///< Approach standoff_m: probe tip off the surface
  bool detach = true;             ///< the procedure has a <Detach>
  double detach_yaw_deg = 60.0;
  double detach_cage_clearance_m = 0.03;
  double detach_pull_m = 0.05;
  double detach_back_m = 0.25;
  double detach_side_m = 0.0;
  double detach_standoff_m = 0.5;
};

struct FeasibilityOptions {
  double cage_margin_m = 0.005;       ///< the cage must keep this off the map (voxel boxes)
  double probe_compression_m = 0.03;  ///< stroke taken up at the contact pose
  double surface_band_m = 0.02;       ///< map/model misfit taken as the target's own surface
  /// A target up to this far off the surface along its normal (so up to a
  /// voxel more off the map's face, which may be a voxel nearer) is checked
  /// where the map has the surface (PrepareContact senses it there); 0:
  /// checked where the target says.
  double target_error_m = 0.15;
  bool unknown_is_occupied = true;
};

/// The maneuver of the ForEachTarget body of `m` (defaults where a step or a
/// parameter is absent).
[[nodiscard]] ContactManeuver contactManeuver(const Mission& m, const plugin::Registry& registry);

/// Ok, or InvalidGoal with a reason starting "infeasible: cage ..." naming the
/// phase (contact pose, approach corridor, detach swing), what it touches
/// (occupied or unknown space, or the target's own surface) and where.
/// Ok when the map has no octree (nothing to check against).
[[nodiscard]] Status checkFeasible(const WorldMap& map, const Target& t, const VehicleInfo& v,
                                   const ContactManeuver& maneuver,
                                   const FeasibilityOptions& options = {});

}  // namespace aerondt::mission
