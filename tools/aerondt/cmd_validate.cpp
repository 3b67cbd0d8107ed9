// `aerondt validate mission.xml...`: checks missions against the loaded
// plugins' declarations before flight; every error names file and line.
#include "aerondt/interfaces/platform.hpp"
#include "aerondt/mission/parser.hpp"
#include "cli_common.hpp"
#include "subcommand.hpp"

#include <iostream>

namespace {

struct Options {
  std::vector<std::string> files;
  bool quiet = false;
};

int validate(const Options& o) {
  aerondt::plugin::Host& host = aerondt::cli::host();
  int rc = 0;
  for (const auto& f : o.files) {
    const auto r = aerondt::mission::loadMission(f, host.registry());
    bool missing_component = false;
    for (const auto& d : r.diagnostics) {
      std::cerr << d.text() << "\n";
      missing_component = missing_component || d.message.find("is not loaded") != std::string::npos;
    }
    if (!r.ok()) {
      std::cerr << f << ": " << r.errorCount() << " error(s)\n";
      if (missing_component) {
        for (const auto& rej : host.loader().rejected())
          std::cerr << "  note: plugin library " << rej.library
                    << " was rejected: " << rej.status.reason() << "\n";
      }
      rc = 1;
      continue;
    }
    // What the mission asks of its vehicle: create the Platform (no flight)
    // and check against its geometry.
    const auto& mission = *r.mission;
    if (mission.platform) {
      try {
        auto platform = host.registry().create<aerondt::Platform>(mission.platform->component,
                                                                  mission.platform->params);
        for (const auto& d : aerondt::mission::checkVehicle(mission, host.registry(),
                                                            platform->info()))
          std::cerr << d.text() << "\n";
      } catch (const std::exception& e) {
        std::cerr << mission.platform->loc.file << ":" << mission.platform->loc.line
                  << ": <Platform component=\"" << mission.platform->component
                  << "\"> cannot be created: " << e.what() << "\n";
        rc = 1;
        continue;
      }
    }
    if (!o.quiet) {
      const auto& m = *r.mission;
      int unreachable = 0;
      for (const auto& t : m.targets.listed)
        unreachable += aerondt::mission::checkInspectable(m, t).ok() ? 0 : 1;
      std::cout << f << ": OK (mission '" << m.name << "', " << m.targets.listed.size()
                << " listed target(s)"
                << (unreachable ? ", " + std::to_string(unreachable) + " not inspectable" : "")
                << (m.targets.extractor ? ", extractor '" + m.targets.extractor->component + "'"
                                        : "")
                << ", " << m.procedures.size() << " procedure(s))\n";
    }
  }
  return rc;
}

const aerondt::cli::RegisterSubcommand reg("validate", [](CLI::App& app, int& rc) {
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("validate",
                                 "Check mission files against the plugins' declarations "
                                 "(exit code 1 on any error)");
  sub->add_option("missions", opt->files, "mission XML files")
      ->required()
      ->check(CLI::ExistingFile);
  aerondt::cli::addPluginPathOption(*sub);
  sub->add_flag("-q,--quiet", opt->quiet, "print errors and warnings only");
  sub->callback([opt, &rc] { rc = validate(*opt); });
});

}  // namespace
