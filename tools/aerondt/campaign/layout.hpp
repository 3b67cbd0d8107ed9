// The folder of a campaign and of each of its runs, and the two small JSON
// files that make a run folder self-describing, so that `aerondt campaign
// merge` can gather run folders flown anywhere (GNU parallel, a Slurm array):
//   DIR/campaign.json        the mission, the VARY file, runs, seed
//   DIR/runs/NNN/draw.json   index, seed, the drawn values in column order,
//                            the mission's MaxForce, the command that flies it
//   DIR/runs/NNN/outcome.json  how the process ended (exit code or signal,
//                            timeout, wall time), written once it has
#pragma once

#include "campaign/vary.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace aerondt::campaign {

struct RunSpec {
  int index = 0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> drawn;  ///< column order
  double max_force_n = 8.0;                           ///< the mission's MaxForce guard
  std::vector<std::string> argv;                      ///< `aerondt run ...` of this run
};

/// How a run's process ended. Exit codes as shells report them: 128 + n for
/// signal n, 124 for a run killed at the timeout.
struct ProcessOutcome {
  int exit_code = -1;
  int signal = 0;          ///< 0: exited
  bool timed_out = false;
  double wall_s = 0.0;
  std::string error;       ///< could not be started
};
constexpr int kTimeoutExitCode = 124;

/// The JSON document in `path`, or nothing if it is missing or not JSON (a
/// run folder a kill left half-written is read as not there).
[[nodiscard]] std::optional<nlohmann::json> readJsonFile(const std::string& path);

[[nodiscard]] std::string runFolderName(int index, int runs);
void writeRunSpec(const std::string& run_dir, const RunSpec& s);
/// Throws ConfigError if missing or malformed.
[[nodiscard]] RunSpec readRunSpec(const std::string& run_dir);
void writeOutcome(const std::string& run_dir, const ProcessOutcome& o);
[[nodiscard]] std::optional<ProcessOutcome> readOutcome(const std::string& run_dir);
/// Shell-quoted command line (for people and GNU parallel; never executed by aerondt).
[[nodiscard]] std::string shellLine(const std::vector<std::string>& argv);

}  // namespace aerondt::campaign
