// SIGTERM and SIGHUP while the probe is pressed on the duct (issue 13): the
// paper's experiment flown --realtime, the signal sent once events.jsonl
// reports contact (~19 s in). The vehicle backs off and hovers, the record
// is completed, exit 130. (tests/cli_run's sigterm/sighup send theirs at 4 s,
// in the approach.)
#include "campaign/spawn.hpp"
#include "fault_checks.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <thread>

namespace {

using namespace aerondt::test;  // NOLINT(google-build-using-namespace): test helpers

/// Waits up to `timeout_s` for `pid`; its exit code, 128 + signal, or -1.
int waitFor(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class SignalInContact : public ::testing::TestWithParam<int> {};

TEST_P(SignalInContact, BacksOffCompletesTheRecordExits130) {
  const int sig = GetParam();
  const std::string name = sig == SIGTERM ? "sigterm_in_contact" : "sighup_in_contact";
  const fs::path out = freshDir(name);
  std::string error;
  const pid_t pid = aerondt::campaign::spawnProcess(
      {{AERONDT_EXE, "run", kPaper, "--out", out.string(), "-q", "--no-plots", "--realtime"},
       out.string() + ".log"},
      error);
  ASSERT_GT(pid, 0) << error;
  bool contact = false;
  for (int i = 0; i < 600 && !contact; ++i) {  // 60 s at most; contact comes at ~19 s
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    contact = !findEvent(readEvents(out / "events.jsonl"), "contact").is_null();
  }
  ASSERT_TRUE(contact) << slurp(out.string() + ".log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // pressed, toward 2 N
  ASSERT_EQ(::kill(pid, sig), 0);
  const int rc = waitFor(pid, 60.0);
  const std::string log = slurp(out.string() + ".log");
  EXPECT_EQ(rc, 130) << log;
  EXPECT_NE(log.find("stopped by the user"), std::string::npos) << log;

  const auto events = readEvents(out / "events.jsonl");
  const auto stop = findEvent(events, "state", "SafeStop");
  ASSERT_FALSE(stop.is_null()) << out;
  const auto at_stop = truthAt(out, stop.at("t_s").get<double>() - 0.005);
  EXPECT_EQ(std::stod(at_stop.at("in_contact")), 1.0) << "the signal came out of contact: " << out;
  expectSafeByTruth(out);
  const auto report = expectCompleteReport(out, {"duct_a"});
  EXPECT_NE(report["targets"][0].at("status"), "measured");
  EXPECT_NE(report["targets"][0].at("reason").get<std::string>().find("stopped"), std::string::npos)
      << report["targets"][0].at("reason");
  EXPECT_TRUE(fs::exists(out / "flight.csv"));
}

INSTANTIATE_TEST_SUITE_P(Signals, SignalInContact, ::testing::Values(SIGTERM, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& p) { return p.param == SIGTERM ? "SIGTERM" : "SIGHUP"; });

}  // namespace
