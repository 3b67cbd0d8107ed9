// The built-in mission steps: the paper's inspection states (Approach,
// PrepareContact, MoveForward, Measure, Detach) and Hover/Wait, ReturnHome,
// Land. Registered by the Host as MissionStep components of plugin "builtin".
#pragma once

namespace aerondt::plugin {
class Registry;
}

namespace aerondt::mission {

void registerBuiltinSteps(plugin::Registry& registry);

}  // namespace aerondt::mission
