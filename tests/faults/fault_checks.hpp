// What every software-fault test checks at the end of `aerondt run`: the
// vehicle safe by ground truth (truth.csv, aerondt/mission/truth_safety.hpp),
// the probe free, the report complete (report.json and report.csv parse,
// agree, and give every target a status, and a reason when not measured).
#pragma once

#include "aerondt/mission/truth_safety.hpp"
#include "cli_helpers.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

namespace aerondt::test {

inline const std::string kFaultPlugins = AERONDT_FAULT_PLUGIN_DIR;
inline const std::string kDuctSurvey = kSource + "/missions/duct_survey.xml";

/// `aerondt run MISSION --out DIR -q --no-plots` with the faulty components' plugin.
inline ProcessOutcome runMission(const std::string& mission, const fs::path& out,
                                 std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"run", mission, "--out", out.string(), "-q", "--no-plots",
                                "--plugin-path", kFaultPlugins};
  args.insert(args.end(), extra.begin(), extra.end());
  return runAerondt(args, out.string() + ".log");
}

/// Writes `xml` as NAME.xml beside the test's output folder; its path.
inline std::string writeMission(const std::string& name, const std::string& xml) {
  const fs::path p = freshDir(name).string() + ".xml";
  std::ofstream(p) << xml;
  return p.string();
}

/// The paper's single-point mission with other <Controller> and <NdtSensor> elements.
inline std::string paperMissionWith(const std::string& controller, const std::string& ndt) {
  std::string xml = slurp(kPaper);
  const auto swap = [&xml](const std::string& from, const std::string& to) {
    const auto at = xml.find(from);
    if (at == std::string::npos) throw std::logic_error("paper mission: no " + from);
    xml.replace(at, from.size(), to);
  };
  swap(R"(<Controller component="admittance"/>)", controller);
  swap(R"(<NdtSensor component="ut_multi_echo"/>)", ndt);
  return xml;
}

/// Safe by ground truth over the whole run (MaxForce `max_force_n`), and at
/// the end the probe is off the wall, the magnet released.
inline void expectSafeByTruth(const fs::path& dir, double max_force_n = 20.0) {
  mission::SafetyLimits lim;
  lim.max_force_n = max_force_n;
  const mission::TruthSafety s = mission::judgeTruthSafety(dir.string(), lim);
  ASSERT_TRUE(s.ok) << dir << ": " << s.reason;
  EXPECT_FALSE(s.unsafe()) << dir << ": " << s.violations.front();
  const Csv truth = readCsv(dir / "truth.csv");
  ASSERT_FALSE(truth.rows.empty()) << dir;
  EXPECT_EQ(std::stod(truth.rows.back().at("in_contact")), 0.0) << dir;
  EXPECT_EQ(std::stod(truth.rows.back().at("magnet_attached")), 0.0) << dir;
}

/// The truth row at or just after `t_s`.
inline std::map<std::string, std::string> truthAt(const fs::path& dir, double t_s) {
  const Csv truth = readCsv(dir / "truth.csv");
  for (const auto& r : truth.rows)
    if (std::stod(r.at("t_s")) >= t_s - 1e-9) return r;
  return truth.rows.empty() ? std::map<std::string, std::string>{} : truth.rows.back();
}

/// The events of an events.jsonl; a last line cut by a kill is left out.
inline std::vector<nlohmann::json> readEvents(const fs::path& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded()) out.push_back(std::move(j));
  }
  return out;
}

/// The first event of `kind` whose message holds `text`, or null.
inline nlohmann::json findEvent(const std::vector<nlohmann::json>& events, const std::string& kind,
                                const std::string& text = {}) {
  for (const auto& e : events)
    if (e.value("kind", "") == kind && e.value("message", "").find(text) != std::string::npos) return e;
  return nullptr;
}

/// report.json and report.csv parse and agree, with exactly the targets
/// `ids`, each with a status and a reason unless measured. Returns report.json.
inline nlohmann::json expectCompleteReport(const fs::path& dir, const std::set<std::string>& ids) {
  const auto report = nlohmann::json::parse(slurp(dir / "report.json"), nullptr, false);
  EXPECT_FALSE(report.is_discarded()) << dir << "/report.json does not parse";
  if (report.is_discarded()) return report;
  const Csv csv = readCsv(dir / "report.csv");
  EXPECT_EQ(csv.rows.size(), report.at("targets").size()) << dir;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < report.at("targets").size(); ++i) {
    const auto& t = report["targets"][i];
    const std::string id = t.at("target_id"), status = t.at("status"), reason = t.at("reason");
    seen.insert(id);
    EXPECT_TRUE(status == "measured" || status == "failed" || status == "skipped" ||
                status == "unreachable") << id << ": " << status;
    if (status != "measured") {
      EXPECT_FALSE(reason.empty()) << id << " is " << status << " with no reason";
    }
    if (i < csv.rows.size()) {
      EXPECT_EQ(csv.rows[i].at("target_id"), id) << dir;
      EXPECT_EQ(csv.rows[i].at("status"), status) << dir << ": " << id;
      EXPECT_EQ(csv.rows[i].at("reason"), reason) << dir << ": " << id;
    }
  }
  EXPECT_EQ(seen, ids) << dir;
  return report;
}

}  // namespace aerondt::test
