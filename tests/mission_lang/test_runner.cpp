// Control-flow semantics on a simulated clock (fake steps, no simulator):
// Sequence, Fallback, Retry, Timeout, ForEachTarget order and on_failure
// policies, guards with back-off / return home, user stop.
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/runner.hpp"
#include "fakes.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace aerondt::mission {
namespace {

using testing::FakeRuntime;
using testing::World;

class RunnerTest : public ::testing::Test {
 protected:
  RunnerTest() { testing::addFakes(reg, world); }

  /// Parses a mission made of `body` (with the fake components and the
  /// given targets section) and runs it.
  RunOutcome run(const std::string& body, RunOptions opt = {}) {
    const std::string xml = std::string(R"(<Mission name="t">
  <Platform component="fake_platform"/>
  <Controller component="fake_controller"/>
)") + body + "\n</Mission>";
    auto r = parseMission(xml, "t.xml", reg);
    std::string errs;
    for (const auto& d : r.diagnostics) errs += d.text() + "\n";
    EXPECT_TRUE(r.ok()) << errs;
    if (!r.ok()) return {};
    mission = *r.mission;
    runtime = std::make_unique<FakeRuntime>(world);
    MissionRunner runner(mission, reg, *runtime, mission.targets.listed, std::move(opt));
    return runner.run();
  }

  static const ReportRow& row(const RunOutcome& o, const std::string& id) {
    for (const auto& r : o.report.rows)
      if (r.target_id == id) return r;
    throw std::runtime_error("no row " + id);
  }

  World world;
  plugin::Registry reg;
  Mission mission;
  std::unique_ptr<FakeRuntime> runtime;
};

const char* kThreeTargets = R"(<Targets>
    <Target id="A" position="1 0 1" normal="-1 0 0"/>
    <Target id="B" position="5 0 1" normal="-1 0 0"/>
    <Target id="C" position="2 0 1" normal="-1 0 0"/>
  </Targets>)";

TEST_F(RunnerTest, SequenceStopsAtTheFirstFailure) {
  const auto o = run(R"(<TestStep duration_s="1"/><TestStep outcome="fail"/><TestMeasure/>)");
  EXPECT_TRUE(o.completed);
  EXPECT_FALSE(o.ok());
  EXPECT_EQ(o.status.code(), StatusCode::Aborted);  // the step's own failure
  EXPECT_EQ(world.starts["TestStep"], 2);
  EXPECT_EQ(world.starts["TestMeasure"], 0);
  EXPECT_NE(o.status.reason().find("<TestStep>: failed on purpose"), std::string::npos) << o.status.reason();
  EXPECT_NEAR(world.clock.now_s(), 2.0, 0.05);  // two 1 s steps on the 50 Hz grid
}

TEST_F(RunnerTest, FallbackTriesAlternativesInOrder) {
  auto o = run(R"(<Fallback><TestStep outcome="fail"/><TestMeasure/><TestMove/></Fallback>)");
  EXPECT_TRUE(o.ok()) << o.status.reason();
  EXPECT_EQ(world.starts["TestStep"], 1);
  EXPECT_EQ(world.starts["TestMeasure"], 1);
  EXPECT_EQ(world.starts["TestMove"], 0);
  o = run(R"(<Fallback><TestStep outcome="fail"/><Approach outcome="fail"/></Fallback>)");
  EXPECT_FALSE(o.ok());
  EXPECT_NE(o.status.reason().find("every alternative"), std::string::npos) << o.status.reason();
  EXPECT_NE(o.status.reason().find("failed on purpose; <Approach>: no path"), std::string::npos) << o.status.reason();
}

TEST_F(RunnerTest, RetryRunsUntilSuccessOrAttemptsExhausted) {
  auto o = run(R"(<Retry attempts="3"><FailTimes key="a" failures="2"/></Retry>)");
  EXPECT_TRUE(o.ok()) << o.status.reason();
  EXPECT_EQ(world.starts["FailTimes"], 3);
  world.starts.clear();
  o = run(R"(<Retry attempts="2"><FailTimes key="b" failures="5"/></Retry>)");
  EXPECT_FALSE(o.ok());
  EXPECT_EQ(world.starts["FailTimes"], 2);
  EXPECT_NE(o.status.reason().find("failed 2 attempts"), std::string::npos) << o.status.reason();
}

