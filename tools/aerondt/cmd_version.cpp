#include "aerondt/plugin/abi.hpp"
#include "subcommand.hpp"

#include <iostream>

namespace {
const aerondt::cli::RegisterSubcommand reg("version", [](CLI::App& app, int& /*rc*/) {
  auto* sub = app.add_subcommand("version", "Print the SDK version and plugin ABI version");
  sub->callback([] {
    std::cout << "aerondt " << AERONDT_SDK_VERSION_STRING << " (plugin ABI "
              << AERONDT_PLUGIN_ABI_VERSION << ")\n";
  });
});
}  // namespace
