// Where the time of one campaign run of the paper experiment
// (missions/paper_single_point.xml, ~43 s simulated) goes. A campaign run is
// an `aerondt run --quiet --no-plots` child process, so:
//   BM_ProcessStart      `aerondt version`: exec, dynamic linking of the host
//   BM_StartupAndPlugins `aerondt validate MISSION`: + loading every plugin
//                        library found (PCL, OMPL, VTK, OpenCV behind them)
//                        and validating the mission
//   BM_RunChild          `aerondt run MISSION --quiet --no-plots`: a whole run
//   BM_FlightNoLogs      the flight in this process, plugins already loaded,
//                        no output folder: physics, control, NDT, the steps
//   BM_FlightWithLogs    the same writing flight.csv, truth.csv, events,
//                        report and metrics.json
// Run-time budget (issue 12): 200 runs in 4 min on 2 cores = 2.4 s CPU a run.
//   build/bin/bench_campaign
// On the shared 2-core build machine (child_cpu_s; flights: CPU column),
// with every plugin built: version 0.09 s, validate 0.5-0.8 s (60 % of the
// samples in ld.so: PCL, VTK, OMPL, OpenCV behind the plugins; 0.19 s with
// only sim, contact_controller and ut_thickness), run 0.7-0.8 s; the flight
// 66 ms, with its logs 165 ms. Hence campaign workers fly batches of runs.
#include "aerondt/mission/flight.hpp"
#include "aerondt/mission/metrics.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/report.hpp"
#include "aerondt/plugin/host.hpp"
#include "campaign/pool.hpp"
#include "campaign/worker.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;
const std::string kMission = std::string(AERONDT_SOURCE_DIR) + "/missions/paper_single_point.xml";

/// CPU time of the children reaped so far (user + system), s.
double childrenCpu() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Runs `aerondt ARGS` per iteration; reports the child's CPU time per run.
void child(benchmark::State& state, std::vector<std::string> args) {
  const std::string out = (fs::temp_directory_path() / "aerondt_bench_campaign_child").string();
  aerondt::campaign::Job job;
  job.argv = {AERONDT_EXE};
  job.argv.insert(job.argv.end(), args.begin(), args.end());
  for (auto& a : job.argv)
    if (a == "OUT") a = out;
  job.log_path = out + ".log";
  job.env = {std::string("AERONDT_PLUGIN_PATH=") + AERONDT_PLUGIN_DIR};
  double cpu = 0.0;
  for (auto _ : state) {
    const double c0 = childrenCpu();
    aerondt::campaign::runPool({job}, 1, 600.0, [&](const auto&, const aerondt::campaign::ProcessOutcome& o) {
      if (o.exit_code != 0) state.SkipWithError("the aerondt child failed");
    });
    cpu += childrenCpu() - c0;
  }
  state.counters["child_cpu_s"] = benchmark::Counter(cpu / static_cast<double>(state.iterations()));
  fs::remove_all(out);
}

void BM_ProcessStart(benchmark::State& state) { child(state, {"version"}); }
BENCHMARK(BM_ProcessStart)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StartupAndPlugins(benchmark::State& state) { child(state, {"validate", kMission}); }
BENCHMARK(BM_StartupAndPlugins)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RunChild(benchmark::State& state) {
  child(state, {"run", kMission, "--out", "OUT", "--seed", "1", "--quiet", "--no-plots"});
}
BENCHMARK(BM_RunChild)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The host and the mission, loaded once for the in-process flights.
struct Loaded {
  std::unique_ptr<aerondt::plugin::Host> host;
  aerondt::mission::Mission mission;
};
const Loaded& loaded() {
  static const Loaded l = [] {
    Loaded x;
    x.host = std::make_unique<aerondt::plugin::Host>(std::vector<std::string>{AERONDT_PLUGIN_DIR});
    auto r = aerondt::mission::loadMission(kMission, x.host->registry());
    if (!r.ok()) throw std::runtime_error("paper mission does not validate");
    x.mission = *r.mission;
    return x;
  }();
  return l;
}

void flight(benchmark::State& state, bool logs) {
  const Loaded& l = loaded();
  const std::string out = (fs::temp_directory_path() / "aerondt_bench_campaign_flight").string();
  for (auto _ : state) {
    aerondt::mission::FlightOptions o;
    o.seed = 1;
    if (logs) {
      fs::create_directories(out);
      o.out_dir = out;
      o.on_report = [&](const aerondt::mission::SurveyReport& r) { aerondt::mission::writeReport(out, r); };
    }
    const auto f = aerondt::mission::flyMission(l.mission, l.host->registry(), o);
    if (!aerondt::campaign::detail::flown(f)) {
      state.SkipWithError(aerondt::campaign::detail::notFlownReason(f).c_str());
    }
    if (logs) benchmark::DoNotOptimize(aerondt::mission::writeMetrics(out));
  }
  fs::remove_all(out);
}

void BM_FlightNoLogs(benchmark::State& state) { flight(state, false); }
BENCHMARK(BM_FlightNoLogs)->Unit(benchmark::kMillisecond);

void BM_FlightWithLogs(benchmark::State& state) { flight(state, true); }
BENCHMARK(BM_FlightWithLogs)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
