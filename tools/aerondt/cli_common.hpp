// Helpers shared by the `aerondt` subcommands: the plugin host (created once,
// on first use, from --plugin-path directories and the default search path)
// and a terminal progress bar usable wherever a ProgressFn is expected.
//
//   auto* sub = app.add_subcommand("run", "...");
//   aerondt::cli::addPluginPathOption(*sub);            // --plugin-path DIR...
//   sub->callback([&] {
//     auto& reg = aerondt::cli::host().registry();
//     aerondt::cli::ProgressBar bar("planning");
//     plan(..., Deadline::in(30), bar);                  // bar is a ProgressFn
//   });
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/plugin/host.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace aerondt::cli {

/// Directories (or library files) given with --plugin-path, searched before
/// the default search path ($AERONDT_PLUGIN_PATH, then lib/aerondt/plugins).
std::vector<std::string>& pluginPaths();

/// Adds `--plugin-path DIR` (repeatable) to a subcommand. A global
/// `aerondt --plugin-path DIR <sub>` is always available too.
void addPluginPathOption(CLI::App& app, const std::string& name = "--plugin-path");

/// pluginPaths() then the default search path, without repeats.
std::vector<std::string> searchPath();

/// The host, created on first call (later --plugin-path values are ignored).
plugin::Host& host();

/// Prints one warning line per rejected plugin library to stderr (for
/// subcommands other than `plugins`, which lists them in full).
void warnRejected(plugin::Host& h);

/// Progress on stderr. On a terminal: one line redrawn in place, only when
/// its text changes. Otherwise (CI logs, pipes): a line per phase change and
/// per 10 % step. Copies share state, so it can be passed as a ProgressFn.
/// Thread safe.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label = "");
  void operator()(double fraction, const std::string& phase) const;
  /// Ends the line on a terminal. Also done when the last copy is destroyed.
  void finish() const;

 private:
  struct State;
  std::shared_ptr<State> state_;
};

}  // namespace aerondt::cli
