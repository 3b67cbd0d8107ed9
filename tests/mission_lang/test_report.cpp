// Survey report files (CSV, JSON, atomic writes) and resume: a run stopped
// after k targets resumes without flying them again, and the report has each
// target exactly once.
#include "aerondt/core/error.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/report.hpp"
#include "aerondt/mission/runner.hpp"
#include "fakes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace aerondt::mission {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

SurveyReport sample() {
  SurveyReport r;
  r.mission = "m";
  r.simulated = true;
  ReportRow a;
  a.target_id = "A";
  a.position = {1, 2, 3};
  a.normal = {-1, 0, 0};
  a.status = TargetStatus::Measured;
  a.thickness_mm = 3.01;
  a.quality = 0.9;
  a.force_mean_n = 2.0;
  a.force_std_n = 0.1;
  a.contact_yz_error_m = 0.01;
  a.attempts = 1;
  a.start_s = 0;
  a.end_s = 10;
  a.thickness_truth_mm = 3.0;
  a.source = "extractor";
  a.material = "carbon_steel";
  a.nominal_thickness_mm = 3.2;
  ReportRow b;
  b.target_id = "B,\"quoted\"";
  b.status = TargetStatus::Unreachable;
  b.reason = "no path, really";
  r.rows = {a, b};
  return r;
}

TEST(Report, CsvHasEveryColumnAndEmptyCellsForMissingValues) {
  const std::string csv = reportCsv(sample());
  std::istringstream in(csv);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(header,
            "target_id,x,y,z,nx,ny,nz,status,reason,thickness_mm,quality,force_mean_n,force_std_n,"
            "contact_yz_error_m,attempts,start_s,end_s,thickness_truth_mm,sortie,source,material,"
            "nominal_thickness_mm");
  // The sortie is empty for a target that was not flown (0).
  EXPECT_EQ(first, "A,1,2,3,-1,0,0,measured,,3.01,0.9,2,0.1,0.01,1,0,10,3,,extractor,carbon_steel,3.2");
  EXPECT_EQ(second, "\"B,\"\"quoted\"\"\",0,0,0,1,0,0,unreachable,\"no path, really\",,,,,,0,,,,,,,");
}

TEST(Report, JsonRoundTripAndAtomicWrite) {
  const std::string dir = testing::freshDir("json");
  writeReport(dir, sample());
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();  // renamed
  }
  const SurveyReport back = readReport(dir);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.mission, "m");
  EXPECT_TRUE(back.simulated);
  EXPECT_EQ(back.rows[0].status, TargetStatus::Measured);
  EXPECT_DOUBLE_EQ(back.rows[0].thickness_mm, 3.01);
  EXPECT_EQ(back.rows[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(std::isnan(back.rows[1].thickness_mm));  // null in the JSON
  EXPECT_EQ(back.rows[1].reason, "no path, really");
  EXPECT_EQ(back.rows[0].source, "extractor");  // where the target came from, and its hints
  EXPECT_EQ(back.rows[0].material, "carbon_steel");
  EXPECT_DOUBLE_EQ(back.rows[0].nominal_thickness_mm, 3.2);
  EXPECT_TRUE(back.rows[1].material.empty());
  EXPECT_TRUE(std::isnan(back.rows[1].nominal_thickness_mm));
  EXPECT_NE(slurp(dir + "/report.json").find("\"thickness_mm\": null"), std::string::npos);
}

TEST(Report, BadReportIsAConfigError) {
  const std::string dir = testing::freshDir("bad");
  EXPECT_THROW((void)readReport(dir), ConfigError);
  testing::writeFile(dir, "report.json", "{\"targets\": [{\"target_id\": \"A\"}]}");
  EXPECT_THROW((void)readReport(dir), ConfigError);
  testing::writeFile(dir, "report.json", "{not json");
  EXPECT_THROW((void)readReport(dir), ConfigError);
}

TEST(Resume, StoppedRunResumesWithoutRepeatingTargets) {
  testing::World world;
  plugin::Registry reg;
  testing::addFakes(reg, world);
  std::string targets;
  for (int i = 0; i < 6; ++i) {
    targets += "<Target id=\"T" + std::to_string(i) + "\" position=\"" + std::to_string(i) +
               " 0 1\" normal=\"-1 0 0\"/>";
  }
  const std::string xml = R"(<Mission name="resume">
  <Platform component="fake_platform"/><Controller component="fake_controller"/>
  <Targets>)" + targets + R"(</Targets>
  <ForEachTarget on_failure="skip"><TestStep duration_s="1"/><TestMeasure duration_s="1"/></ForEachTarget>
</Mission>)";
  auto loaded = parseMission(xml, "resume.xml", reg);
  ASSERT_TRUE(loaded.ok());
  const Mission& m = *loaded.mission;
  const std::string dir = testing::freshDir("out");

  // First run: "killed" (stopped) during the fourth target, k = 3 measured.
  {
    testing::FakeRuntime rt(world);
    RunOptions opt;
    opt.stop = [&] { return world.clock.now_s() > 7.0; };
    opt.on_report = [&](const SurveyReport& r) { writeReport(dir, r); };
    MissionRunner runner(m, reg, rt, m.targets.listed, opt);
    const auto o = runner.run();
    EXPECT_TRUE(o.stopped_by_user);
  }
  SurveyReport first = readReport(dir);
  ASSERT_EQ(first.rows.size(), 6u);
  int measured = 0;
  for (const auto& r : first.rows) measured += r.status == TargetStatus::Measured ? 1 : 0;
  EXPECT_EQ(measured, 3);
  EXPECT_FALSE(first.complete);
  EXPECT_EQ(world.flown_targets.size(), 4u);  // T3 was interrupted

  // Resume from the report on disk.
  world.flown_targets.clear();
  {
    testing::FakeRuntime rt(world);
    RunOptions opt;
    opt.previous_rows = readReport(dir).rows;
    opt.on_report = [&](const SurveyReport& r) { writeReport(dir, r); };
    MissionRunner runner(m, reg, rt, m.targets.listed, opt);
    const auto o = runner.run();
    EXPECT_TRUE(o.ok()) << o.status;
  }
  EXPECT_EQ(world.flown_targets, (std::vector<std::string>{"T3", "T4", "T5"}));
  const SurveyReport done = readReport(dir);
  EXPECT_TRUE(done.complete);
  ASSERT_EQ(done.rows.size(), 6u);
  std::set<std::string> ids;
  for (const auto& r : done.rows) {
    EXPECT_TRUE(ids.insert(r.target_id).second) << "twice: " << r.target_id;
    EXPECT_EQ(r.status, TargetStatus::Measured) << r.target_id;
  }
  // The resumed rows keep the first run's figures (not flown again).
  EXPECT_DOUBLE_EQ(done.rows[0].end_s, first.rows[0].end_s);
  // The CSV has a header and one line per target.
  std::istringstream csv(slurp(dir + "/report.csv"));
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 7);
}

}  // namespace
}  // namespace aerondt::mission
