// Perception-driven plant survey (issue 15): missions/plant_scan_survey.xml
// with its <Extract> cut down to three regions of the scan (the 600 and
// 800 mm pipes and the tank, 7 targets) and a 4.5 min battery (half the stock one), so that the
// survey needs sorties; flown on seed 1. The targets come from the scan
// (maps/plant.pcd, what `aerondt sim scan plant` writes), each one's report
// row says so (source "extractor") and carries its region's material hints,
// the survey lands for a fresh battery at least once, every measured
// thickness is within 0.1 mm of truth and the cage never touches anything
// but the floor in the simulator's ground truth.
#include "aerondt/mission/flight.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/report.hpp"
#include "aerondt/core/clock.hpp"
#include "aerondt/interfaces/map_source.hpp"
#include "aerondt/interfaces/platform.hpp"
#include "aerondt/plugin/host.hpp"
#include "survey_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace aerondt::mission {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The shipped mission with fewer regions and a small battery.
std::string smallSurvey() {
  std::string xml = slurp(AERONDT_SOURCE_DIR "/missions/plant_scan_survey.xml");
  const auto replace = [&xml](const std::string& from, const std::string& to) {
    const auto at = xml.find(from);
    if (at == std::string::npos) return false;
    xml.replace(at, from.size(), to);
    return true;
  };
  EXPECT_TRUE(replace("<Platform component=\"sim\" world=\"plant\"/>",
                      "<Platform component=\"sim\" world=\"plant\" "
                      "vehicle_overrides=\"battery_hover_minutes=4.5, battery_swap_s=20\"/>"));
  const auto from = xml.find("<Exclude");
  const auto to = xml.find("</Extract>");
  EXPECT_NE(from, std::string::npos);
  EXPECT_NE(to, std::string::npos);
  if (from != std::string::npos && to != std::string::npos) {
    xml.replace(from, to - from, R"(<Exclude min="3.0 -6 5.6" max="5.0 6 6.5"/>
      <Region name="p600" min="3.5 -5 3.0" max="4.0 5 3.8" surface="cylinder"
              min_radius_m="0.25" max_radius_m="0.35" facing="-1 0 0" max_facing_deg="45"
              seat_facing="true" count="3" material="carbon_steel" thickness_mm="8"/>
      <Region name="p800" min="3.4 -5 4.3" max="4.0 5 5.3" surface="cylinder"
              min_radius_m="0.35" max_radius_m="0.45" facing="-1 0 0" max_facing_deg="45"
              seat_facing="true" count="2" material="carbon_steel" thickness_mm="12"/>
      <Region name="tank" min="9.9 -1.7 1.0" max="10.5 1.7 3.6" surface="cylinder"
              min_radius_m="3.5" facing="-1 0 0" max_facing_deg="22" count="2"
              material="carbon_steel" thickness_mm="10"/>
    )");
  }
  EXPECT_TRUE(replace("sorties=\"true\"", "sorties=\"true\" endurance_min=\"4.5\""));
  EXPECT_TRUE(replace("battery_swap_s=\"120\"", "battery_swap_s=\"25\""));
  return xml;
}

TEST(PlantScanSurvey, ExtractedTargetsFlownInSortiesWithoutCageContact) {
  plugin::Host host;
  const auto loaded =
      parseMission(smallSurvey(), AERONDT_SOURCE_DIR "/missions/plant_scan_small.xml", host.registry());
  std::string diags;
  for (const auto& d : loaded.diagnostics) diags += d.text() + "\n";
  ASSERT_TRUE(loaded.ok()) << diags;
  ASSERT_TRUE(loaded.mission->targets.extract);
  EXPECT_TRUE(loaded.mission->targets.listed.empty());  // nothing typed in

  const fs::path out = fs::temp_directory_path() / "aerondt_mission_lang" / "plant_scan_survey";
  fs::remove_all(out);
  fs::create_directories(out);
  FlightOptions o;
  o.out_dir = out.string();
  o.seed = 1;
  std::string extraction;
  o.message = [&](const std::string& s) {
    if (s.rfind("extractor", 0) == 0) extraction = s;
  };
  o.on_report = [&](const SurveyReport& r) { writeReport(out.string(), r); };
  const FlightResult f = flyMission(*loaded.mission, host.registry(), o);
  ASSERT_TRUE(f.ok()) << f.status;
  EXPECT_TRUE(f.outcome.completed) << f.outcome.status;

  // Extraction: 3 + 2 + 2 targets from the scan, each named after its region.
  EXPECT_EQ(f.targets.size(), 7u) << extraction;
  EXPECT_NE(extraction.find("p600: 3 of"), std::string::npos) << extraction;

  const SurveyReport rep = readReport(out.string());
  ASSERT_EQ(rep.rows.size(), f.targets.size());
  int measured = 0;
  std::set<int> sorties;
  for (const auto& r : rep.rows) {
    SCOPED_TRACE(r.target_id + ": " + toString(r.status) + " " + r.reason);
    EXPECT_EQ(r.source, "extractor");
    EXPECT_EQ(r.material, "carbon_steel");
    const std::string region = r.target_id.substr(0, r.target_id.find('_'));
    EXPECT_TRUE(region == "p600" || region == "p800" || region == "tank");
    if (r.sortie > 0) sorties.insert(r.sortie);
    if (r.status != TargetStatus::Measured) continue;
    ++measured;
    EXPECT_NEAR(r.thickness_mm, r.thickness_truth_mm, 0.1);
    // The region's nominal wall is the world's (sim/worlds/README.md).
    EXPECT_DOUBLE_EQ(r.nominal_thickness_mm, r.thickness_truth_mm);
  }
  EXPECT_GE(measured, static_cast<int>(rep.rows.size()) - 1);  // seed 1: 7 of 7
  EXPECT_GE(sorties.size(), 2u);  // a 4.5 min battery does not hold 7 targets

  const test::TruthCount truth = test::countCageCollisions(out);
  EXPECT_GT(truth.rows, 10000);
  EXPECT_EQ(truth.collisions, 0);
  EXPECT_GE(test::countEvents(out, "plan"), static_cast<int>(rep.rows.size()));
  EXPECT_EQ(test::countEvents(out, "extract"), 1);  // the extraction's summary, in events.jsonl
}