TEST_F(RunnerTest, TimeoutHaltsTheRunningStepOnMissionTime) {
  const auto o = run(R"(<Timeout seconds="2.5"><TestStep duration_s="1"/><TestStep duration_s="5"/></Timeout><TestMeasure/>)");
  EXPECT_FALSE(o.ok());
  EXPECT_EQ(o.status.code(), StatusCode::Timeout);
  EXPECT_NE(o.status.reason().find("<Timeout seconds=\"2.5\"> expired during <TestStep>"), std::string::npos) << o.status.reason();
  EXPECT_NEAR(world.clock.now_s(), 2.5, 0.03);  // one 20 ms tick of slack
  EXPECT_NE(std::find(world.log.begin(), world.log.end(), "halt:TestStep"), world.log.end());
  EXPECT_EQ(world.starts["TestMeasure"], 0);
}

TEST_F(RunnerTest, TimeoutAroundFastChildrenSucceeds) {
  const auto o = run(R"(<Timeout seconds="3"><TestStep duration_s="1"/><TestStep duration_s="1"/></Timeout>)");
  EXPECT_TRUE(o.ok()) << o.status.reason();
}

TEST_F(RunnerTest, StepTimeoutFromMission) {
  const auto o = run(R"(<TestMove duration_s="500"/>)");  // no own timeout_s: step_timeout_s = 120
  EXPECT_FALSE(o.ok());
  EXPECT_NEAR(world.clock.now_s(), 120.0, 0.05);
}

TEST_F(RunnerTest, ForEachTargetSkipRecordsFailureAndGoesOn) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <ForEachTarget on_failure="skip"><FailTimes key="k" failures="0"/><TestStep outcome="fail" duration_s="0.1"/></ForEachTarget>)");
  // every target fails in the TestStep; the survey still visits all of them
  EXPECT_TRUE(o.ok());
  EXPECT_EQ(world.flown_targets, (std::vector<std::string>{"A", "B", "C"}));
  ASSERT_EQ(o.report.rows.size(), 3u);
  for (const auto& r : o.report.rows) {
    EXPECT_EQ(r.status, TargetStatus::Failed);
    EXPECT_EQ(r.attempts, 1);
  }
}

TEST_F(RunnerTest, ForEachTargetMeasuresAndOrdersNearest) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <ForEachTarget order="nearest"><TestMeasure thickness_mm="3.1"/></ForEachTarget>)");
  EXPECT_TRUE(o.ok()) << o.status.reason();
  EXPECT_EQ(world.flown_targets, (std::vector<std::string>{"A", "C", "B"}));  // from the origin
  ASSERT_EQ(o.report.rows.size(), 3u);
  EXPECT_EQ(o.report.rows[0].target_id, "A");  // report keeps the listed order
  EXPECT_EQ(row(o, "B").status, TargetStatus::Measured);
  EXPECT_DOUBLE_EQ(row(o, "B").thickness_mm, 3.1);
  EXPECT_DOUBLE_EQ(row(o, "B").thickness_truth_mm, 3.0);
  EXPECT_TRUE(o.report.complete);
}

// A thickness taken before a later step failed (a supervisor fault in
// Detach, campaign seed 3117) is not lost from the report: the row is
// measured, and says what failed after it.
TEST_F(RunnerTest, AMeasurementBeforeALaterFailureStaysMeasured) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <ForEachTarget on_failure="skip"><TestMeasure thickness_mm="3.1"/><TestStep outcome="fail" duration_s="0.1"/></ForEachTarget>)");
  ASSERT_EQ(o.report.rows.size(), 3u);
  for (const auto& r : o.report.rows) {
    EXPECT_EQ(r.status, TargetStatus::Measured) << r.target_id;
    EXPECT_DOUBLE_EQ(r.thickness_mm, 3.1);
    EXPECT_EQ(r.reason.rfind("measured; then ", 0), 0u) << r.reason;
  }
}

TEST_F(RunnerTest, OptimizedOrderVisitsEveryTargetOnce) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <ForEachTarget order="optimized"><TestMeasure/></ForEachTarget>)");
  auto flown = world.flown_targets;
  std::sort(flown.begin(), flown.end());
  EXPECT_EQ(flown, (std::vector<std::string>{"A", "B", "C"}));
  // From the origin on a line, both the tour and nearest neighbour go A, C, B.
  EXPECT_EQ(world.flown_targets, (std::vector<std::string>{"A", "C", "B"}));
}

