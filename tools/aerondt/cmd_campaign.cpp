// `aerondt campaign MISSION --vary VARY --runs N --out DIR`: flies a mission
// N times over randomized vehicles, worlds, map errors and controller
// beliefs (run k: seed S+k), each run with its own world, vehicle and mission
// files in DIR/runs/NNN (flown again alone by the `aerondt run` command in its
// draw.json), flown by worker processes (campaign/worker.hpp) and bounded by
// a timeout; judges every run from the simulator's ground truth and writes
// campaign.csv, summary.json and summary.png. `--emit-jobs FILE` writes one
// self-contained command line per run instead (GNU parallel, Slurm) and
// `aerondt campaign merge DIR... --out DIR` gathers what they flew.
#include "aerondt/core/error.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/truth_safety.hpp"
#include "campaign/apply_draw.hpp"
#include "campaign/fault_injection.hpp"
#include "campaign/judge.hpp"
#include "campaign/plot.hpp"
#include "campaign/pool.hpp"
#include "campaign/summary.hpp"
#include "campaign/worker.hpp"
#include "cli_common.hpp"
#include "subcommand.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <thread>

namespace {

namespace fs = std::filesystem;
using namespace aerondt;
using namespace aerondt::campaign;

struct Options {
  std::string mission, vary, out, keep = "failed", emit_jobs;
  int runs = 0;
  int jobs = 0;
  int runs_per_worker = 0;
  std::uint64_t seed = 1;
  double timeout_s = 120.0;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  std::vector<std::string> fly_dirs;
};

std::atomic<int> g_interrupts{0};
extern "C" void onCampaignSigint(int) { g_interrupts.fetch_add(1); }

std::string selfExe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("aerondt") : p.string();
}

/// Progress on stderr: runs done, unsafe so far, ETA. Redrawn in place on a
/// terminal, a line per 10 % (or 30 s) otherwise.
class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(::isatty(STDERR_FILENO) != 0), t0_(Clock::now()) {}
  void update(int done, int unsafe) {
    const double el = std::chrono::duration<double>(Clock::now() - t0_).count();
    const double eta = done > 0 ? el / done * (total_ - done) : 0.0;
    const std::string line = fmt::format("campaign: {}/{} runs done, {} unsafe, {:.0f} s elapsed, ETA {:.0f} s",
                                         done, total_, unsafe, el, eta);
    const int decile = total_ > 0 ? 10 * done / total_ : 10;
    if (tty_) {
      std::cerr << "\r" << line << "\033[K" << std::flush;
    } else if (decile != last_decile_ || el - last_line_s_ > 30.0 || done == total_) {
      std::cerr << line << "\n";
      last_decile_ = decile;
      last_line_s_ = el;
    }
  }
  void finish() {
    if (tty_) std::cerr << "\n";
  }

 private:
  using Clock = std::chrono::steady_clock;
  int total_;
  bool tty_;
  Clock::time_point t0_;
  int last_decile_ = -1;
  double last_line_s_ = 0.0;
};

/// The run folders under the given campaign or run folders, by index.
std::vector<std::string> runFolders(const std::vector<std::string>& dirs) {
  std::vector<std::string> out;
  for (const auto& d : dirs) {
    if (fs::is_regular_file(fs::path(d) / "draw.json")) {
      out.push_back(d);
      continue;
    }
    const fs::path runs = fs::path(d) / "runs";
    if (!fs::is_directory(runs)) throw ConfigError(d, 0, "neither a campaign folder (runs/) nor a run folder (draw.json)");
    std::vector<std::string> here;
    for (const auto& e : fs::directory_iterator(runs))
      if (e.is_directory() && fs::is_regular_file(e.path() / "draw.json")) here.push_back(e.path().string());
    std::sort(here.begin(), here.end());
    out.insert(out.end(), here.begin(), here.end());
  }
  return out;
}

