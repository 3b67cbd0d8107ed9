// Placeholder: the inspection steps are registered here (owned by the mission runtime).
#include "aerondt/mission/builtin_steps.hpp"

#include "aerondt/plugin/registry.hpp"

namespace aerondt::mission {
void registerBuiltinSteps(plugin::Registry& /*registry*/) {}
}  // namespace aerondt::mission
