#include "campaign/worker.hpp"

#include "aerondt/core/error.hpp"
#include "aerondt/mission/flight.hpp"
#include "aerondt/mission/metrics.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/report.hpp"
#include "campaign/fault_injection.hpp"
#include "campaign/layout.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace aerondt::campaign {

namespace fs = std::filesystem;

int flyInProcess(const plugin::Registry& registry, const std::string& mission_path, const std::string& out,
                 unsigned seed) {
  const auto loaded = mission::loadMission(mission_path, registry);
  for (const auto& d : loaded.diagnostics) std::cerr << d.text() << "\n";
  if (!loaded.ok()) {
    std::cerr << mission_path << ": " << loaded.errorCount() << " error(s); not flying\n";
    return 2;
  }
  fs::create_directories(out);
  mission::FlightOptions o;
  o.out_dir = out;
  o.seed = seed;
  o.message = [](const std::string& s) {
    if (s.rfind("warning", 0) == 0) std::cerr << s << "\n";
  };
  std::string report_error;
  o.on_report = [&](const mission::SurveyReport& r) {
    try {
      mission::writeReport(out, r);
    } catch (const std::exception& e) {
      report_error = e.what();
    }
  };
  const mission::FlightResult f = mission::flyMission(*loaded.mission, registry, o);
  // The exit codes of `aerondt run` (cmd_run.cpp, ExitCode), so that both
  // routes of a campaign record the same.
  if (!detail::flown(f)) {
    std::cerr << "aerondt run: " << detail::notFlownReason(f) << "\n";
    return f.status.code() == StatusCode::InvalidInput ? 2 : 4;
  }
  (void)mission::writeMetrics(out);
  if (f.outcome.stopped_by_user) return 130;
  if (!report_error.empty()) {
    std::cerr << "aerondt run: the report could not be written: " << report_error << "\n";
    return 4;
  }
  if (f.outcome.aborted) return f.outcome.status.code() == StatusCode::Internal ? 4 : 3;
  int measured = 0;
  for (const auto& r : f.outcome.report.rows) measured += r.status == mission::TargetStatus::Measured ? 1 : 0;
  return measured == static_cast<int>(f.outcome.report.rows.size()) ? 0 : 1;
}

int runWorker(const plugin::Registry& registry, const std::vector<std::string>& run_dirs, double timeout_s) {
  for (const auto& dir : run_dirs) {
    const RunSpec spec = readRunSpec(dir);
    // This run's output in its own log, as a child `aerondt run` would have it.
    std::fflush(stdout);
    std::cerr.flush();
    const int log = ::open((fs::path(dir) / "run.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) {
      ::dup2(log, STDOUT_FILENO);
      ::dup2(log, STDERR_FILENO);
      ::close(log);
    }
    const auto t0 = std::chrono::steady_clock::now();
    ::alarm(timeout_s > 0 ? static_cast<unsigned>(std::ceil(timeout_s)) : 0u);
    for (const auto& e : injectedFaultEnv(spec.index)) {
      ::setenv("AERONDT_CAMPAIGN_FAULT", e.substr(e.find('=') + 1).c_str(), 1);
      honourInjectedFault();
    }
    int rc = 1;
    try {
      rc = flyInProcess(registry, (fs::path(dir) / "mission.xml").string(), dir, static_cast<unsigned>(spec.seed));
    } catch (const std::exception& e) {
      std::cerr << "aerondt run: error: " << e.what() << "\n";
      rc = 1;
    }
    ::alarm(0);
    std::fflush(stdout);
    std::cerr.flush();
    ProcessOutcome o;
    o.exit_code = rc;
    o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    writeOutcome(dir, o);
  }
  return 0;
}

}  // namespace aerondt::campaign