/// campaign.csv, summary.json, summary.png into `out`; prints the headline.
void writeOutputs(const std::string& out, const CampaignInfo& info, std::vector<RunRecord> records) {
  std::sort(records.begin(), records.end(), [](const auto& a, const auto& b) { return a.spec.index < b.spec.index; });
  fs::create_directories(out);
  writeCampaignCsv((fs::path(out) / "campaign.csv").string(), records);
  const auto s = summarize(info, records);
  writeSummaryJson((fs::path(out) / "summary.json").string(), s);
  const std::string warn = plotCampaign(out);
  if (!warn.empty()) std::cerr << "aerondt campaign: warning: " << warn << "\n";
  std::cout << fmt::format("{} runs: {} of {} targets measured ({:.1f} %), {} runs fully measured, {} unsafe, {} silent failures\n",
                           records.size(), s["targets_measured"].get<int>(), s["targets_total"].get<int>(),
                           s["measured_fraction"].is_number() ? 100.0 * s["measured_fraction"].get<double>() : 0.0,
                           s["runs_measured"].get<int>(), s["unsafe"].get<int>(), s["silent_failures"].get<int>());
  for (const auto& [why, n] : s["unsafe_why"].items()) std::cout << fmt::format("  unsafe: {} x {}\n", n.get<int>(), why);
  for (const auto& [where, n] : s["unsafe_at"].items()) std::cout << fmt::format("  unsafe at: {} x {}\n", n.get<int>(), where);
  // What the campaign lost, most first (all of it in summary.json).
  const auto most = [](const nlohmann::json& counts) {
    std::vector<std::pair<int, std::string>> v;
    for (const auto& [k, n] : counts.items()) v.emplace_back(n.get<int>(), k);
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    if (v.size() > 5) v.resize(5);
    return v;
  };
  for (const auto& [n, why] : most(s["runs_ended_by"])) std::cout << fmt::format("  runs ended by: {} x {}\n", n, why);
  for (const auto& [n, why] : most(s["not_measured_why"])) std::cout << fmt::format("  not measured: {} x {}\n", n, why);
  std::cout << "outputs: " << (fs::path(out) / "campaign.csv").string() << ", summary.json"
            << (fs::exists(fs::path(out) / "summary.png") ? ", summary.png" : "") << "\n";
}

/// Flies one prepared run folder as a child process and records how it ended.
ProcessOutcome flyRunFolder(const RunSpec& spec, const std::string& dir, double timeout_s) {
  Job job;
  job.id = spec.index;
  job.argv = spec.argv;
  job.log_path = (fs::path(dir) / "run.log").string();
  job.env = injectedFaultEnv(spec.index);
  ProcessOutcome outcome;
  runPool({job}, 1, timeout_s, [&](const Job&, const ProcessOutcome& o) { outcome = o; });
  writeOutcome(dir, outcome);
  return outcome;
}

