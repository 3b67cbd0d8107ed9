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
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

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

namespace aerondt::mission {
namespace {

/// missions/duct_survey.xml with a battery of 3 minutes at hover (a third
/// of the stock Elios 3's) and the survey in sorties: 9 targets do not fit
/// in one battery.
MissionLoadResult ductInSorties(const plugin::Registry& reg) {
  std::ifstream in(AERONDT_SOURCE_DIR "/missions/duct_survey.xml");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string xml = buf.str();
  auto replace = [&xml](const std::string& a, const std::string& b) {
    const auto at = xml.find(a);
    if (at != std::string::npos) xml.replace(at, a.size(), b);
    return at != std::string::npos;
  };
  EXPECT_TRUE(replace("world=\"paper_duct\"/>",
                      "world=\"paper_duct\" vehicle_overrides=\"battery_hover_minutes=3\"/>"));
  EXPECT_TRUE(replace("attempts=\"2\">",
                      "attempts=\"2\" sorties=\"true\" endurance_min=\"3\" battery_swap_s=\"120\">"));
  EXPECT_TRUE(replace("<Battery min_fraction=\"0.2\"/>", "<Battery min_fraction=\"0.1\"/>"));
  return parseMission(xml, AERONDT_SOURCE_DIR "/missions/duct_sorties.xml", reg);
}

struct Flown {
  FlightResult f;
  SurveyReport rep;
};

Flown fly(const plugin::Host& host, const Mission& m, const fs::path& out,
          std::vector<ReportRow> previous = {}, std::function<bool()> stop = {},
          std::function<void(const SurveyReport&)> seen = {}) {
  FlightOptions o;
  o.out_dir = out.string();
  o.seed = 3;
  o.previous_rows = std::move(previous);
  o.stop = std::move(stop);
  o.on_report = [&](const SurveyReport& r) {
    writeReport(out.string(), r);
    if (seen) seen(r);
  };
  Flown r{flyMission(m, host.registry(), o), {}};
  r.rep = readReport(out.string());
  return r;
}

/// Battery fraction (flight.csv) at each "landed, motors off" sortie event.
std::vector<double> batteryAtLandings(const fs::path& out) {
  std::vector<double> times;
  std::ifstream ev(out / "events.jsonl");
  for (std::string line; std::getline(ev, line);) {
    if (line.find("\"kind\":\"sortie\"") == std::string::npos ||
        line.find("landed, motors off") == std::string::npos)
      continue;
    times.push_back(std::stod(line.substr(line.find("\"t_s\":") + 6)));
  }
  std::ifstream csv(out / "flight.csv");
  std::string header;
  std::getline(csv, header);
  int col = 0, battery = -1;
  std::stringstream hs(header);
  for (std::string h; std::getline(hs, h, ','); ++col)
    if (h == "battery") battery = col;
  std::vector<double> at;
  if (battery < 0) return at;
  std::size_t k = 0;
  for (std::string line; k < times.size() && std::getline(csv, line);) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (static_cast<int>(f.size()) <= battery) continue;
    if (std::stod(f[0]) >= times[k]) {
      at.push_back(std::stod(f[battery]));
      ++k;
    }
  }
  return at;
}

// Issue 15, part 3: each sortie ends at home with at least the reserve
// (25 %), lands, gets a fresh battery after the pause and flies on; every
// target is measured, the report says which sortie measured what, and the
// cage touched nothing but the floor (landings).
TEST(DuctSurvey, FliesInSortiesThatEachLandWithTheReserve) {
  plugin::Host host;
  const auto loaded = ductInSorties(host.registry());
  ASSERT_TRUE(loaded.ok());
  const fs::path out = fs::temp_directory_path() / "aerondt_mission_lang" / "duct_sorties";
  fs::remove_all(out);
  fs::create_directories(out);
  const Flown r = fly(host, *loaded.mission, out);
  ASSERT_TRUE(r.f.ok()) << r.f.status;
  EXPECT_TRUE(r.f.outcome.completed) << r.f.outcome.status;
  ASSERT_EQ(r.rep.rows.size(), 9u);
  std::set<int> sorties;
  int last = 0;
  for (const auto& row : r.rep.rows) {
    SCOPED_TRACE(row.target_id + ": " + row.reason);
    EXPECT_EQ(row.status, TargetStatus::Measured);
    EXPECT_NEAR(row.thickness_mm, row.thickness_truth_mm, 0.05);
    EXPECT_GE(row.sortie, last);  // rows are in flying order (nearest first)
    last = row.sortie;
    sorties.insert(row.sortie);
  }
  // 9 targets of ~50 s on a 3 min battery with a 25 % reserve: 3 or 4 sorties.
  EXPECT_GE(sorties.size(), 3u);
  EXPECT_EQ(*sorties.begin(), 1);
  const std::vector<double> landed = batteryAtLandings(out);
  EXPECT_EQ(landed.size() + 1, sorties.size());
  for (double b : landed) EXPECT_GE(b, 0.25 - 0.01);
  const TruthSafety truth = judgeTruthSafety(out.string());
  ASSERT_TRUE(truth.ok) << truth.reason;
  EXPECT_FALSE(truth.unsafe()) << truth.violations.front();
  EXPECT_EQ(truth.peak_cage_force_n, 0.0);  // nothing but the floor
  EXPECT_GT(truth.floor_contact_s, 120.0 * static_cast<double>(landed.size()) - 1.0);
}

// --resume across sorties: a survey stopped in its second sortie resumes
// with the targets measured so far kept (not flown again) and its sorties
// numbered on from the last.
TEST(DuctSurvey, ResumeAcrossSortiesFliesOnlyTheRest) {
  plugin::Host host;
  const auto loaded = ductInSorties(host.registry());
  ASSERT_TRUE(loaded.ok());
  const fs::path out = fs::temp_directory_path() / "aerondt_mission_lang" / "duct_sorties_resume";
  fs::remove_all(out);
  fs::create_directories(out / "resume");
  int in_second = 0;  // targets measured in sortie 2, from the reports handed over
  const Flown first = fly(
      host, *loaded.mission, out, {}, [&] { return in_second >= 1; },
      [&](const SurveyReport& r) {
        in_second = 0;
        for (const auto& row : r.rows)
          in_second += row.status == TargetStatus::Measured && row.sortie == 2 ? 1 : 0;
      });
  ASSERT_TRUE(first.f.ok()) << first.f.status;
  EXPECT_TRUE(first.f.outcome.stopped_by_user);
  std::map<std::string, ReportRow> kept;
  for (const auto& row : first.rep.rows)
    if (row.status == TargetStatus::Measured) kept[row.target_id] = row;
  ASSERT_GE(kept.size(), 4u);
  ASSERT_LT(kept.size(), 9u);

  const Flown second = fly(host, *loaded.mission, out / "resume", first.rep.rows);
  ASSERT_TRUE(second.f.ok()) << second.f.status;
  EXPECT_TRUE(second.f.outcome.completed) << second.f.outcome.status;
  int flown_again = 0;
  for (const auto& row : second.rep.rows) {
    SCOPED_TRACE(row.target_id);
    EXPECT_EQ(row.status, TargetStatus::Measured);
    if (auto k = kept.find(row.target_id); k != kept.end()) {
      EXPECT_EQ(row.sortie, k->second.sortie);
      EXPECT_EQ(row.start_s, k->second.start_s);  // the committed row, not a new flight
    } else {
      ++flown_again;
      EXPECT_GE(row.sortie, 3);  // the resumed run is a new battery: sortie 3 on
    }
  }
  EXPECT_EQ(flown_again, 9 - static_cast<int>(kept.size()));
}

}  // namespace
}  // namespace aerondt::mission