TEST_F(RunnerTest, ForEachTargetAbortSkipsTheRest) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <ForEachTarget on_failure="abort"><FailTimes key="x" failures="2"/><TestMeasure/></ForEachTarget>)");
  EXPECT_FALSE(o.ok());
  EXPECT_TRUE(o.aborted);
  EXPECT_EQ(world.flown_targets, (std::vector<std::string>{"A"}));
  EXPECT_EQ(row(o, "A").status, TargetStatus::Failed);
  EXPECT_EQ(row(o, "B").status, TargetStatus::Skipped);
  EXPECT_NE(row(o, "C").reason.find("on_failure=\"abort\""), std::string::npos) << row(o, "C").reason;
}

TEST_F(RunnerTest, ForEachTargetRetryRepeatsATarget) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <ForEachTarget on_failure="retry" attempts="3"><FailTimes key="r" failures="2"/><TestMeasure/></ForEachTarget>)");
  EXPECT_TRUE(o.ok()) << o.status.reason();
  EXPECT_EQ(row(o, "A").status, TargetStatus::Measured);
  EXPECT_EQ(row(o, "A").attempts, 3);  // failed twice, then measured
  EXPECT_EQ(row(o, "B").attempts, 1);
  EXPECT_EQ(world.starts["TestMeasure"], 3);
}

TEST_F(RunnerTest, FailedApproachMeansUnreachableAndIsNotFatal) {
  const auto o = run(R"(<Targets>
    <Target id="A" position="1 0 1" normal="-1 0 0"/>
    <Target id="B" position="2 0 1" normal="-1 0 0"/>
  </Targets>
  <Procedure name="inspect"><Approach outcome="fail"/><TestMeasure/></Procedure>
  <ForEachTarget><Fallback><Call procedure="inspect"/><Sequence><Approach/><TestMeasure/></Sequence></Fallback></ForEachTarget>
  <ForEachTarget><Approach outcome="fail"/><TestMeasure/></ForEachTarget>)");
  // the second survey: every approach fails -> unreachable rows, mission goes on
  EXPECT_TRUE(o.ok()) << o.status.reason();
  EXPECT_EQ(row(o, "A").status, TargetStatus::Unreachable);
  EXPECT_NE(row(o, "A").reason.find("no path"), std::string::npos);
}

// Regression: a guard firing during <Approach> made the target "unreachable".
TEST_F(RunnerTest, GuardDuringApproachIsAFailureNotUnreachable) {
  world.battery_drain_per_s = 0.2;  // below 50 % after 2.5 s, inside the 5 s approach
  const auto o = run(R"(<Targets><Target id="A" position="1 0 1" normal="-1 0 0"/></Targets>
  <Guards><Battery min_fraction="0.5"/></Guards>
  <ForEachTarget><Approach duration_s="5"/><TestMeasure/></ForEachTarget>)");
  EXPECT_EQ(row(o, "A").status, TargetStatus::Failed);
  EXPECT_NE(row(o, "A").reason.find("guard <Battery>"), std::string::npos) << row(o, "A").reason;
}

TEST_F(RunnerTest, UninspectableTargetsAreNotFlown) {
  const auto o = run(R"(<Targets>
    <Target id="in" position="1 0 1" normal="-1 0 0"/>
    <Target id="out" position="50 0 1" normal="-1 0 0"/>
  </Targets>
  <Guards><Geofence min="-10 -10 -1" max="10 10 10"/></Guards>
  <ForEachTarget><TestMeasure/></ForEachTarget>)");
  EXPECT_EQ(world.flown_targets, (std::vector<std::string>{"in"}));
  EXPECT_EQ(row(o, "out").status, TargetStatus::Unreachable);
  EXPECT_NE(row(o, "out").reason.find("geofence"), std::string::npos);
}

TEST_F(RunnerTest, GeofenceBreachBacksOffAndReturnsHome) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <Guards><Geofence min="-10 -10 -1" max="10 10 10"/></Guards>
  <ForEachTarget><TestMove velocity="3 0 0" duration_s="5"/><TestMeasure/></ForEachTarget>)");
  // 3 m/s for the first target: leaves the box after ~3.3 s
  EXPECT_TRUE(o.aborted);
  EXPECT_NE(row(o, "A").reason.find("guard <Geofence>: vehicle at"), std::string::npos) << row(o, "A").reason;
  EXPECT_EQ(row(o, "A").status, TargetStatus::Failed);
  EXPECT_EQ(row(o, "B").status, TargetStatus::Skipped);
  EXPECT_GE(world.safe_stops, 1);
  EXPECT_EQ(world.starts["ReturnHome"], 1);
  EXPECT_EQ(world.starts["Land"], 1);
  EXPECT_NEAR(world.telemetry.pose.position.x(), 10.0, 0.07);  // stopped at the fence (one tick)
}

