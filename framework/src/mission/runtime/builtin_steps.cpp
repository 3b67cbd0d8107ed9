// Registers the built-in steps under their XML element names.
#include "aerondt/mission/builtin_steps.hpp"

#include "aerondt/plugin/registry.hpp"
#include "steps/steps.hpp"

namespace aerondt::mission {

void registerBuiltinSteps(plugin::Registry& r) {
  r.add<aerondt::MissionStep>(
      "Approach", "Paper state 2: fly to the pre-contact waypoint standoff_m off the target, probe facing it",
      detail::approachParams(), detail::makeApproach);
  r.add<aerondt::MissionStep>(
      "PrepareContact", "Paper state 3: settle, estimate and subtract the force bias, enable admittance",
      detail::prepareContactParams(), detail::makePrepareContact);
  r.add<aerondt::MissionStep>(
      "MoveForward", "Paper state 4: slow move along -normal to depth force_n/K until contact",
      detail::moveForwardParams(), detail::makeMoveForward);
  r.add<aerondt::MissionStep>("Contact", "Alias of MoveForward", detail::moveForwardParams(),
                              detail::makeMoveForward);
  r.add<aerondt::MissionStep>(
      "Measure", "Paper state 5: couplant, NDT readings until good and stable for hold_s",
      detail::measureParams(), detail::makeMeasure);
  r.add<aerondt::MissionStep>(
      "Detach", "Paper state 6: yaw twist while moving back and sideways, then to the standoff",
      detail::detachParams(), detail::makeDetach);
  r.add<aerondt::MissionStep>(
      "Identify",
      "Identify the inner loop (a 6 s chirp about the hold position) and let the controller "
      "schedule its gains; run at mission start unless the mission has its own or identify=\"false\"",
      detail::identifyParams(), detail::makeIdentify);
  r.add<aerondt::MissionStep>("Hover", "Hold the current position for duration_s",
                              detail::hoverParams(), detail::makeHover);
  r.add<aerondt::MissionStep>("Wait", "Let duration_s pass without changing the reference",
                              detail::hoverParams(), detail::makeWait);
  r.add<aerondt::MissionStep>("ReturnHome", "Fly back to the pose at mission start",
                              detail::returnHomeParams(), detail::makeReturnHome);
  r.add<aerondt::MissionStep>("Land", "Descend to ground_z_m and hold", detail::landParams(),
                              detail::makeLand);
}

}  // namespace aerondt::mission