// Selection by CML list: <Extract cml_file> turns the plant's condition-
// monitoring locations into the targets (snapped to the scan, their CSV ids
// kept, source "cml"), a <Region> adds its hints; no flight
// (extractMissionTargets, what `aerondt validate --map` lists).
TEST(PlantScanSurvey, CmlListBecomesTheTargets) {
  const fs::path dir = fs::temp_directory_path() / "aerondt_mission_lang" / "plant_cml";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream csv(dir / "cmls.csv");
    csv << "id,x,y,z,nx,ny,nz\n"
           "CML-800-1,3.62,-1.0,4.80,-1,0,0\n"  // 2 cm off the 800 mm pipe
           "CML-800-2,3.60,1.0,4.82,-1,0,0\n"
           "CML-T-1,10.02,0.5,2.0,-1,0,0\n";  // the tank
  }
  std::string xml = slurp(AERONDT_SOURCE_DIR "/missions/plant_scan_survey.xml");
  const auto from = xml.find("<Extract ");
  const auto to = xml.find("</Extract>") + std::string("</Extract>").size();
  ASSERT_NE(from, std::string::npos);
  xml.replace(from, to - from,
              "<Extract component=\"surface_targets\" cml_file=\"" + (dir / "cmls.csv").string() +
                  "\"><Region name=\"tank\" min=\"9.5 -3 0\" max=\"11 3 7\" material=\"carbon_steel\" "
                  "thickness_mm=\"10\"/><Region name=\"rack\" max=\"5 6 7\"/></Extract>");
  plugin::Host host;
  const auto loaded =
      parseMission(xml, AERONDT_SOURCE_DIR "/missions/plant_cml.xml", host.registry());
  std::string diags;
  for (const auto& d : loaded.diagnostics) diags += d.text() + "\n";
  ASSERT_TRUE(loaded.ok()) << diags;
  const Mission& m = *loaded.mission;
  EXPECT_FALSE(m.targets.extractor->params.flag("surface_targets"));  // only the CML list
  auto source = host.registry().create<MapSource>(m.map->component, m.map->params);
  SimClock clock;
  ComponentContext ctx;
  ctx.clock = &clock;
  source->activate(ctx);
  const auto map = source->load(m.map->file, Deadline::in(600.0), {});
  ASSERT_TRUE(map.ok()) << map.status;
  auto platform = host.registry().create<Platform>(m.platform->component, m.platform->params);
  const ExtractedTargets ex =
      extractMissionTargets(m, host.registry(), map.map, platform->info(), ctx, {});
  ASSERT_TRUE(ex.status.ok()) << ex.status;
  ASSERT_EQ(ex.targets.size(), 3u) << ex.message;
  std::set<std::string> ids;
  for (const auto& t : ex.targets) {
    SCOPED_TRACE(t.id);
    ids.insert(t.id);
    EXPECT_EQ(t.source, "cml");
    EXPECT_LT(t.normal.x(), -0.9);
    if (t.id == "CML-T-1") {
      EXPECT_EQ(t.metadata.at("material"), "carbon_steel");
      EXPECT_EQ(t.metadata.at("region"), "tank");
      EXPECT_NEAR(t.position.x(), 14.0 - std::sqrt(16.0 - 0.25), 0.02);  // on the tank wall
    } else {
      EXPECT_EQ(t.metadata.at("region"), "rack");
      EXPECT_NEAR(t.position.x(), 3.6, 0.02);  // snapped onto the pipe
    }
  }
  EXPECT_EQ(ids, (std::set<std::string>{"CML-800-1", "CML-800-2", "CML-T-1"}));
}

// --resume with a report whose target of the same id is elsewhere (a survey
// of another scan): refused before anything flies.
TEST(PlantScanSurvey, ResumeOfAnotherScansSurveyIsRefused) {
  plugin::Host host;
  const auto loaded =
      parseMission(smallSurvey(), AERONDT_SOURCE_DIR "/missions/plant_scan_small.xml", host.registry());
  ASSERT_TRUE(loaded.ok());
  const fs::path out = fs::temp_directory_path() / "aerondt_mission_lang" / "plant_scan_resume";
  fs::remove_all(out);
  fs::create_directories(out);
  FlightOptions o;
  o.out_dir = out.string();
  ReportRow row;
  row.target_id = "p600_01";
  row.position = {3.7, 0.0, 3.4};  // p600_01 is at the rack's end, y < -4
  row.normal = {-1, 0, 0};
  row.status = TargetStatus::Measured;
  o.previous_rows = {row};
  const FlightResult f = flyMission(*loaded.mission, host.registry(), o);
  EXPECT_EQ(f.status.code(), StatusCode::InvalidInput) << f.status;
  EXPECT_NE(f.status.reason().find("target 'p600_01' (extractor) is not where the report has it"),
            std::string::npos)
      << f.status;
  EXPECT_FALSE(fs::exists(out / "flight.csv"));
}

}  // namespace
}  // namespace aerondt::mission