TEST_F(RunnerTest, MinClearanceLetsAStepThatStartsTooCloseMoveAwayNotCloser) {
  // 0.15 m from the wall (x = 2), limit 0.25 m: contact work ends this close.
  const auto wall = testing::makeWallPlanner(2.0);
  world.planner = wall.get();
  world.telemetry.pose.position = Eigen::Vector3d(1.85, 0, 1);
  const auto away = run(R"(<Planner component="fake_planner"/>
  <Guards><MinClearance distance_m="0.25"/></Guards>
  <TestMove velocity="-0.1 0 0" duration_s="2"/>)");
  EXPECT_TRUE(away.ok()) << away.status.reason();
  EXPECT_NEAR(world.telemetry.pose.position.x(), 1.65, 0.01);
  // Starting too close and coming 2 cm closer breaches; so does a step that
  // starts clear and comes within the limit.
  world.telemetry.pose.position = Eigen::Vector3d(1.85, 0, 1);
  const auto closer = run(R"(<Planner component="fake_planner"/>
  <Guards><MinClearance distance_m="0.25"/></Guards>
  <TestMove velocity="0.05 0 0" duration_s="2"/>)");
  EXPECT_FALSE(closer.ok());
  EXPECT_NE(closer.status.reason().find("it started at 0.15 m, inside the limit, and came closer"),
            std::string::npos) << closer.status.reason();
  EXPECT_NEAR(world.telemetry.pose.position.x(), 1.87, 0.01);
  world.telemetry.pose.position = Eigen::Vector3d(1.5, 0, 1);
  const auto clear = run(R"(<Planner component="fake_planner"/>
  <Guards><MinClearance distance_m="0.25"/></Guards>
  <TestMove velocity="0.1 0 0" duration_s="5"/>)");
  EXPECT_FALSE(clear.ok());
  EXPECT_NE(clear.status.reason().find("clearance 0.2"), std::string::npos) << clear.status.reason();
  EXPECT_NEAR(world.telemetry.pose.position.x(), 1.75, 0.01);
}

TEST_F(RunnerTest, ForceGuardBacksOffAndTheSurveyGoesOn) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <Guards><MaxForce force_n="5"/></Guards>
  <ForEachTarget><FailTimes key="f" failures="1" duration_s="0"/><TestPush force_n="2"/><TestMeasure/></ForEachTarget>
  <TestPush force_n="7"/>)");
  EXPECT_EQ(row(o, "A").status, TargetStatus::Failed);  // FailTimes
  EXPECT_EQ(row(o, "B").status, TargetStatus::Measured);
  EXPECT_FALSE(o.ok());  // the final 7 N push breaches the guard
  EXPECT_NE(o.status.reason().find("guard <MaxForce>: contact force 7.00 N exceeds 5.00 N during <TestPush>"), std::string::npos) << o.status.reason();
  EXPECT_FALSE(o.aborted);  // back_off: no return home
  EXPECT_EQ(world.starts["ReturnHome"], 0);
  EXPECT_EQ(world.safe_stops, 1);
}

TEST_F(RunnerTest, BatteryBudgetEndsTheSurveyAndReturnsHome) {
  world.battery_drain_per_s = 0.1;  // 10 %/s: below 50 % after 5 s
  const auto o = run(std::string(kThreeTargets) + R"(
  <Guards><Battery min_fraction="0.5"/></Guards>
  <ForEachTarget><TestMeasure duration_s="2"/></ForEachTarget>)");
  EXPECT_TRUE(o.aborted);
  EXPECT_EQ(row(o, "A").status, TargetStatus::Measured);
  EXPECT_EQ(row(o, "B").status, TargetStatus::Measured);
  EXPECT_EQ(row(o, "C").status, TargetStatus::Failed);
  EXPECT_NE(row(o, "C").reason.find("battery"), std::string::npos);
  EXPECT_EQ(world.starts["ReturnHome"], 1);  // guards off on the way home
}

