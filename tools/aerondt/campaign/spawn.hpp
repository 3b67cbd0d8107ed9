// Child processes without a shell: an argv, never a command line, so no
// path or argument can be read as shell syntax (quotes, `;`, `$()`). The
// campaign's workers and `aerondt run`'s plot step start their children here.
//
//   std::string err;
//   const int rc = runProcess({{"/usr/bin/python3", script, dir}, dir + "/plot.log"}, err);
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace aerondt::campaign {

struct SpawnSpec {
  std::vector<std::string> argv;   ///< argv[0]: the executable's path (not searched in PATH)
  std::string output_path;         ///< stdout and stderr go here (truncated); empty: inherited
  std::vector<std::string> env;    ///< "NAME=value" added to the environment
  bool own_group = true;           ///< own process group, default signals, empty mask
};

/// Starts the child; its pid, or -1 with `error` set.
[[nodiscard]] pid_t spawnProcess(const SpawnSpec& spec, std::string& error);

/// Starts the child and waits for it: its exit code, 128 + signal if it was
/// killed, or -1 with `error` set if it could not be started.
[[nodiscard]] int runProcess(const SpawnSpec& spec, std::string& error);

}  // namespace aerondt::campaign
