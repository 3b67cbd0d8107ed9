// Worker processes of a campaign: each job is a child process started with
// posix_spawn from an argv (no shell), in its own process group, its output
// in a log file, bounded by a timeout after which the whole group is killed.
// A crash or a timeout is that job's outcome, never the end of the pool.
//
//   std::vector<Job> jobs = ...;
//   runPool(jobs, /*parallel=*/2, /*timeout_s=*/120, [](const Job& j, const ProcessOutcome& o) {...});
#pragma once

#include "campaign/layout.hpp"

#include <functional>
#include <string>
#include <vector>

namespace aerondt::campaign {

struct Job {
  int id = 0;
  std::vector<std::string> argv;     ///< argv[0]: the executable's path
  std::string log_path;              ///< stdout and stderr
  std::vector<std::string> env;      ///< "NAME=value" added to the environment
};

/// Runs every job, at most `parallel` at once. `done` is called from this
/// thread as each ends, `tick` (if any) every few milliseconds meanwhile.
/// Returns early (killing what runs) once `stop` returns true; jobs not
/// finished then get no call.
void runPool(const std::vector<Job>& jobs, int parallel, double timeout_s,
             const std::function<void(const Job&, const ProcessOutcome&)>& done,
             const std::function<bool()>& stop = {}, const std::function<void()>& tick = {});

}  // namespace aerondt::campaign
