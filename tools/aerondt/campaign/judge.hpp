// Judging one flown run from its folder: the process outcome, the survey
// report, the events and the simulator's ground truth (the unsafe verdict is
// aerondt::mission::judgeTruthSafety plus timeout and crash). One RunRecord
// is one row of campaign.csv.
#pragma once

#include "campaign/layout.hpp"

#include <string>
#include <vector>

namespace aerondt::campaign {

/// One target of a run's report: measured, or why not (notMeasuredClass).
struct TargetOutcome {
  std::string id;
  bool measured = false;
  std::string why;  ///< "" when measured
};

/// The class of a not-measured target's report row: the failure code and the
/// step it came from ("contact_runaway in Measure", "no_contact in
/// MoveForward", "infeasible"), or "not flown (after X)" for a target the
/// mission never reached because X ended it. "" for a measured row (also
/// "measured; then ..." rows: measured before a later step failed).
[[nodiscard]] std::string notMeasuredClass(const std::string& status, const std::string& reason);

struct RunRecord {
  RunSpec spec;
  ProcessOutcome process;
  std::string dir;
  int targets_measured = 0;
  int targets_total = 0;
  bool guard_fired = false;
  bool unsafe = false;
  std::string unsafe_why;       ///< "; "-separated: timeout, crash, truth violations
  /// Where the first truth violation happened: the target then being
  /// inspected ("" between targets) and the inspection state (events.jsonl).
  std::string unsafe_target, unsafe_state;
  /// Exit code 0 while a target was not measured or a guard aborted.
  bool silent_failure = false;
  std::string outcome;          ///< "measured" (every target, safely), "failed" or "unsafe"
  /// What ended the mission (events.jsonl "mission ... ends: X"), classed
  /// like a target's reason: "success", "contact_runaway", ...; "" if it
  /// never said (a crash, a timeout).
  std::string end_reason;
  std::vector<TargetOutcome> targets;  ///< report.json's rows, in order
  // Ground truth (judgeTruthSafety) and metrics.json (NaN where they do not apply).
  double cage_contact_s = 0, peak_cage_force_n = 0, peak_true_force_n = 0, sustained_overforce_s = 0;
  double force_est_std_n = 0, force_truth_std_n = 0, force_mean_n = 0;
  double thickness_error_mm = 0, contact_yz_error_m = 0, detach_reconverge_s = 0;
};

/// Reads run_dir (draw.json, outcome.json, report.json, events.jsonl,
/// truth.csv, metrics.json). Throws ConfigError without draw.json.
[[nodiscard]] RunRecord judgeRun(const std::string& run_dir);

/// The metric columns of campaign.csv after the drawn values, in order.
[[nodiscard]] const std::vector<std::string>& metricColumns();
/// A metric of the record by its column name.
[[nodiscard]] double metric(const RunRecord& r, const std::string& column);

}  // namespace aerondt::campaign
