// Simulated duct survey (issue 5): the shipped missions/duct_survey.xml flown
// in the simulator with the in-tree plugins. Every reachable target is
// measured with thickness within 0.05 mm of the simulator's truth; a target
// that cannot be inspected is reported as unreachable and does not stop the
// survey. The report is written after every target and holds each target once.
// A target seated where the cage would sit on the rod beside the duct is found
// infeasible on the map before flight (mission/feasibility.hpp), reported with
// its reason and never flown, while the others fly.
#include "aerondt/mission/flight.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/report.hpp"
#include "aerondt/plugin/host.hpp"
#include "survey_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace aerondt::mission {
namespace {

namespace fs = std::filesystem;

TEST(DuctSurvey, MeasuresEveryReachableTargetAndReportsTheUnreachable) {
  plugin::Host host;
  const auto loaded = loadMission(AERONDT_SOURCE_DIR "/missions/duct_survey.xml", host.registry());
  std::string diags;
  for (const auto& d : loaded.diagnostics) diags += d.text() + "\n";
  for (const auto& r : host.loader().rejected()) diags += "rejected " + r.library + ": " + r.status.reason() + "\n";
  ASSERT_TRUE(loaded.ok()) << diags;

  const fs::path out = fs::temp_directory_path() / "aerondt_mission_lang" / "duct_survey";
  fs::remove_all(out);
  fs::create_directories(out);
  FlightOptions o;
  o.out_dir = out.string();
  o.seed = 7;
  // The duct's underside faces down: beyond the probe's reach (max_inclination_deg).
  Target under;
  under.id = "duct_underside";
  under.position = Eigen::Vector3d(2.3, 0.0, 1.15);
  under.normal = Eigen::Vector3d(0, 0, -1);
  // 0.15 m from the left rod (y = 0.45, 0.25 m in front of the duct): the
  // cage (0.2 m) at the contact pose is on it.
  Target by_rod;
  by_rod.id = "duct_by_rod";
  by_rod.position = Eigen::Vector3d(2.0, 0.30, 1.40);
  by_rod.normal = Eigen::Vector3d(-1, 0, 0);
  by_rod.surface = SurfaceType::Plane;
  o.extra_targets = {under, by_rod};
  int reports = 0;
  o.on_report = [&](const SurveyReport& r) {
    ++reports;
    writeReport(out.string(), r);
  };
  const FlightResult f = flyMission(*loaded.mission, host.registry(), o);
  ASSERT_TRUE(f.ok()) << f.status;
  EXPECT_TRUE(f.simulated);
  EXPECT_TRUE(f.outcome.completed) << f.outcome.status;

  const SurveyReport rep = readReport(out.string());
  const std::size_t n = loaded.mission->targets.listed.size() + 2;
  ASSERT_EQ(rep.rows.size(), n);
  EXPECT_TRUE(rep.complete);
  EXPECT_GE(reports, static_cast<int>(n));  // after every target, and once at the end
  std::set<std::string> ids;
  for (const auto& r : rep.rows) {
    SCOPED_TRACE(r.target_id + ": " + toString(r.status) + " " + r.reason);
    EXPECT_TRUE(ids.insert(r.target_id).second);
    if (r.target_id == "duct_underside") {
      EXPECT_EQ(r.status, TargetStatus::Unreachable);
      EXPECT_NE(r.reason.find("beyond the probe's reach"), std::string::npos);
      EXPECT_EQ(r.attempts, 0);  // never flown
      continue;
    }
    if (r.target_id == "duct_by_rod") {
      EXPECT_EQ(r.status, TargetStatus::Unreachable);
      EXPECT_EQ(r.reason.rfind("infeasible: cage at the contact pose", 0), 0u);
      EXPECT_NE(r.reason.find("occupied space"), std::string::npos);
      EXPECT_EQ(r.attempts, 0);  // never flown
      continue;
    }
    EXPECT_EQ(r.status, TargetStatus::Measured);
    // Issue 5: within 0.05 mm of truth (the multiple-echo estimate resolves
    // the 3 mm wall to well under that at 100 MHz sampling with interpolation).
    EXPECT_NEAR(r.thickness_mm, r.thickness_truth_mm, 0.05);
    EXPECT_NEAR(r.thickness_truth_mm, 3.0, 1e-9);  // the duct's wall (sim/worlds/README.md)
    // Contact was held with a positive force below the steps' 8 N force limit
    // (the 2 +- 0.3 N accuracy is the controller's test, issue 4).
    EXPECT_GT(r.force_mean_n, 0.5);
    EXPECT_LT(r.force_mean_n, 8.0);
    EXPECT_LT(r.contact_yz_error_m, 0.05);
  }

  // The simulator's ground truth: the cage never touched anything.
  const test::TruthCount truth = test::countCageCollisions(out);
  EXPECT_GT(truth.rows, 1000);
  EXPECT_EQ(truth.collisions, 0);

  // Issue 7: the approaches between targets came from the planner (the
  // mission declares <Map> and <Planner>): one "plan" event per flown target.
  EXPECT_GE(test::countEvents(out, "plan"), static_cast<int>(loaded.mission->targets.listed.size()));
}

}  // namespace
}  // namespace aerondt::mission
