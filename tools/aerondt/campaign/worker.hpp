// A campaign worker flies several prepared run folders in one process, so
// that start-up and plugin loading (three quarters of a paper run's CPU time,
// tests/bench/campaign) are paid once per batch instead of once per run.
// Each run is flown exactly as `aerondt run MISSION --out DIR --seed S
// --quiet --no-plots` flies it (same files, same exit code: 0 completed, 1
// could not fly, 2 invalid mission, 3 aborted), its output in DIR/run.log,
// its outcome in DIR/outcome.json. A run that outlives `timeout_s` ends the
// worker with SIGALRM; a crash ends it with its signal: the campaign then
// records that run's outcome from the signal and re-queues the rest.
// Missions with a <Planner> are flown one per process: OMPL's seed is
// process-global (set once), so a second run in a process would differ
// from `aerondt run`.
#pragma once

#include "aerondt/plugin/registry.hpp"

#include <string>
#include <vector>

namespace aerondt::campaign {

/// Flies a run's mission into `out_dir` as `aerondt run --quiet --no-plots` does; its exit code.
[[nodiscard]] int flyInProcess(const plugin::Registry& registry, const std::string& mission,
                               const std::string& out_dir, unsigned seed);

/// The worker: each run folder in turn (draw.json gives mission and seed).
/// Returns 0; run outcomes are in the folders.
int runWorker(const plugin::Registry& registry, const std::vector<std::string>& run_dirs, double timeout_s);

namespace detail {
// Whether a mission::FlightResult says the flight took place, and why not.
// Written for both of its forms, the (ok, error) fields and the Status of
// the SDK-wide result type (ok(), status) that is replacing them; drop the
// first branch once every tree has the second.
template <class R>
[[nodiscard]] bool flown(const R& r) {
  if constexpr (requires { r.ok(); }) return r.ok();
  else return r.ok;
}
template <class R>
[[nodiscard]] std::string notFlownReason(const R& r) {
  if constexpr (requires { r.status.reason(); }) return r.status.reason();
  else return r.error;
}
}  // namespace detail

}  // namespace aerondt::campaign
