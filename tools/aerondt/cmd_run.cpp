// `aerondt run mission.xml --out DIR`: validates the mission, creates its
// components from the plugins, loads the map and the targets, and flies the
// tree on a VehicleRuntime (simulated by default). Progress on the terminal;
// Ctrl-C, SIGTERM and SIGHUP stop safely (back off, hover, write everything);
// the report is rewritten after every target; `--resume DIR` skips targets
// already measured. `--log-rate HZ` and `--log-compress` choose the flight
// log's rate and gzip it (flight.csv.gz). Exit codes: ExitCode below (README, "Safety").
#include "aerondt/core/error.hpp"
#include "aerondt/mission/metrics.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/flight.hpp"
#include "campaign/plot.hpp"
#include "campaign/spawn.hpp"
#include "cli_common.hpp"
#include "report_html/report_html.hpp"
#include "subcommand.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

namespace {

namespace fs = std::filesystem;
using namespace aerondt;
using namespace aerondt::mission;

struct Options {
  std::string mission;
  std::string out;
  std::string resume;
  std::string map;  ///< replaces the mission's <Map file>
  std::optional<unsigned> seed;
  std::string log_rate;  ///< --log-rate as typed: flight.csv rows per second (empty: 200, the full rate)
  bool log_compress = false;          ///< flight.csv.gz
  bool realtime = false;
  bool quiet = false;
  bool no_plots = false;
  bool force = false;
};

/// Exit codes of `aerondt run` (README, "The command line"; --help).
enum ExitCode : int {
  kAllMeasured = 0,     ///< every target measured
  kSomeNotMeasured = 1, ///< the mission finished, some target not measured
  kInvalidInput = 2,    ///< the mission, an option, --out or --resume is wrong; nothing flown
  kStoppedSafe = 3,     ///< stopped by a guard, or a sortie's end awaiting the battery swap; safe
  kInternal = 4,        ///< internal error (after a safe stop): a software fault, the report not written
  kUserStop = 130,      ///< stopped by the user (SIGINT, SIGTERM, SIGHUP): safe stop first
};

std::atomic<int> g_interrupts{0};
extern "C" void onSigint(int sig) {
  g_interrupts.fetch_add(1);
  std::signal(sig, SIG_DFL);  // a second one kills the process
}

std::string nextResumeDir(const std::string& out) {
  for (int i = 1;; ++i) {
    const fs::path p = fs::path(out) / fmt::format("resume_{}", i);
    if (!fs::exists(p)) return p.string();
  }
}

/// Terminal progress, throttled on the wall clock (this is the CLI, not control code).
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(const RunProgress& p) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const std::string key = fmt::format("{}/{}", p.target_id, p.step);
    const bool changed = key != last_key_;
    if (!changed && now - last_ < std::chrono::milliseconds(tty_ ? 200 : 5000)) return;
    last_ = now;
    last_key_ = key;
    std::string line =
        p.target_count > 0 && p.target_index > 0
            ? fmt::format("target {} of {} ({}): {:<14} t = {:7.1f} s", p.target_index,
                          p.target_count, p.target_id, p.step, p.t_s)
            : fmt::format("{:<14} t = {:7.1f} s", p.step, p.t_s);
    if (tty_) {
      std::cerr << "\r" << line << "\033[K" << std::flush;
    } else if (changed) {
      std::cerr << line << "\n";
    }
  }
  void done() {
    if (tty_ && !quiet_) std::cerr << "\n";
  }

 private:
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point last_{};
  std::string last_key_;
};

void plot(const std::string& dir, bool quiet) {
  if (!fs::exists("/usr/bin/python3")) return;
  const auto script =
      aerondt::campaign::findToolScript("plot_experiment.py", "AERONDT_PLOT_SCRIPT");
  if (!script) return;
  // An argv, no shell: the folder's name is never read as shell syntax.
  std::string error;
  const int rc = aerondt::campaign::runProcess(
      {{"/usr/bin/python3", *script, dir}, (fs::path(dir) / "plot.log").string(), {}, false}, error);
  if (rc != 0 && !quiet) {
    std::cerr << "aerondt run: plotting failed (see " << dir << "/plot.log); the run's files are complete\n";
  }
}

