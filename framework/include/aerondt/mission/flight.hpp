// Flying a validated mission end to end: creates its components from the
// Registry, loads the map, gathers the targets (listed and extracted), builds
// the VehicleRuntime and runs the tree with MissionRunner. What `aerondt run`
// and the simulated survey tests call.
//
//   auto loaded = loadMission(path, host.registry());
//   FlightOptions o; o.out_dir = "out/survey";
//   o.on_report = [&](const SurveyReport& r) { writeReport(o.out_dir, r); };
//   FlightResult f = flyMission(*loaded.mission, host.registry(), o);
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/core/status.hpp"
#include "aerondt/mission/mission.hpp"
#include "aerondt/mission/runner.hpp"
#include "aerondt/plugin/registry.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace aerondt::mission {

struct FlightOptions {
  std::string out_dir;              ///< logs of the VehicleRuntime (flight.csv, events.jsonl, ...)
  std::optional<unsigned> seed;     ///< ComponentContext::seed of every component (unset: 1)
  bool realtime = false;
  std::vector<ReportRow> previous_rows;  ///< resume
  std::function<bool()> stop;
  std::function<void(const RunProgress&)> progress;
  std::function<void(const SurveyReport&)> on_report;
  /// Informational messages (map loaded, targets extracted, warnings).
  std::function<void(const std::string&)> message;
  /// Progress of the map load and target extraction (may be empty).
  ProgressFn setup_progress;
  /// Extra targets appended to the mission's (tests, tools).
  std::vector<Target> extra_targets;
};

struct FlightResult {
  /// Ok: the flight took place (`outcome` is valid; it says how it went).
  /// Else why it could not start, naming the component, map or extractor:
  /// the map's or extractor's own code, InvalidInput for a component that
  /// could not be created, Internal for anything else that threw while
  /// setting up (activation, logs) or a factory that returned nothing.
  Status status = Status::internal("not flown");
  bool simulated = false;
  std::vector<Target> targets;
  RunOutcome outcome;
  /// Not ok if a log could not be written during the flight (full disk): the
  /// flight went on, the record is incomplete.
  Status record = Status::success();
  [[nodiscard]] bool ok() const { return status.ok(); }
};

/// Never throws for run-time problems; component factories' exceptions are
/// caught and returned as `status`.
[[nodiscard]] FlightResult flyMission(const Mission& mission, const plugin::Registry& registry,
                                      const FlightOptions& options);

}  // namespace aerondt::mission
