// kill -9 at 20 instants of missions/duct_survey.xml (9 targets, ~3 s of
// CPU), each resumed with --resume (issue 13): no target lost, none flown
// twice, the report files valid. The instants are drawn from a seeded
// generator over the wall time of an uninterrupted reference flight; four
// CTests of five instants each, so each stays under ~30 s.
#include "aerondt/mission/report.hpp"
#include "campaign/spawn.hpp"
#include "fault_checks.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <random>
#include <thread>

namespace {

using namespace aerondt::test;  // NOLINT(google-build-using-namespace): test helpers
using Clock = std::chrono::steady_clock;

constexpr int kInstants = 20;
constexpr int kPerTest = 5;
const std::set<std::string> kTargets{"duct_a", "duct_b", "duct_c", "duct_d", "duct_e",
                                     "duct_f", "duct_g", "duct_h", "duct_i"};

/// The instants (fractions of the reference flight's wall time) of `group`.
std::vector<double> instants(int group) {
  std::mt19937 gen(13);
  std::uniform_real_distribution<double> u(0.02, 0.9);
  std::vector<double> all;
  for (int i = 0; i < kInstants; ++i) all.push_back(u(gen));
  return {all.begin() + group * kPerTest, all.begin() + (group + 1) * kPerTest};
}

/// Starts the survey into `dir`, kills it with SIGKILL after `after_s`; true if it was killed.
bool flyAndKill(const fs::path& dir, double after_s) {
  std::string error;
  const pid_t pid = aerondt::campaign::spawnProcess(
      {{AERONDT_EXE, "run", kDuctSurvey, "--out", dir.string(), "-q", "--no-plots"}, dir.string() + ".log"},
      error);
  EXPECT_GT(pid, 0) << error;
  std::this_thread::sleep_for(std::chrono::duration<double>(after_s));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

/// What the killed run committed: report.json parses (whenever the folder
/// holds anything), report.csv too, and the CSV lags the JSON at most (the
/// JSON is the commit). The rows of the measured targets, by id.
std::map<std::string, nlohmann::json> committed(const fs::path& dir) {
  std::map<std::string, nlohmann::json> measured;
  if (!fs::exists(dir) || fs::is_empty(dir)) return measured;
  const auto report = nlohmann::json::parse(slurp(dir / "report.json"), nullptr, false);
  EXPECT_FALSE(report.is_discarded()) << dir << ": no valid report.json after the kill";
  if (report.is_discarded()) return measured;
  EXPECT_EQ(report.at("mission"), "duct_survey");
  for (const auto& t : report.at("targets"))
    if (t.at("status") == "measured") measured[t.at("target_id")] = t;
  if (fs::exists(dir / "report.csv")) {
    const Csv csv = readCsv(dir / "report.csv");
    EXPECT_EQ(csv.header, aerondt::mission::reportCsvColumns()) << dir;
    for (const auto& row : csv.rows)
      if (row.at("status") == "measured") {
        EXPECT_EQ(measured.count(row.at("target_id")), 1u) << dir;
      }
  }
  return measured;
}

class Kill9Resume : public ::testing::TestWithParam<int> {};

TEST_P(Kill9Resume, NoTargetLostNoneFlownTwice) {
  const int group = GetParam();
  const fs::path base = freshDir("kill9_" + std::to_string(group));
  fs::create_directories(base);
  const auto t0 = Clock::now();
  const auto ref = runMission(kDuctSurvey, base / "reference");
  const double flight_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const std::string ref_log = slurp((base / "reference").string() + ".log");
  if (ref_log.find("is not loaded") != std::string::npos) GTEST_SKIP() << ref_log;
  ASSERT_EQ(ref.exit_code, 0) << ref_log;

  int k = 0;
  for (const double f : instants(group)) {
    const fs::path dir = base / ("kill_" + std::to_string(k++));
    // A flight faster than the reference may end before its instant: then
    // again, at half the instant.
    double at_s = f * flight_s;
    bool killed = flyAndKill(dir, at_s);
    for (int again = 0; !killed && again < 3; ++again) {
      fs::remove_all(dir);
      killed = flyAndKill(dir, at_s /= 2.0);
    }
    SCOPED_TRACE("killed at " + std::to_string(at_s) + " s");
    EXPECT_TRUE(killed);
    const auto before = committed(dir);
    // Resume; a folder never created (killed that early) is flown anew.
    const auto r = fs::exists(dir) ? runMission(kDuctSurvey, dir, {"--resume", dir.string()})
                                   : runMission(kDuctSurvey, dir);
    ASSERT_EQ(r.exit_code, 0) << slurp(dir.string() + ".log");
    const auto final_report = expectCompleteReport(dir, kTargets);
    EXPECT_EQ(final_report.at("targets_measured"), 9);
    for (const auto& t : final_report.at("targets")) {
      const auto was = before.find(t.at("target_id"));
      if (was != before.end()) {
        EXPECT_EQ(t.dump(), was->second.dump()) << "a committed row changed";
      }
    }
    // The resumed flight starts each target not committed once, and none committed.
    const fs::path log_dir = fs::exists(dir / "resume_1") ? dir / "resume_1" : dir;
    std::map<std::string, int> started;
    for (const auto& e : readEvents(log_dir / "events.jsonl"))
      if (e.value("kind", "") == "target") ++started[e.at("id").get<std::string>()];
    for (const auto& id : kTargets) {
      EXPECT_EQ(started[id], before.count(id) ? 0 : 1) << id << (before.count(id) ? " flown twice" : " lost");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Instants, Kill9Resume, ::testing::Range(0, kInstants / kPerTest));

}  // namespace
