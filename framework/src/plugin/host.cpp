// Host: built-in mission steps first (as plugin "builtin", through the same
// checks as any plugin so a failure there is reported, not fatal), then every
// plugin on the search path.
#include "aerondt/plugin/host.hpp"

#include "aerondt/mission/builtin_steps.hpp"

namespace aerondt::plugin {

namespace {
void registerBuiltins(Registry& r) {
  aerondt::mission::registerBuiltinSteps(r);
}
}  // namespace

}  // namespace aerondt::plugin

AERONDT_PLUGIN_WITH_ABI_(builtin, AERONDT_SDK_VERSION_STRING, "MissionStep",
                         aerondt::plugin::registerBuiltins, AERONDT_PLUGIN_ABI_VERSION)

namespace aerondt::plugin {

Host::Host(const std::vector<std::string>& dirs) : loader_(registry_) {
  (void)loader_.loadStatic(aerondt_plugin_descriptor_builtin(), "<builtin>");  // recorded if rejected
  loader_.loadAll(dirs.empty() ? Loader::defaultSearchPath() : dirs);
}

}  // namespace aerondt::plugin
