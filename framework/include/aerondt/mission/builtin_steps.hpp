// The built-in mission steps: the paper's inspection states (Approach,
// PrepareContact, MoveForward / Contact, Measure, Detach) and Hover, Wait,
// ReturnHome, Land. Registered by the Host as MissionStep components of plugin
// "builtin"; each declares its attributes (units in the names, defaults from
// the paper), has its own timeout and a defined failure reason, and a failed
// contact step always backs the vehicle off to the standoff before it reports.
//
// Failure reasons (StepResult::status.reason() starts with one of these codes):
//   no_target, planner_failed, trajectory_failed, approach_timeout,
//   no_contact, force_limit, contact_lost, unstable_measurement, no_ndt_sensor,
//   couplant_failed, stuck, timeout, home_timeout, land_timeout.
#pragma once

namespace aerondt::plugin {
class Registry;
}

namespace aerondt::mission {

void registerBuiltinSteps(plugin::Registry& registry);

/// Blackboard keys the steps share with the runtime (flight log NDT columns,
/// report figures). Values are ParamValue: seq int, flags bool, numbers double.
namespace bb {
inline constexpr const char* kNdtSeq = "ndt.seq";              ///< readings processed
inline constexpr const char* kNdtValid = "ndt.valid";
inline constexpr const char* kNdtGoodStable = "ndt.good_stable";
inline constexpr const char* kNdtThicknessMm = "ndt.thickness_mm";
inline constexpr const char* kHomePosition = "home.position";  ///< Vec3, set by the runtime
inline constexpr const char* kHomeYawRad = "home.yaw_rad";
inline constexpr const char* kContactPoint = "contact_point";  ///< Vec3, probe tip at contact
}  // namespace bb

}  // namespace aerondt::mission