int runCampaign(const Options& o) {
  if (o.mission.empty() || o.vary.empty() || o.out.empty() || o.runs <= 0) {
    std::cerr << "aerondt campaign: MISSION, --vary, --runs (> 0) and --out are required (see --help)\n";
    return 2;
  }
  if (o.keep != "failed" && o.keep != "all" && o.keep != "none") {
    std::cerr << "aerondt campaign: --keep must be failed, all or none\n";
    return 2;
  }
  if (fs::exists(fs::path(o.out) / "campaign.json")) {
    std::cerr << "aerondt campaign: " << o.out << " already holds a campaign; give another --out\n";
    return 2;
  }
  plugin::Host& host = aerondt::cli::host();
  aerondt::cli::warnRejected(host);
  CampaignInputs in;
  in.mission_path = fs::absolute(o.mission).lexically_normal().string();
  {
    auto loaded = mission::loadMission(in.mission_path, host.registry());
    for (const auto& d : loaded.diagnostics) std::cerr << d.text() << "\n";
    if (!loaded.ok()) return 2;
    in.mission = std::move(*loaded.mission);
  }
  if (!in.mission.platform || in.mission.platform->component != "sim") {
    std::cerr << "aerondt campaign: " << o.mission << ": a campaign varies the simulator: <Platform component=\"sim\"> expected\n";
    return 2;
  }
  in.vary = loadVaryFile(o.vary);
  in.vary.file = fs::absolute(o.vary).lexically_normal().string();
  double max_force_n = mission::SafetyLimits{}.max_force_n;
  for (const auto& g : in.mission.guards)
    if (g.type == mission::GuardDecl::Type::MaxForce) max_force_n = g.value;

  const fs::path out = fs::absolute(o.out);
  fs::create_directories(out / "runs");
  CampaignInfo info{in.mission_path, in.vary.file, o.runs, o.seed};
  writeCampaignInfo(out.string(), info);

  // Every run's files first: a VARY error shows before anything flies.
  const std::string exe = selfExe();
  std::vector<RunSpec> specs;
  std::vector<std::string> dirs;
  for (int k = 0; k < o.runs; ++k) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
    const Draw d = drawRun(in.vary, seed);
    const std::string dir = (out / "runs" / runFolderName(k, o.runs)).string();
    const RunFiles files = writeRunFiles(in, d, k, dir);
    RunSpec s;
    s.index = k;
    s.seed = seed;
    s.drawn = d.values;
    s.max_force_n = max_force_n;
    // --force: the run's folder already holds its mission and spec (aerondt
    // run refuses a non-empty --out otherwise).
    s.argv = {exe,    "run",     files.mission, "--out", files.dir, "--seed", std::to_string(seed),
              "--quiet", "--no-plots", "--force"};
    for (const auto& p : aerondt::cli::pluginPaths()) {
      s.argv.push_back("--plugin-path");
      s.argv.push_back(fs::absolute(p).string());
    }
    writeRunSpec(dir, s);
    if (k == 0 || k + 1 == o.runs) {  // the written mission must validate
      auto check = mission::loadMission(files.mission, host.registry());
      if (!check.ok()) {
        for (const auto& diag : check.diagnostics) std::cerr << diag.text() << "\n";
        std::cerr << "aerondt campaign: the mission written for run " << k << " does not validate\n";
        return 2;
      }
    }
    specs.push_back(s);
    dirs.push_back(dir);
  }

  if (!o.emit_jobs.empty()) {
    std::ofstream jobs(o.emit_jobs);
    for (std::size_t k = 0; k < specs.size(); ++k) {
      jobs << shellLine({exe, "campaign", "fly", dirs[k], "--timeout", fmt::format("{}", o.timeout_s)}) << "\n";
    }
    if (!jobs) throw ConfigError(o.emit_jobs, 0, "cannot write");
    std::cout << fmt::format("{} runs prepared in {}; one command line per run in {}:\n"
                             "  parallel --jobs {} < {}      (or a Slurm array: line $SLURM_ARRAY_TASK_ID + 1)\n"
                             "then: {} campaign merge {} --out {}\n",
                             specs.size(), out.string(), o.emit_jobs, std::max(1u, std::thread::hardware_concurrency()),
                             o.emit_jobs, exe, out.string(), out.string());
    return 0;
  }

  // Workers fly batches of runs, each batch in one process (worker.hpp):
  // start-up and plugin loading are most of a short run's time.
  const int parallel = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool one_per_process = in.mission.planner.has_value();
  const int batch = one_per_process ? 1
                    : o.runs_per_worker > 0 ? o.runs_per_worker
                                            : std::clamp((o.runs + 3 * parallel - 1) / (3 * parallel), 1, 16);
  std::vector<RunRecord> records;
  std::set<int> judged;
  int unsafe = 0;
  Progress progress(o.runs);
  progress.update(0, 0);
  const auto judge = [&](int k) {
    const std::string& dir = dirs[static_cast<std::size_t>(k)];
    RunRecord r = judgeRun(dir);
    judged.insert(k);
    unsafe += r.unsafe ? 1 : 0;
    const bool good = r.outcome == "measured" && !r.silent_failure;
    if (o.keep == "none" || (o.keep == "failed" && good)) fs::remove_all(dir);
    records.push_back(std::move(r));
    progress.update(static_cast<int>(records.size()), unsafe);
  };
  auto last_poll = std::chrono::steady_clock::now();
  const auto poll = [&] {  // runs finished inside a batch that is still flying
    const auto now = std::chrono::steady_clock::now();
    if (now - last_poll < std::chrono::milliseconds(250)) return;
    last_poll = now;
    for (int k = 0; k < o.runs; ++k) {
      if (!judged.count(k) && fs::exists(fs::path(dirs[static_cast<std::size_t>(k)]) / "outcome.json")) judge(k);
    }
  };
  g_interrupts = 0;
  std::signal(SIGINT, onCampaignSigint);
  std::vector<int> todo(static_cast<std::size_t>(o.runs));
  for (int k = 0; k < o.runs; ++k) todo[static_cast<std::size_t>(k)] = k;
  fs::create_directories(out / "workers");
  while (!todo.empty() && g_interrupts.load() == 0) {
    std::vector<Job> jobs;
    std::vector<std::vector<int>> members;
    for (std::size_t i = 0; i < todo.size(); i += static_cast<std::size_t>(batch)) {
      Job j;
      j.id = static_cast<int>(members.size());
      members.emplace_back(todo.begin() + static_cast<std::ptrdiff_t>(i),
                           todo.begin() + static_cast<std::ptrdiff_t>(std::min(todo.size(), i + static_cast<std::size_t>(batch))));
      j.argv = {exe, "campaign", "worker", "--timeout", fmt::format("{}", o.timeout_s)};
      for (const auto& p : aerondt::cli::pluginPaths()) {
        j.argv.push_back("--plugin-path");
        j.argv.push_back(fs::absolute(p).string());
      }
      for (int k : members.back()) j.argv.push_back(dirs[static_cast<std::size_t>(k)]);
      j.log_path = (out / "workers" / (runFolderName(members.back().front(), o.runs) + ".log")).string();
      jobs.push_back(std::move(j));
    }
    std::vector<int> again;
    runPool(
        jobs, parallel, o.timeout_s * batch + 60.0,
        [&](const Job& j, const ProcessOutcome& po) {
          bool culprit_found = false;
          for (int k : members[static_cast<std::size_t>(j.id)]) {
            if (judged.count(k)) continue;
            const std::string& dir = dirs[static_cast<std::size_t>(k)];
            if (readOutcome(dir)) {
              judge(k);
            } else if (!culprit_found) {
              // The run in flight when the worker ended: its outcome is the worker's end.
              culprit_found = true;
              ProcessOutcome r = po;
              if (po.signal == SIGALRM || po.timed_out) {
                r.timed_out = true;
                r.exit_code = kTimeoutExitCode;
                r.wall_s = o.timeout_s;
              } else if (po.signal == 0 && po.error.empty()) {
                r.error = fmt::format("the worker ended (exit code {}) without recording this run", po.exit_code);
              }
              writeOutcome(dir, r);
              judge(k);
            } else {
              again.push_back(k);  // not flown yet: the next round
            }
          }
        },
        [] { return g_interrupts.load() > 0; }, poll);
    todo = again;
  }
  std::signal(SIGINT, SIG_DFL);
  progress.finish();
  if (g_interrupts.load() > 0) std::cerr << "aerondt campaign: interrupted; summarizing the " << records.size() << " runs done\n";
  writeOutputs(out.string(), info, std::move(records));
  return g_interrupts.load() > 0 ? 130 : 0;
}

