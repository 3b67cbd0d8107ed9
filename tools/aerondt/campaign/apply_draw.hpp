// Applying one run's draw to copies of its mission's files: the run folder
// gets its own world.xml, vehicle.xml and mission.xml, so that
//   aerondt run DIR/mission.xml --out DIR --seed S
// flies that run again alone, anywhere the original map files are.
//
// What each kind of variation changes (the VARY format is documented in
// missions/campaigns/robustness.xml):
//   vehicle     a parameter of the vehicle file (what the vehicle really is;
//               the inner loop and VehicleInfo see it, the controller only
//               through VehicleInfo unless its own parameter says otherwise);
//   platform    an attribute of <Platform> (e.g. added_mass_kg: mass that
//               neither the flight controller nor the controller knows about);
//   world       disturbances, and the inspected surfaces (the primitives under
//               the mission's targets): their material (stiffness, damping,
//               friction, ferromagnetic) and pose (moved along their normal or
//               sideways, tilted about the target point);
//   target      the mission's targets (the map is wrong by that much);
//   controller  an attribute of <Controller> (what the controller believes).
#pragma once

#include "aerondt/mission/mission.hpp"
#include "campaign/vary.hpp"

#include <string>

namespace aerondt::campaign {

/// The validated original mission and the VARY file of a campaign.
struct CampaignInputs {
  std::string mission_path;     ///< absolute
  mission::Mission mission;     ///< as loaded and validated
  VarySpec vary;
};

struct RunFiles {
  std::string dir, mission, world, vehicle;  ///< absolute paths
};

/// Writes dir/{vehicle,world,mission}.xml for draw `d` of run `index`.
/// Throws ConfigError when a variation does not apply (unknown parameter,
/// a value outside the simulator's physical range, nothing to vary).
RunFiles writeRunFiles(const CampaignInputs& in, const Draw& d, int index, const std::string& dir);

namespace detail {
/// Value of variation `v` in draw `d` (its fixed value for a <Set>).
[[nodiscard]] double drawnValue(const Variation& v, const Draw& d);
[[nodiscard]] double drawnAzimuthRad(const Variation& v, const Draw& d);
[[nodiscard]] double applyMode(Mode m, double base, double x);
/// A unit tangent of the plane with normal n, turned by azimuth from a fixed
/// reference tangent (horizontal where possible).
[[nodiscard]] Eigen::Vector3d tangent(const Eigen::Vector3d& n, double azimuth_rad);
/// Writes the world and vehicle files; returns the world file's path.
void writeWorldAndVehicle(const CampaignInputs& in, const Draw& d, const std::string& dir);
/// Writes the mission file (world="world.xml", vehicle settings folded).
void writeMission(const CampaignInputs& in, const Draw& d, int index, const std::string& dir);
}  // namespace detail

}  // namespace aerondt::campaign
