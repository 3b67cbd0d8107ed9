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
#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/component.hpp"
#include "aerondt/map/world_map.hpp"
#include "aerondt/mission/mission.hpp"
#include "aerondt/mission/runner.hpp"
#include "aerondt/plugin/registry.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace aerondt::mission {

struct FlightOptions {
  std::string out_dir;              ///< logs of the VehicleRuntime (flight.csv, events.jsonl, ...)
  std::optional<unsigned> seed;     ///< ComponentContext::seed of every component (unset: 1)
  bool realtime = false;
  /// flight.csv rows per second (unset: 200, the full rate; see
  /// RuntimeConfig::log_rate_hz). Set, it must divide the platform's update
  /// rate (checkLogRate): flyMission refuses it otherwise, InvalidInput.
  std::optional<double> log_rate_hz;
  bool log_compress = false;  ///< flight.csv.gz instead of flight.csv
  /// Resume: rows of the survey so far (a target measured there is not flown
  /// again; flyMission refuses, InvalidInput, when one is no longer where its
  /// row has it, e.g. extracted from another scan).
  std::vector<ReportRow> previous_rows;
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

/// The targets of the mission's <Extract> (or <Extractor>) on `map`: the
/// component run with ctx (its seed replaced by <Extract seed>), the
/// candidates selected by its regions (feasible_only: checked for `vehicle`).
/// What flyMission and `aerondt validate --map` call.
struct ExtractedTargets {
  Status status = Status::success();  ///< not ok: the extractor's code, naming the element
  std::vector<Target> targets;
  std::string message;  ///< one line: counts, and per region what was selected
};
/// Throws what the component's factory throws.
[[nodiscard]] ExtractedTargets extractMissionTargets(const Mission& mission,
                                                     const plugin::Registry& registry,
                                                     const std::shared_ptr<const WorldMap>& map,
                                                     const VehicleInfo& vehicle,
                                                     const ComponentContext& ctx,
                                                     const ProgressFn& progress);

/// checkLogRate(log_rate_hz, the update rate of the mission's platform): the
/// platform is created from its declaration to ask it (not activated: nothing
/// flies, nothing is written). InvalidInput naming the <Platform> if it cannot
/// be created. What `aerondt run --log-rate` checks before it writes anything.
[[nodiscard]] Status checkMissionLogRate(const Mission& mission, const plugin::Registry& registry,
                                         double log_rate_hz);

/// Never throws for run-time problems; component factories' exceptions are
/// caught and returned as `status`.
[[nodiscard]] FlightResult flyMission(const Mission& mission, const plugin::Registry& registry,
                                      const FlightOptions& options);

}  // namespace aerondt::mission