int mergeCampaigns(const Options& o) {
  if (o.merge_out.empty()) {
    std::cerr << "aerondt campaign merge: --out DIR is required\n";
    return 2;
  }
  std::map<int, RunRecord> by_index;
  int never = 0;
  for (const auto& dir : runFolders(o.merge_dirs)) {
    RunRecord r = judgeRun(dir);
    if (!readOutcome(dir)) {
      ++never;
      continue;
    }
    if (by_index.count(r.spec.index)) {
      std::cerr << "aerondt campaign merge: warning: run " << r.spec.index << " twice (" << by_index.at(r.spec.index).dir
                << ", " << dir << "); keeping the first\n";
      continue;
    }
    by_index.emplace(r.spec.index, std::move(r));
  }
  if (never > 0) std::cerr << "aerondt campaign merge: warning: " << never << " run folder(s) never flown (no outcome.json), left out\n";
  CampaignInfo info = readCampaignInfo(o.merge_dirs.front());
  std::vector<RunRecord> records;
  for (auto& [k, r] : by_index) records.push_back(std::move(r));
  info.runs = static_cast<int>(records.size());
  writeOutputs(o.merge_out, info, std::move(records));
  return 0;
}

int flyFolders(const Options& o) {
  for (const auto& dir : o.fly_dirs) {
    const RunSpec spec = readRunSpec(dir);
    const ProcessOutcome po = flyRunFolder(spec, dir, o.timeout_s);
    std::cout << fmt::format("run {} (seed {}): exit code {}{}, {:.1f} s\n", spec.index, spec.seed, po.exit_code,
                             po.timed_out ? " (timeout)" : po.signal ? fmt::format(" (signal {})", po.signal) : "", po.wall_s);
  }
  return 0;
}