int runMission(const Options& o) {
  plugin::Host& host = aerondt::cli::host();
  const auto& reg = host.registry();
  if (!o.quiet) aerondt::cli::warnRejected(host);
  const auto loaded = loadMission(o.mission, reg);
  for (const auto& d : loaded.diagnostics) std::cerr << d.text() << "\n";
  if (!loaded.ok()) {
    std::cerr << o.mission << ": " << loaded.errorCount() << " error(s); not flying\n";
    return kInvalidInput;
  }
  Mission mission = *loaded.mission;
  if (!o.map.empty()) {
    if (!mission.map) {
      std::cerr << "aerondt run: --map " << o.map << ": mission '" << mission.name
                << "' declares no <Map> to replace (expected <Map component=... file=...>)\n";
      return kInvalidInput;
    }
    mission.map->file = o.map;
    if (!o.quiet) std::cerr << "map: " << o.map << " (--map, instead of the mission's)\n";
  }
  const Mission& m = mission;
  // --log-rate before anything is written: a number on the platform's tick grid.
  std::optional<double> log_rate_hz;
  if (!o.log_rate.empty()) {
    char* end = nullptr;
    const double hz = std::strtod(o.log_rate.c_str(), &end);
    const Status why = end == o.log_rate.c_str() || *end != '\0'
                           ? Status::invalidInput("not a number of rows per second")
                           : checkMissionLogRate(m, reg, hz);
    if (!why.ok()) {
      std::cerr << "aerondt run: --log-rate " << o.log_rate << ": " << why.reason()
                << "; not flying\n";
      return kInvalidInput;
    }
    log_rate_hz = hz;
  }
  const std::string out = o.out.empty() ? o.resume : o.out;
  if (out.empty()) {
    std::cerr << "aerondt run: --out DIR is required\n";
    return kInvalidInput;
  }
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    std::cerr << "aerondt run: --out " << out << " exists and is not a folder\n";
    return kInvalidInput;
  }
  if (o.resume.empty() && !o.force && fs::is_directory(out, ec) && !fs::is_empty(out, ec)) {
    std::cerr << "aerondt run: --out " << out << " is not empty; use --resume " << out
              << " to continue its survey or --force to overwrite it\n";
    return kInvalidInput;
  }
  fs::create_directories(out);

  std::vector<ReportRow> previous;
  // A folder left empty (killed before its first report commit) has nothing to resume.
  if (!o.resume.empty() && !fs::is_empty(o.resume, ec)) {
    try {
      const SurveyReport prev = readReport(o.resume);
      // The same mission, and each target it measured where it was.
      if (prev.mission != m.name) {
        std::cerr << "aerondt run: --resume " << o.resume << ": its report is of mission '"
                  << prev.mission << "', not '" << m.name << "'; refusing to mix them\n";
        return kInvalidInput;
      }
      for (const auto& row : prev.rows) {
        for (const auto& t : m.targets.listed) {
          if (t.id != row.target_id) continue;
          const double dp = (t.position - row.position).norm();
          const double dn = (t.normal.normalized() - row.normal.normalized()).norm();
          if (dp > 1e-3 || dn > 1e-3) {
            std::cerr << fmt::format(
                "aerondt run: --resume {}: target '{}' has moved since (position {:.3f} m, "
                "normal {:.3f} off the report's); refusing to resume a different survey\n",
                o.resume, t.id, dp, dn);
            return kInvalidInput;
          }
        }
      }
      previous = prev.rows;
    } catch (const ConfigError& e) {
      std::cerr << "aerondt run: --resume: " << e.what() << "\n";
      return kInvalidInput;
    }
  } else {
    // The first commit, before anything flies: a folder killed at any
    // instant from now on holds a report.json (of no target yet) to resume.
    try {
      SurveyReport empty;
      empty.mission = m.name;
      writeReport(out, empty);
    } catch (const std::exception& e) {
      std::cerr << "aerondt run: not flying, the report cannot be written: " << e.what() << "\n";
      return kInternal;
    }
  }
  // A resumed run's logs go next to the first run's instead of replacing them
  // (plain or compressed, each run's flight log is a whole file of its own).
  const bool logs_exist = fs::exists(fs::path(out) / "flight.csv") ||
                          fs::exists(fs::path(out) / "flight.csv.gz") ||
                          fs::exists(fs::path(out) / "events.jsonl");
  const std::string log_dir = !o.resume.empty() && logs_exist ? nextResumeDir(out) : out;
  fs::create_directories(log_dir);

  ProgressPrinter printer(o.quiet);
  FlightOptions fopt;
  fopt.out_dir = log_dir;
  fopt.seed = o.seed;
  fopt.realtime = o.realtime;
  fopt.log_rate_hz = log_rate_hz;
  fopt.log_compress = o.log_compress;
  fopt.previous_rows = previous;
  fopt.stop = [] { return g_interrupts.load() > 0; };
  fopt.progress = [&printer](const RunProgress& p) { printer(p); };
  if (!o.quiet) fopt.setup_progress = aerondt::cli::ProgressBar("setup");
  fopt.message = [&o](const std::string& s) {
    if (!o.quiet || s.rfind("warning", 0) == 0) std::cerr << s << "\n";
  };
  std::string report_error;
  fopt.on_report = [&](const SurveyReport& r) {
    try {
      writeReport(out, r);
    } catch (const std::exception& e) {
      report_error = e.what();
    }
  };
  g_interrupts = 0;
  // SIGTERM and SIGHUP (a closed terminal, a service stop) get the same
  // safe stop as Ctrl-C: back off, hover, then the record completed.
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, onSigint);
  const FlightResult flight = flyMission(m, reg, fopt);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, SIG_DFL);
  printer.done();
  if (!flight.ok()) {
    std::cerr << "aerondt run: " << flight.status.reason() << "\n";
    return flight.status.code() == StatusCode::InvalidInput ? kInvalidInput : kInternal;
  }
  const RunOutcome& outcome = flight.outcome;

  const auto metrics = writeMetrics(log_dir);
  if (!metrics.ok() && !o.quiet) std::cerr << "metrics: " << metrics.status.reason() << "\n";
  // The paper-style figure for a single target; a survey's per-target plots are report.html's cards.
  if (!o.no_plots && outcome.report.rows.size() <= 1) plot(log_dir, o.quiet);
  std::string html;
  if (!o.no_plots && report_error.empty()) {
    aerondt::report_html::Options ho;
    ho.out_dir = out;
    ho.mission_file = o.mission;
    ho.map_file = o.map;
    ho.registry = &reg;
    html = aerondt::report_html::writeReportHtmlWarn(ho, std::cerr, "aerondt run: ");
  }

  int measured = 0, unreachable = 0, failed = 0;
  for (const auto& r : outcome.report.rows) {
    measured += r.status == TargetStatus::Measured ? 1 : 0;
    unreachable += r.status == TargetStatus::Unreachable ? 1 : 0;
    failed += r.status == TargetStatus::Failed ? 1 : 0;
  }
  std::cout << fmt::format("{}: {} of {} target(s) measured, {} failed, {} unreachable; {}\n",
                           m.name, measured, outcome.report.rows.size(), failed, unreachable,
                           outcome.stopped_by_user
                               ? "stopped by the user (resume with --resume " + out + ")"
                           : outcome.aborted ? "aborted: " + outcome.status.reason()
                           : outcome.ok()    ? "completed"
                                          : "completed with failure: " + outcome.status.reason());
  std::cout << "report: " << (fs::path(out) / "report.csv").string() << ", "
            << (fs::path(out) / "report.json").string() << (html.empty() ? "" : ", " + html) << "\n";
  if (outcome.stopped_by_user) return kUserStop;
  if (!report_error.empty()) {
    std::cerr << "aerondt run: the report could not be written: " << report_error << "\n";
    return kInternal;
  }
  if (!flight.record.ok()) {
    // The flight went on (logging never stops the controller); the record has a gap.
    std::cerr << "aerondt run: a log could not be written, the record is incomplete: "
              << flight.record.reason() << "\n";
    return kInternal;
  }
  if (outcome.aborted) {
    return outcome.status.code() == StatusCode::Internal ? kInternal : kStoppedSafe;
  }
  return measured == static_cast<int>(outcome.report.rows.size()) ? kAllMeasured : kSomeNotMeasured;
}

