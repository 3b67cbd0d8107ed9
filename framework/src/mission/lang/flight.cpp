// flyMission: components from the Registry, map, targets, VehicleRuntime,
// then the MissionRunner over it.
#include "aerondt/mission/flight.hpp"

#include "aerondt/core/clock.hpp"
#include "aerondt/mission/extract.hpp"
#include "aerondt/mission/feasibility.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/step_runtime.hpp"
#include "aerondt/mission/vehicle_runtime.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <set>

namespace aerondt::mission {

namespace {

std::string where(const ComponentDecl& d) {
  return fmt::format("{}:{}: <{} component=\"{}\">", d.loc.file, d.loc.line, d.element, d.component);
}

}  // namespace

ExtractedTargets extractMissionTargets(const Mission& m, const plugin::Registry& reg,
                                       const std::shared_ptr<const WorldMap>& map,
                                       const VehicleInfo& vehicle, const ComponentContext& ctx,
                                       const ProgressFn& progress) {
  ExtractedTargets res;
  if (!m.targets.extractor) return res;
  const auto& ed = *m.targets.extractor;
  if (!map) {
    res.status = Status::invalidInput(where(ed) + ": no map to extract targets from");
    return res;
  }
  auto ex = reg.create<TargetExtractor>(ed.component, ed.params);
  ComponentContext ectx = ctx;
  // <Extract>: the same scan gives the same targets on every run (and on --resume).
  if (m.targets.extract && m.targets.extract->seed != 0) ectx.seed = m.targets.extract->seed;
  ex->activate(ectx);
  auto r = ex->extract(*map, Deadline::in(600.0), progress);
  ex->deactivate();
  if (!r.ok()) {
    res.status = Status(r.status.code(), where(ed) + " failed: " + r.status.reason());
    return res;
  }
  std::vector<Target> found = std::move(r.targets);
  for (auto& t : found) {
    // The extractor's own source (cml, aruco) is kept; surface targets are "extractor".
    if (t.source.empty() || t.source == "inline" || t.source == "file") t.source = "extractor";
  }
  std::string summary = fmt::format("{} target(s)", found.size());
  if (m.targets.extract) {
    CandidateCheck check;
    if (m.targets.extract->feasible_only) {
      const ContactManeuver mv = contactManeuver(m, reg);
      FeasibilityOptions fo;
      fo.cage_margin_m = m.targets.cage_margin_m;
      fo.probe_compression_m = m.targets.probe_compression_m;
      check = [&m, map, vehicle, mv, fo](const Target& t) {
        if (Status why = checkInspectable(m, t); !why.ok()) return why;
        if (!m.targets.check_feasibility) return Status::success();
        return checkFeasible(*map, t, vehicle, mv, fo);
      };
    }
    ExtractOutcome sel = selectExtracted(*m.targets.extract, std::move(found), check);
    summary = sel.summary();
    found = std::move(sel.targets);
  }
  res.message = fmt::format("extractor '{}': {} ({} rejected by the extractor)", ed.component,
                            summary, r.rejected.size());
  res.targets = std::move(found);
  res.status = Status::success();
  return res;
}

Status checkMissionLogRate(const Mission& m, const plugin::Registry& reg, double log_rate_hz) {
  if (!m.platform) return Status::invalidInput("the mission declares no <Platform>");
  try {
    auto platform = reg.create<Platform>(m.platform->component, m.platform->params);
    if (!platform) return Status::internal("a component factory returned nothing");
    return checkLogRate(log_rate_hz, platform->update_rate_hz());
  } catch (const std::exception& e) {
    return Status::invalidInput(where(*m.platform) + ": " + e.what());
  }
}

FlightResult flyMission(const Mission& m, const plugin::Registry& reg, const FlightOptions& o) {
  FlightResult res;
  const auto say = [&](const std::string& s) {
    if (o.message) o.message(s);
  };
  SimClock setup_clock;
  ComponentContext cctx;
  cctx.clock = &setup_clock;
  cctx.seed = o.seed.value_or(1);  // the only way a component gets the run's seed
  const ComponentDecl* current = nullptr;
  try {
    // Map and targets first: nothing flies until they are known.
    std::shared_ptr<WorldMap> map;
    if (m.map) {
      current = &*m.map;
      auto source = reg.create<MapSource>(m.map->component, m.map->params);
      source->activate(cctx);
      say("loading map " + m.map->file);
      auto r = source->load(m.map->file, Deadline::in(600.0), o.setup_progress);
      source->deactivate();
      if (!r.ok()) {
        res.status = Status(r.status.code(), where(*m.map) + " failed: " + r.status.reason());
        return res;
      }
      if (!r.map) {
        res.status = Status::internal(where(*m.map) + " failed: the map source returned no map");
        return res;
      }
      map = r.map;
    }
    // The platform before the targets: <Extract> selects among candidates its
    // vehicle can fly (feasible_only).
    current = &*m.platform;
    auto platform = reg.create<Platform>(m.platform->component, m.platform->params);
    current = nullptr;
    if (!platform) {
      res.status = Status::internal("a component factory returned nothing");
      return res;
    }
    if (o.log_rate_hz) {
      if (Status why = checkLogRate(*o.log_rate_hz, platform->update_rate_hz()); !why.ok()) {
        res.status = why;
        return res;
      }
    }
    res.targets = m.targets.listed;
    std::string extraction;  // for the event log, once it is open
    if (m.targets.extractor) {
      current = &*m.targets.extractor;
      ExtractedTargets ex = extractMissionTargets(m, reg, map, platform->info(), cctx,
                                                  o.setup_progress);
      if (!ex.status.ok()) {
        res.status = ex.status;
        return res;
      }
      std::set<std::string> ids;
      for (const auto& t : res.targets) ids.insert(t.id);
      for (auto t : ex.targets) {
        while (!ids.insert(t.id).second) t.id = "x_" + t.id;
        res.targets.push_back(std::move(t));
      }
      say(ex.message);
      extraction = ex.message;
      current = nullptr;
    }
    for (const auto& t : o.extra_targets) res.targets.push_back(t);
    // A resume keeps the rows of targets measured before: only if each is
    // still where it was (an extracted target from another scan is not).
    for (const auto& row : o.previous_rows) {
      for (const auto& t : res.targets) {
        if (t.id != row.target_id) continue;
        const double dp = (t.position - row.position).norm();
        const double dn = (t.normal.normalized() - row.normal.normalized()).norm();
        if (dp > 1e-3 || dn > 1e-3) {
          res.status = Status::invalidInput(fmt::format(
              "resume: target '{}' ({}) is not where the report has it (position {:.3f} m, "
              "normal {:.3f} off; another scan or map?); refusing to resume a different survey",
              t.id, t.source, dp, dn));
          return res;
        }
      }
    }
    for (const auto& t : res.targets) {
      if (const Status why = checkInspectable(m, t); !why.ok())
        say(fmt::format("warning: target '{}' cannot be inspected: {}", t.id, why.reason()));
    }

    RuntimeConfig cfg;
    cfg.out_dir = o.out_dir;
    cfg.realtime = o.realtime;
    cfg.seed = o.seed.value_or(1);
    if (o.log_rate_hz) cfg.log_rate_hz = *o.log_rate_hz;
    cfg.log_compress = o.log_compress;
    current = &*m.controller;
    auto controller =
        reg.create<InteractionController>(m.controller->component, m.controller->params);
    std::unique_ptr<NdtSensor> ndt;
    std::unique_ptr<ApproachPlanner> planner;
    if (m.ndt_sensor) {
      current = &*m.ndt_sensor;
      ndt = reg.create<NdtSensor>(m.ndt_sensor->component, m.ndt_sensor->params);
    }
    if (m.planner) {
      current = &*m.planner;
      planner = reg.create<ApproachPlanner>(m.planner->component, m.planner->params);
    }
    current = nullptr;
    if (!platform || !controller) {
      res.status = Status::internal("a component factory returned nothing");
      return res;
    }
    for (const auto& d : checkVehicle(m, reg, platform->info())) say(d.text());
    VehicleRuntime runtime(cfg, std::move(platform), std::move(controller), std::move(ndt),
                           std::move(planner), map);
    if (!extraction.empty()) runtime.event("extract", extraction);
    VehicleRuntimeAdapter adapter(runtime);
    res.simulated = runtime.vehicle().simulated;
    say(fmt::format("mission '{}': {} target(s), {}, logs in {}", m.name, res.targets.size(),
                    res.simulated ? "simulated" : "REAL VEHICLE",
                    o.out_dir.empty() ? "(none)" : o.out_dir));
    RunOptions ropt;
    ropt.previous_rows = o.previous_rows;
    ropt.stop = o.stop;
    ropt.progress = o.progress;
    ropt.on_report = o.on_report;
    MissionRunner runner(m, reg, adapter, res.targets, ropt);
    res.outcome = runner.run();
    runtime.flushLogs();
    res.record = runtime.recordError();
    res.status = Status::success();
  } catch (const std::exception& e) {
    // A component that could not be made from its declaration, or anything
    // else that threw while setting up (activation, logs).
    res.status = current != nullptr ? Status::invalidInput(where(*current) + ": " + e.what())
                                    : Status::internal(e.what());
  }
  return res;
}

}  // namespace aerondt::mission
