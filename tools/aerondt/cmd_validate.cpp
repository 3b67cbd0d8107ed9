// `aerondt validate mission.xml...`: checks missions against the loaded
// plugins' declarations before flight; every error names file and line.
#include "aerondt/core/clock.hpp"
#include "aerondt/interfaces/map_source.hpp"
#include "aerondt/interfaces/platform.hpp"
#include "aerondt/mission/feasibility.hpp"
#include "aerondt/mission/flight.hpp"
#include "aerondt/mission/parser.hpp"
#include "cli_common.hpp"
#include "subcommand.hpp"

#include <fmt/format.h>

#include <iostream>

namespace {

struct Options {
  std::vector<std::string> files;
  bool quiet = false;
  bool map = false;
};

/// --map: loads the mission's <Map> and checks every listed target's
/// feasibility on it (mission/feasibility.hpp) for `vehicle`, and lists the
/// targets its <Extract> would select there. Returns the number of
/// infeasible targets, or -1 when the map could not be loaded or the
/// extraction failed.
int checkOnMap(const aerondt::mission::Mission& m, const aerondt::plugin::Registry& reg,
               const aerondt::VehicleInfo& vehicle) {
  if (!m.map) return 0;
  auto source = reg.create<aerondt::MapSource>(m.map->component, m.map->params);
  aerondt::SimClock clock;
  aerondt::ComponentContext ctx;
  ctx.clock = &clock;
  source->activate(ctx);
  auto r = source->load(m.map->file, aerondt::Deadline::in(600.0), {});
  source->deactivate();
  if (!r.ok() || !r.map) {
    std::cerr << m.map->loc.file << ":" << m.map->loc.line << ": <Map> failed: " << r.status.reason()
              << "\n";
    return -1;
  }
  aerondt::mission::FeasibilityOptions o;
  o.cage_margin_m = m.targets.cage_margin_m;
  o.probe_compression_m = m.targets.probe_compression_m;
  const auto mv = aerondt::mission::contactManeuver(m, reg);
  int bad = 0;
  for (std::size_t i = 0; i < m.targets.listed.size(); ++i) {
    const auto& t = m.targets.listed[i];
    const auto why = aerondt::mission::checkFeasible(*r.map, t, vehicle, mv, o);
    if (why.ok()) continue;
    ++bad;
    const auto loc = i < m.targets.listed_locs.size() ? m.targets.listed_locs[i] : m.targets.loc;
    std::cerr << loc.file << ":" << loc.line << ": warning: target '" << t.id << "' "
              << why.reason() << "\n";
  }
  // <Extract>/<Extractor>: the targets the mission would fly from this map,
  // selected as at mission start (a dry run of the extraction).
  if (m.targets.extractor) {
    const auto& ed = *m.targets.extractor;
    const auto ex = aerondt::mission::extractMissionTargets(m, reg, r.map, vehicle, ctx, {});
    if (!ex.status.ok()) {
      std::cerr << ex.status.reason() << "\n";
      return -1;
    }
    std::cout << ed.loc.file << ":" << ed.loc.line << ": " << ex.message << "\n";
    for (const auto& t : ex.targets) {
      const auto why = m.targets.check_feasibility
                           ? aerondt::mission::checkFeasible(*r.map, t, vehicle, mv, o)
                           : aerondt::Status::success();
      const auto ins = aerondt::mission::checkInspectable(m, t);
      const auto mat = t.metadata.find("material");
      const auto nom = t.metadata.find("nominal_thickness_mm");
      std::cout << fmt::format("  {:<12} ({:7.3f} {:7.3f} {:6.3f}) normal ({:6.3f} {:6.3f} {:6.3f}) {}{}{}{}{}\n",
                               t.id, t.position.x(), t.position.y(), t.position.z(), t.normal.x(),
                               t.normal.y(), t.normal.z(), aerondt::toString(t.surface),
                               t.surface == aerondt::SurfaceType::Cylinder
                                   ? fmt::format(" r {:.3f} m", t.radius_m)
                                   : std::string(),
                               mat != t.metadata.end() ? ", " + mat->second : std::string(),
                               nom != t.metadata.end() ? ", " + nom->second + " mm" : std::string(),
                               !ins.ok()   ? ": not flown, " + ins.reason()
                               : !why.ok() ? ": not flown, " + why.reason()
                                           : std::string());
      bad += why.ok() ? 0 : 1;
    }
  }
  return bad;
}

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
    int infeasible = 0;
    if (mission.platform) {
      try {
        auto platform = host.registry().create<aerondt::Platform>(mission.platform->component,
                                                                  mission.platform->params);
        for (const auto& d : aerondt::mission::checkVehicle(mission, host.registry(),
                                                            platform->info()))
          std::cerr << d.text() << "\n";
        if (o.map) {
          infeasible = checkOnMap(mission, host.registry(), platform->info());
          if (infeasible < 0) {
            rc = 1;
            continue;
          }
        }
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
                << (infeasible ? ", " + std::to_string(infeasible) + " infeasible on the map" : "")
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
  sub->add_flag("--map", opt->map,
                "also load the mission's <Map> and check every listed target's feasibility on "
                "it (cage clearance at the contact pose, approach corridor, detach swing); "
                "with <Extract>, list the targets it selects from the map (no flight)");
  sub->callback([opt, &rc] { rc = validate(*opt); });
});

}  // namespace