// Sorties (issue 15, part 3) on a runtime that cannot swap the battery (a
// real vehicle): A fits in the battery (89 s of 180 s with its legs, 1.3 x
// 1.03 m each way at 0.3 m/s), B would land below the 25 % reserve; the
// sortie ends at home, landed, and the run stops there for the operator's
// swap, resumable; B and C are not flown.
TEST_F(RunnerTest, SortieEndsAtHomeAndWaitsForTheOperatorOnARealVehicle) {
  world.battery_drain_per_s = 1.0 / 180.0;
  world.telemetry.pose.position.z() = 0.1;  // Land leaves it on the ground
  const auto o = run(std::string(kThreeTargets) + R"(
  <ForEachTarget sorties="true" endurance_min="3" target_s="80">
    <TestMeasure duration_s="80"/>
  </ForEachTarget>)");
  EXPECT_TRUE(o.aborted);
  EXPECT_NE(o.status.reason().find("sortie 1 ended at home"), std::string::npos) << o.status;
  EXPECT_NE(o.status.reason().find("resume the survey"), std::string::npos) << o.status;
  EXPECT_EQ(row(o, "A").status, TargetStatus::Measured);
  EXPECT_EQ(row(o, "A").sortie, 1);
  for (const char* id : {"B", "C"}) {
    EXPECT_EQ(row(o, id).status, TargetStatus::Skipped) << id;
    EXPECT_EQ(row(o, id).sortie, 0) << id;
    EXPECT_NE(row(o, id).reason.find("swap the battery"), std::string::npos) << row(o, id).reason;
  }
  EXPECT_EQ(world.starts["ReturnHome"], 1);
  EXPECT_EQ(world.starts["Land"], 1);
  EXPECT_EQ(world.flown_targets, std::vector<std::string>{"A"});
}

// A target that even a full battery does not cover with the way home and
// the reserve is not flown, with the reason; the others are.
TEST_F(RunnerTest, TargetBeyondOneSortieIsUnreachable) {
  const auto o = run(R"(<Targets>
    <Target id="near" position="1 0 1" normal="-1 0 0"/>
    <Target id="far" position="150 0 1" normal="-1 0 0"/>
  </Targets>
  <ForEachTarget sorties="true" endurance_min="9" target_s="30"><TestMeasure/></ForEachTarget>)");
  EXPECT_TRUE(o.completed);
  EXPECT_EQ(row(o, "near").status, TargetStatus::Measured);
  // 1.3 x 150 m each way at 0.3 m/s is 1300 s: more than a 540 s battery.
  EXPECT_EQ(row(o, "far").status, TargetStatus::Unreachable);
  EXPECT_NE(row(o, "far").reason.find("below the reserve of 25%"), std::string::npos)
      << row(o, "far").reason;
  EXPECT_EQ(row(o, "far").reason.rfind("beyond one sortie", 0), 0u) << row(o, "far").reason;
  EXPECT_EQ(world.starts["ReturnHome"], 0);  // the sortie of 'near' goes on
}

TEST_F(RunnerTest, ClearanceGuardExemptStepsAndTimeBudget) {
  const auto o = run(std::string(kThreeTargets) + R"(
  <Guards><TimeBudget max_s="3.5"/></Guards>
  <ForEachTarget><TestMeasure duration_s="2"/></ForEachTarget>)");
  EXPECT_TRUE(o.aborted);
  EXPECT_EQ(row(o, "A").status, TargetStatus::Measured);
  EXPECT_NE(row(o, "B").reason.find("exceeds the budget of 3.5 s"), std::string::npos) << row(o, "B").reason;
  EXPECT_EQ(row(o, "C").status, TargetStatus::Skipped);
}

TEST_F(RunnerTest, UserStopBacksOffHoversAndWritesEverything) {
  int reports = 0;
  RunOptions opt;
  opt.stop = [this] { return world.clock.now_s() > 2.5; };  // Ctrl-C during target B
  opt.on_report = [&](const SurveyReport&) { ++reports; };
  const auto o = run(std::string(kThreeTargets) + R"(
  <ForEachTarget><TestMeasure duration_s="2"/></ForEachTarget>)", opt);
  EXPECT_TRUE(o.stopped_by_user);
  EXPECT_EQ(o.status.code(), StatusCode::Cancelled);
  EXPECT_EQ(row(o, "A").status, TargetStatus::Measured);
  EXPECT_EQ(row(o, "B").status, TargetStatus::Failed);
  EXPECT_NE(row(o, "B").reason.find("stopped by the user"), std::string::npos);
  EXPECT_EQ(row(o, "C").status, TargetStatus::Skipped);
  EXPECT_EQ(o.report.rows.size(), 3u);
  EXPECT_FALSE(o.report.complete);
  EXPECT_EQ(world.safe_stops, 1);
  EXPECT_EQ(world.log.back(), "idle");  // hovered after the safe stop
  EXPECT_EQ(reports, 3);                // after A, after B, and the final one
}

}  // namespace
}  // namespace aerondt::mission