const aerondt::cli::RegisterSubcommand reg("campaign", [](CLI::App& app, int& rc) {
  // The hidden test hook (fault_injection.hpp) acts in every aerondt process.
  honourInjectedFault();
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "campaign",
      "Robustness campaign: fly MISSION --runs times over the distributions of --vary (run k: seed "
      "S+k), judge each run from the simulator's ground truth, write campaign.csv, summary.json, "
      "summary.png into --out");
  sub->add_option("mission", opt->mission, "mission XML file (Platform \"sim\")")->check(CLI::ExistingFile);
  sub->add_option("--vary", opt->vary, "VARY file (see missions/campaigns/robustness.xml)")->check(CLI::ExistingFile);
  sub->add_option("--runs", opt->runs, "number of runs");
  sub->add_option("--jobs", opt->jobs, "worker processes (default: all cores)");
  sub->add_option("--seed", opt->seed, "seed of run 0 (run k: seed + k)");
  sub->add_option("--out", opt->out, "output folder (must not hold a campaign yet)");
  sub->add_option("--keep", opt->keep, "run folders to keep: failed (failed, unsafe, silent), all, none");
  sub->add_option("--emit-jobs", opt->emit_jobs,
                  "prepare the runs and write one self-contained command line per run into FILE "
                  "instead of flying them (GNU parallel, Slurm); then `campaign merge`");
  sub->add_option("--timeout", opt->timeout_s, "wall-clock limit of one run, s (then killed: unsafe)");
  sub->add_option("--runs-per-worker", opt->runs_per_worker,
                  "runs one worker process flies in turn (default: runs / (3 jobs), at most 16; "
                  "1 for missions with a <Planner>)");
  aerondt::cli::addPluginPathOption(*sub);
  sub->require_subcommand(0, 1);

  auto* merge = sub->add_subcommand("merge", "Gather flown run folders (campaign folders or runs/NNN) into campaign.csv, summary.json, summary.png");
  merge->add_option("dirs", opt->merge_dirs, "campaign or run folders")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", opt->merge_out, "output folder")->required();

  auto* fly = sub->add_subcommand("fly", "Fly prepared run folders (the lines of --emit-jobs) and record how each ended");
  fly->add_option("dirs", opt->fly_dirs, "run folders (DIR/runs/NNN)")->required()->check(CLI::ExistingDirectory);
  fly->add_option("--timeout", opt->timeout_s, "wall-clock limit of one run, s");

  auto* worker = sub->add_subcommand("worker", "Fly run folders in this process (started by the campaign)");
  worker->group("");  // hidden: an implementation detail of --jobs
  worker->add_option("dirs", opt->fly_dirs, "run folders")->required();
  worker->add_option("--timeout", opt->timeout_s, "wall-clock limit of one run, s (then SIGALRM)");
  aerondt::cli::addPluginPathOption(*worker);

  auto guarded = [&rc](const std::function<int()>& f, const char* what) {
    try {
      rc = f();
    } catch (const std::exception& e) {
      std::cerr << what << ": error: " << e.what() << "\n";
      rc = 2;
    }
  };
  merge->callback([opt, guarded] { guarded([&] { return mergeCampaigns(*opt); }, "aerondt campaign merge"); });
  fly->callback([opt, guarded] { guarded([&] { return flyFolders(*opt); }, "aerondt campaign fly"); });
  worker->callback([opt, guarded] {
    guarded([&] { return runWorker(aerondt::cli::host().registry(), opt->fly_dirs, opt->timeout_s); },
            "aerondt campaign worker");
  });
  sub->callback([opt, sub, merge, fly, worker, guarded] {
    if (sub->got_subcommand(merge) || sub->got_subcommand(fly) || sub->got_subcommand(worker)) return;
    guarded([&] { return runCampaign(*opt); }, "aerondt campaign");
  });
});

}  // namespace
