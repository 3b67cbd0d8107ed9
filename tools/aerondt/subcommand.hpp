// Subcommands register themselves at static-initialization time, so each
// cmd_*.cpp is self-contained (git style: `aerondt <sub> --help`).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace aerondt::cli {

/// Adds the subcommand to `app`; the callback it installs returns via exit code.
using SubcommandSetup = std::function<void(CLI::App& app, int& exit_code)>;

struct SubcommandEntry {
  std::string name;
  SubcommandSetup setup;
};

std::vector<SubcommandEntry>& subcommands();

struct RegisterSubcommand {
  RegisterSubcommand(std::string name, SubcommandSetup setup) {
    subcommands().push_back({std::move(name), std::move(setup)});
  }
};

}  // namespace aerondt::cli
