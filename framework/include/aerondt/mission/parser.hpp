// Loading and validating a mission file before flight. Every element,
// attribute, value range, component name and parameter is checked against the
// declarations in the Registry (built-in language elements declare theirs in
// mission/language.hpp); all errors found are returned at once, each naming
// file, line and what was expected. Bad input never crashes.
//
//   auto r = aerondt::mission::loadMission("missions/duct_survey.xml", host.registry());
//   for (const auto& d : r.diagnostics) std::cerr << d.text() << "\n";
//   if (r.ok()) run(*r.mission);
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/core/status.hpp"
#include "aerondt/mission/mission.hpp"
#include "aerondt/plugin/registry.hpp"

#include <optional>
#include <string>
#include <vector>

namespace aerondt::mission {

struct Diagnostic {
  enum class Severity { Error, Warning };
  Severity severity = Severity::Error;
  SourceLoc loc;
  std::string message;
  /// "file:line: message" (warnings prefixed with "warning: ").
  [[nodiscard]] std::string text() const;
};

struct LoadOptions {
  int max_depth = 32;                    ///< nesting of tree elements, includes and calls
  std::size_t max_file_bytes = 4u << 20;  ///< per file
  /// Read targets files (off for the fuzzer, which has no files).
  bool read_targets_files = true;
};

struct MissionLoadResult {
  std::optional<Mission> mission;  ///< set when there are no errors
  std::vector<Diagnostic> diagnostics;
  [[nodiscard]] bool ok() const { return mission.has_value(); }
  [[nodiscard]] int errorCount() const;
};

/// Reads and validates `path`. Never throws for bad input.
[[nodiscard]] MissionLoadResult loadMission(const std::string& path,
                                            const plugin::Registry& registry,
                                            const LoadOptions& options = {});
/// Same for a mission held in memory; `path` names it in errors and gives the
/// folder that includes and relative paths are resolved against.
[[nodiscard]] MissionLoadResult parseMission(const std::string& xml, const std::string& path,
                                             const plugin::Registry& registry,
                                             const LoadOptions& options = {});

/// Ok if the target can be inspected, else InvalidGoal with why not (outside
/// the geofence, normal beyond the probe's reach).
[[nodiscard]] Status checkInspectable(const Mission& m, const Target& t);
/// Warnings for every listed target that cannot be inspected.
[[nodiscard]] std::vector<Diagnostic> checkTargets(const Mission& m);

/// Warnings for what the mission asks of the vehicle that flies it beyond
/// that vehicle's geometry (a <Detach> twist larger than the cage lets the
/// body swing about the probe tip; the warning names the reachable maximum,
/// which is what is flown). `aerondt validate` and every flight run it.
[[nodiscard]] std::vector<Diagnostic> checkVehicle(const Mission& m,
                                                   const plugin::Registry& registry,
                                                   const VehicleInfo& vehicle);

}  // namespace aerondt::mission
