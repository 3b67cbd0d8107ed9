// Software faults are faults (issue 13): each test flies the paper's
// experiment (or a 3-target duct survey) with one faulty component from
// fault_plugin.cpp and checks the vehicle safe by ground truth, the report
// complete and the exit code.
#include "fault_checks.hpp"

#include <gtest/gtest.h>

#include <regex>

namespace {

using namespace aerondt::test;  // NOLINT(google-build-using-namespace): test helpers

/// The last truth row before the vehicle went to SafeStop: where the fault found it.
std::map<std::string, std::string> truthAtSafeStop(const fs::path& dir,
                                                   const std::vector<nlohmann::json>& events) {
  const auto stop = findEvent(events, "state", "SafeStop");
  if (stop.is_null()) return {};
  return truthAt(dir, stop.at("t_s").get<double>() - 0.005);
}

/// The paper's mission with `step` (an element) right after MoveForward.
std::string paperMissionWithStepInContact(const std::string& step) {
  std::string xml = paperMissionWith(R"(<Controller component="admittance"/>)",
                                     R"(<NdtSensor component="ut_multi_echo"/>)");
  const std::string after = R"(<MoveForward force_n="2"/>)";
  xml.insert(xml.find(after) + after.size(), step);
  return xml;
}

/// An exception from a plugin in contact: the step is aborted, the probe
/// backed off the wall, the vehicle lands in place (no planner for a way
/// home) and is disarmed; the target failed with the exception's text; exit 4.
void expectSoftwareFaultInContact(const std::string& name, const std::string& mission_xml,
                                  const std::string& what) {
  const fs::path out = freshDir(name);
  const auto o = runMission(writeMission(name + "_mission", mission_xml), out);
  EXPECT_EQ(o.exit_code, 4) << slurp(out.string() + ".log");
  const auto events = readEvents(out / "events.jsonl");
  const auto at_fault = truthAtSafeStop(out, events);
  ASSERT_FALSE(at_fault.empty()) << "no SafeStop in " << out;
  EXPECT_EQ(std::stod(at_fault.at("in_contact")), 1.0) << "the fault came before contact: " << out;
  EXPECT_FALSE(findEvent(events, "supervisor", "software: ").is_null()) << out;
  EXPECT_FALSE(findEvent(events, "supervisor", "disarmed").is_null()) << out;
  expectSafeByTruth(out);
  const auto report = expectCompleteReport(out, {"duct_a"});
  ASSERT_EQ(report.at("targets").size(), 1u);
  EXPECT_EQ(report["targets"][0].at("status"), "failed");
  EXPECT_NE(report["targets"][0].at("reason").get<std::string>().find(what), std::string::npos)
      << report["targets"][0].at("reason");
  EXPECT_NE(slurp(out.string() + ".log").find("supervisor: software"), std::string::npos);
}

}  // namespace

// The NDT sensor throws from process() on the 5th reading of Measure (the
// probe pressed on the duct): the exception leaves the Measure step.
TEST(SoftwareFault, NdtSensorThrowsInContactEndsSafeWithExit4) {
  expectSoftwareFaultInContact("ndt_throws",
                               paperMissionWith(R"(<Controller component="admittance"/>)",
                                                R"(<NdtSensor component="faulty_ut" fault="throw" reading="5"/>)"),
                               "faulty_ut: injected fault in contact");
}

// The controller plugin throws from computeSetpoint once, 1 s after its force
// estimate passed 1 N (MoveForward pressing toward 2 N): the exception leaves
// the control tick, not a step.
TEST(SoftwareFault, ControllerThrowsInContactEndsSafeWithExit4) {
  expectSoftwareFaultInContact("controller_throws",
                               paperMissionWith(R"(<Controller component="faulty_admittance" force_n="1" after_s="1"/>)",
                                                R"(<NdtSensor component="ut_multi_echo"/>)"),
                               "faulty_admittance: injected fault in contact");
}

// A plugin's step throws from start() right after MoveForward, the probe
// pressed on the duct: it never ran, so the runtime backs off itself.
TEST(SoftwareFault, StepThrowsOnStartInContactEndsSafeWithExit4) {
  expectSoftwareFaultInContact("step_throws_on_start", paperMissionWithStepInContact("<ThrowOnStart/>"),
                               "ThrowOnStart: injected fault");
}

