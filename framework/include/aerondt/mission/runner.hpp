// Executes a validated Mission's behaviour tree on a StepRuntime: Sequence,
// Fallback, Retry, Timeout (on mission time), ForEachTarget with its order and
// failure policy, Call; steps are created from the Registry per execution.
// Installs the mission's guards, fills one report row per target and hands
// the report over after every target; skips targets already measured (resume).
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/mission/mission.hpp"
#include "aerondt/mission/report.hpp"
#include "aerondt/mission/step_runtime.hpp"
#include "aerondt/plugin/registry.hpp"

#include <functional>
#include <set>
#include <string>
#include <vector>

namespace aerondt::mission {

struct RunProgress {
  int target_index = 0;   ///< 1-based; 0 outside ForEachTarget
  int target_count = 0;
  std::string target_id;
  std::string step;       ///< element of the running step
  double t_s = 0.0;       ///< mission time
};

struct RunOptions {
  std::function<bool()> stop;                  ///< user stop (Ctrl-C); may be empty
  std::vector<ReportRow> previous_rows;        ///< resume: rows of the stopped run
  std::function<void(const RunProgress&)> progress;
  /// Called after every target with the report so far (and once at the end).
  std::function<void(const SurveyReport&)> on_report;
};

struct RunOutcome {
  bool completed = false;        ///< the tree ran to its end
  bool stopped_by_user = false;
  bool aborted = false;          ///< on_failure=abort or a return-home guard
  /// Ok when the root succeeded; else Cancelled (stopped by the user),
  /// Timeout (a <Timeout> expired) or Aborted (a step or guard), with the
  /// reason naming the element.
  Status status = Status::internal("not run");
  SurveyReport report;
  [[nodiscard]] bool ok() const { return status.ok(); }
};

class MissionRunner {
 public:
  /// `targets`: the mission's targets, resolved by the caller (listed ones and
  /// those of the extractor).
  MissionRunner(const Mission& mission, const plugin::Registry& registry, StepRuntime& runtime,
                std::vector<Target> targets, RunOptions options = {});
  ~MissionRunner();
  MissionRunner(const MissionRunner&) = delete;
  MissionRunner& operator=(const MissionRunner&) = delete;

  RunOutcome run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Visiting order from `start`: as listed, greedy nearest neighbour, or the
/// planner's tour if available (else nearest neighbour). Returns indices.
[[nodiscard]] std::vector<std::size_t> orderTargets(const std::vector<Target>& targets,
                                                    TargetOrder order,
                                                    const Eigen::Vector3d& start);

}  // namespace aerondt::mission
