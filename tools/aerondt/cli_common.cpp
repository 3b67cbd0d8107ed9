#include "cli_common.hpp"

#include "subcommand.hpp"

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>

namespace aerondt::cli {

std::vector<std::string>& pluginPaths() {
  static std::vector<std::string> paths;
  return paths;
}

void addPluginPathOption(CLI::App& app, const std::string& name) {
  app.add_option(name, pluginPaths(),
                 "Extra plugin directory or library, searched before the default path "
                 "($AERONDT_PLUGIN_PATH, then lib/aerondt/plugins); repeatable")
      ->allow_extra_args(false)
      ->type_name("DIR");
}

std::vector<std::string> searchPath() {
  std::vector<std::string> dirs;
  const auto push = [&](const std::string& d) {
    if (!d.empty() && std::find(dirs.begin(), dirs.end(), d) == dirs.end()) dirs.push_back(d);
  };
  for (const auto& d : pluginPaths()) {
    std::error_code ec;
    const auto abs = std::filesystem::absolute(d, ec);
    push(ec ? d : abs.lexically_normal().string());
  }
  for (const auto& d : plugin::Loader::defaultSearchPath()) push(d);
  return dirs;
}

plugin::Host& host() {
  static std::unique_ptr<plugin::Host> h;
  if (!h) {
    std::vector<std::string> dirs = searchPath();
    if (dirs.empty()) dirs.push_back("");  // an empty list would mean "default" again
    h = std::make_unique<plugin::Host>(dirs);
  }
  return *h;
}

void warnRejected(plugin::Host& h) {
  for (const auto& r : h.loader().rejected()) {
    std::cerr << "aerondt: warning: plugin " << r.library << " rejected: " << r.status.reason()
              << "\n";
  }
}

namespace {
// A global `aerondt --plugin-path DIR <subcommand>`; fallthrough lets each
// subcommand also accept it after its name. Named "" so it is set up first.
const RegisterSubcommand global_options("", [](CLI::App& app, int& /*rc*/) {
  addPluginPathOption(app);
  app.fallthrough();
});

int terminalWidth() {
  winsize w{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col >= 20) return w.ws_col;
  return 80;
}
}  // namespace

struct ProgressBar::State {
  std::mutex mutex;
  std::string label;
  bool tty = isatty(STDERR_FILENO) != 0;
  std::string last;  // last text drawn (tty) or printed
  std::string last_phase;
  int last_decile = -1;
  bool open_line = false;  // tty line drawn and not yet ended

  void finish() {
    if (open_line) {
      std::fputc('\n', stderr);
      std::fflush(stderr);
      open_line = false;
    }
  }
  ~State() { finish(); }
};

ProgressBar::ProgressBar(std::string label) : state_(std::make_shared<State>()) {
  state_->label = std::move(label);
}

void ProgressBar::operator()(double fraction, const std::string& phase) const {
  State& s = *state_;
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  const int percent = static_cast<int>(std::floor(f * 100.0));
  std::lock_guard<std::mutex> lock(s.mutex);
  const std::string prefix = s.label.empty() ? "" : s.label + " ";
  if (s.tty) {
    const int width = terminalWidth();
    const int bar = 24;
    const int filled = static_cast<int>(std::round(f * bar));
    std::string text = fmt::format("{}[{}{}] {:3d}% {}", prefix, std::string(filled, '#'),
                                   std::string(bar - filled, '-'), percent, phase);
    if (static_cast<int>(text.size()) > width - 1) text.resize(width - 1);
    if (text == s.last) return;
    const std::size_t pad = s.last.size() > text.size() ? s.last.size() - text.size() : 0;
    std::fprintf(stderr, "\r%s%s", text.c_str(), std::string(pad, ' ').c_str());
    std::fflush(stderr);
    s.last = std::move(text);
    s.open_line = true;
    return;
  }
  const int decile = percent / 10;
  if (phase == s.last_phase && decile == s.last_decile) return;
  s.last_phase = phase;
  s.last_decile = decile;
  std::fprintf(stderr, "%s%3d%% %s\n", prefix.c_str(), percent, phase.c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  state_->finish();
}

}  // namespace aerondt::cli