// The disk fills for flight.csv and events.jsonl on the 5th reading of
// Measure: logging stops, the controller does not. The target is measured
// as without the fault, the report says so, the run exits 4 and says which
// log failed; truth.csv (another file) covers the whole flight.
TEST(SoftwareFault, FullDiskForTheLogsNeverStopsTheFlight) {
  const std::string name = "logs_full";
  const fs::path out = freshDir(name);
  const auto o = runMission(
      writeMission(name + "_mission",
                   paperMissionWith(R"(<Controller component="admittance"/>)",
                                    R"(<NdtSensor component="faulty_ut" fault="logs_full" reading="5"/>)")),
      out);
  const std::string log = slurp(out.string() + ".log");
  EXPECT_EQ(o.exit_code, 4) << log;
  EXPECT_NE(log.find("a log could not be written"), std::string::npos) << log;
  EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
  EXPECT_NE(log.find("1 of 1 target(s) measured"), std::string::npos) << log;
  expectSafeByTruth(out);
  const auto report = expectCompleteReport(out, {"duct_a"});
  EXPECT_EQ(report["targets"][0].at("status"), "measured");
  EXPECT_NEAR(report["targets"][0].at("thickness_mm").get<double>(), 3.0, 0.1);
  EXPECT_NEAR(report["targets"][0].at("force_mean_n").get<double>(), 2.0, 0.3);
  // The flight went on to its end (Detach, Hover: ~40 s) and truth.csv has all of it.
  const Csv truth = readCsv(out / "truth.csv");
  ASSERT_FALSE(truth.rows.empty());
  EXPECT_GT(std::stod(truth.rows.back().at("t_s")), report["targets"][0].at("end_s").get<double>());
  // The logs stop where the disk filled: in Measure, never after.
  const auto events = readEvents(out / "events.jsonl");
  EXPECT_TRUE(findEvent(events, "state", "Detach").is_null()) << "events.jsonl went on";
  EXPECT_FALSE(findEvent(events, "state", "Measure").is_null());
}

// The report cannot be committed any more once the 2nd target is being
// measured (its temporary files cannot be created): the survey flies on, the
// run exits 4 saying so, and report.json keeps the commit after the 1st
// target. Once the folder is writable again, --resume flies the other two
// only and keeps the first's row as it was.
TEST(SoftwareFault, UnwritableReportKeepsTheTargetsMeasuredBefore) {
  // duct_survey.xml on 3 targets (a, d, b in the nearest-first order).
  std::string xml = slurp(kDuctSurvey);
  xml = std::regex_replace(xml, std::regex(R"(\s*<Target id="duct_[ce-i]"[^>]*/>)"), "");
  xml = std::regex_replace(xml, std::regex(R"(file="\.\./maps/)"), "file=\"" + kSource + "/maps/");
  const std::string name = "report_unwritable";
  const std::string mission_ok = writeMission(name + "_resume", xml);
  const std::string mission = writeMission(
      name + "_mission", std::regex_replace(xml, std::regex(R"(<NdtSensor component="ut_multi_echo"/>)"),
                                            R"(<NdtSensor component="faulty_ut" fault="report_unwritable" target="2"/>)"));
  // Their <Include> must stay inside the missions' folder: a copy of the procedure beside them.
  const fs::path procedures = fs::path(mission).parent_path() / "procedures";
  fs::create_directories(procedures);
  fs::copy_file(kSource + "/missions/procedures/inspect.xml", procedures / "inspect.xml",
                fs::copy_options::overwrite_existing);
  const fs::path out = freshDir(name);
  const auto o = runMission(mission, out);
  const std::string log = slurp(out.string() + ".log");
  if (log.find("is not loaded") != std::string::npos) GTEST_SKIP() << "no map or planner plugin: " << log;
  EXPECT_EQ(o.exit_code, 4) << log;
  EXPECT_NE(log.find("the report could not be written"), std::string::npos) << log;
  EXPECT_NE(log.find("3 of 3 target(s) measured"), std::string::npos) << log;
  expectSafeByTruth(out);
  const auto kept = expectCompleteReport(out, {"duct_a"});
  EXPECT_EQ(kept["targets"][0].at("status"), "measured");

  for (const auto& e : fs::directory_iterator(out))
    if (e.is_directory() && e.path().filename().string().find(".tmp") != std::string::npos) fs::remove(e.path());
  EXPECT_EQ(runMission(mission_ok, out, {"--resume", out.string()}).exit_code, 0)
      << slurp(out.string() + ".log");
  const auto resumed = readEvents(out / "resume_1" / "events.jsonl");
  EXPECT_TRUE(findEvent(resumed, "target", "duct_a").is_null()) << "duct_a flown twice";
  EXPECT_FALSE(findEvent(resumed, "target", "duct_d").is_null());
  EXPECT_FALSE(findEvent(resumed, "target", "duct_b").is_null());
  const auto after = expectCompleteReport(out, {"duct_a", "duct_d", "duct_b"});
  EXPECT_EQ(after.at("targets_measured"), 3);
  EXPECT_EQ(after["targets"][0].dump(), kept["targets"][0].dump()) << "duct_a's row changed";
}