const aerondt::cli::RegisterSubcommand reg("run", [](CLI::App& app, int& rc) {
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("run", "Fly a mission (simulated by default) and write the "
                                        "logs and the survey report into --out");
  sub->add_option("mission", opt->mission, "mission XML file")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", opt->out, "output folder (flight log, events, report.csv/json, metrics)");
  sub->add_option("--resume", opt->resume,
                  "continue the survey of this output folder: targets already measured are not "
                  "flown again (default --out: the same folder)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--map", opt->map,
                  "point cloud (or map file) replacing the mission's <Map file>, loaded by its "
                  "<Map> component with its parameters: e.g. a fresh `aerondt sim scan`; "
                  "<Extract> takes its targets from it")
      ->check(CLI::ExistingFile);
  sub->add_option("--seed", opt->seed,
                  "seed of the run: every component's ComponentContext::seed and the runtime's");
  sub->add_option("--log-rate", opt->log_rate,
                  "flight.csv rows per second (default 200, the full rate); must divide the "
                  "platform's update rate (1000 Hz simulated: 1000, 500, 250, 200, 125, 100, 50, "
                  "40, 25, 20, 10, ...). The flight, the report and truth.csv are the same at any rate")
      ->type_name("HZ");
  sub->add_flag("--log-compress", opt->log_compress,
                "write the flight log gzip-compressed as flight.csv.gz instead of flight.csv "
                "(streamed; zcat or pandas read it)");
  sub->add_flag("--realtime", opt->realtime, "pace with the wall clock");
  sub->add_flag("-q,--quiet", opt->quiet, "no progress output");
  sub->add_flag("--no-plots", opt->no_plots, "do not draw the PNG plots nor report.html");
  sub->add_flag("--force", opt->force, "write into a non-empty --out (its old files are replaced)");
  sub->footer(
      "Exit codes: 0 every target measured; 1 finished, some target not measured; 2 invalid\n"
      "input, nothing flown (a non-empty --out without --resume or --force included); 3 stopped\n"
      "by a guard, vehicle safe, or (a real vehicle) a sortie ended at home for the battery\n"
      "swap: --resume flies the next; 4 internal error (after a safe stop), or the report not\n"
      "written; 130 stopped by the user (SIGINT, SIGTERM, SIGHUP), after a safe stop.");
  aerondt::cli::addPluginPathOption(*sub);
  sub->callback([opt, &rc] {
    try {
      rc = runMission(*opt);
    } catch (const std::exception& e) {
      std::cerr << "aerondt run: error: " << e.what() << "\n";
      rc = kInternal;
    }
  });
});

}  // namespace
