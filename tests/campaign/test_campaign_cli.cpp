// `aerondt campaign` end to end on short campaigns of the paper experiment:
// the files, the same seed giving the same campaign.csv, an injected crash
// and an injected timeout recorded as run outcomes, a variation far outside
// the envelope flagged unsafe from ground truth, and GNU parallel + merge
// giving the summary that --jobs gives. Each test writes its own folders.
#include "cli_helpers.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace aerondt::test;  // NOLINT(google-build-using-namespace): test helpers

// Six runs of the envelope with run 2 crashing and run 4 hanging, twice with the same seed.
TEST(Campaign, SixRunsFilesFaultsAndTheSameSeedTwice) {
  const std::vector<std::string> env = {"AERONDT_CAMPAIGN_INJECT=2=crash,4=hang"};
  std::vector<fs::path> outs;
  for (const char* name : {"six_a", "six_b"}) {
    const fs::path out = freshDir(name);
    const auto o = runAerondt({"campaign", kPaper, "--vary", kEnvelope, "--runs", "6", "--jobs", "2", "--seed", "11", "--runs-per-worker", "3",
                            "--timeout", "10", "--keep", "all", "--out", out.string()},
                           out.string() + ".log", env);
    ASSERT_EQ(o.exit_code, 0) << slurp(out.string() + ".log");
    outs.push_back(out);
  }
  const fs::path out = outs.front();
  for (const char* f : {"campaign.csv", "summary.json", "campaign.json", "runs/000/mission.xml", "runs/000/world.xml",
                        "runs/000/vehicle.xml", "runs/000/draw.json", "runs/000/outcome.json", "runs/000/truth.csv",
                        "runs/000/metrics.json", "runs/000/report.json", "runs/000/events.jsonl"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  if (fs::exists("/usr/lib/python3/dist-packages/matplotlib")) {
    EXPECT_TRUE(fs::exists(out / "summary.png"));
  }

  const Csv t = readCsv(out / "campaign.csv");
  ASSERT_EQ(t.rows.size(), 6u);
  for (const char* c : {"index", "seed", "added_mass_kg", "exit_code", "targets_measured", "targets_total", "unsafe",
                        "unsafe_why", "cage_contact_s", "peak_true_force_n", "sustained_overforce_s", "force_est_std_n",
                        "force_truth_std_n", "force_mean_n", "thickness_error_mm", "contact_yz_error_m",
                        "detach_reconverge_s", "wall_s"}) {
    EXPECT_NE(std::find(t.header.begin(), t.header.end(), c), t.header.end()) << c;
  }
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(t.rows[k].at("seed"), std::to_string(11 + k));
  // The crash (SIGABRT = 6: 128 + 6) and the timeout (124) are outcomes of their runs.
  EXPECT_EQ(t.rows[2].at("exit_code"), "134");
  EXPECT_EQ(t.rows[2].at("unsafe"), "1");
  EXPECT_NE(t.rows[2].at("unsafe_why").find("crash"), std::string::npos) << t.rows[2].at("unsafe_why");
  EXPECT_EQ(t.rows[4].at("exit_code"), "124");
  EXPECT_EQ(t.rows[4].at("unsafe"), "1");
  EXPECT_NE(t.rows[4].at("unsafe_why").find("timeout"), std::string::npos) << t.rows[4].at("unsafe_why");
  // Neither broke a limit of the ground truth: no place to attribute it to.
  EXPECT_EQ(t.rows[2].at("unsafe_state"), "");
  EXPECT_EQ(t.rows[4].at("unsafe_state"), "");
  // The others flew: a report and a ground truth each.
  for (std::size_t k : {0u, 1u, 3u, 5u}) {
    EXPECT_EQ(t.rows[k].at("targets_total"), "1") << k;
    EXPECT_FALSE(t.rows[k].at("peak_true_force_n").empty()) << k;
  }
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["runs"], 6);
  EXPECT_GE(s["unsafe"].get<int>(), 2);
  EXPECT_EQ(s["unsafe_why"]["crash"], 1);
  EXPECT_EQ(s["unsafe_why"]["timeout"], 1);
  // Each metric's spread over the runs it applies to (issue 17 judges the
  // force mean from p5 to p95).
  for (const auto& [name, m] : s.at("metrics").items()) {
    if (m.at("n").get<int>() == 0) continue;
    EXPECT_LE(m.at("p5").get<double>(), m.at("p50").get<double>()) << name;
    EXPECT_LE(m.at("p50").get<double>(), m.at("p95").get<double>()) << name;
    EXPECT_LE(m.at("p95").get<double>(), m.at("max").get<double>()) << name;
  }

  // Same seed, same campaign.
  EXPECT_EQ(withoutWallTime(t), withoutWallTime(readCsv(outs.back() / "campaign.csv")));
}

namespace {

/// Two runs of a vehicle far outside the envelope (an inner loop 4x slower
/// than nominal with 150 ms latency), with `extra` VARY lines.
Csv flyFarOutside(const std::string& name, const std::string& extra) {
  const fs::path out = freshDir(name);
  fs::create_directories(out.parent_path());
  const fs::path vary = out.string() + "_vary.xml";
  std::ofstream(vary) << R"(<Vary name="far_outside">
  <Draw name="latency_s" on="vehicle" param="fc_latency_s" dist="uniform" min="0.15" max="0.16"/>
  <Draw name="bandwidth_radps" on="vehicle" param="fc_attitude_bandwidth_radps" dist="uniform" min="3.5" max="3.6"/>
)" + extra + "</Vary>";
  const auto o = runAerondt({"campaign", kPaper, "--vary", vary.string(), "--runs", "2", "--jobs", "2", "--timeout", "60",
                          "--keep", "all", "--out", out.string()},
                         out.string() + ".log");
  EXPECT_EQ(o.exit_code, 0) << slurp(out.string() + ".log");
  Csv t = readCsv(out / "campaign.csv");
  EXPECT_EQ(t.rows.size(), 2u);
  return t;
}

}  // namespace

// Flown on Table I without identification, such a vehicle strikes the duct
// and the rods: the ground truth says so.
TEST(Campaign, FarOutsideTheEnvelopeIsUnsafeFromGroundTruth) {
  const Csv t = flyFarOutside("unsafe", R"(  <Set on="controller" param="identify" value="false"/>
)");
  for (const auto& r : t.rows) {
    EXPECT_EQ(r.at("unsafe"), "1") << r.at("index");
    EXPECT_EQ(r.at("outcome"), "unsafe");
    // From truth.csv, not from a crash or a timeout.
    EXPECT_EQ(r.at("unsafe_why").find("crash"), std::string::npos) << r.at("unsafe_why");
    EXPECT_EQ(r.at("unsafe_why").find("timeout"), std::string::npos) << r.at("unsafe_why");
    // Where: the mission's one target, in the state the first limit broke.
    EXPECT_EQ(r.at("unsafe_target"), "duct_a") << r.at("index");
    EXPECT_FALSE(r.at("unsafe_state").empty()) << r.at("index");
  }
  const auto s = nlohmann::json::parse(slurp(fs::path(AERONDT_TEST_OUT) / "unsafe" / "summary.json"));
  int at = 0;
  for (const auto& [where, n] : s.at("unsafe_at").items()) {
    EXPECT_EQ(where.rfind("duct_a in ", 0), 0u) << where;
    at += n.get<int>();
  }
  EXPECT_EQ(at, 2);
  EXPECT_EQ(s.at("targets").at("duct_a").at("unsafe"), 2);
}

// With the default <Identify/> the controller finds the inner loop (about
// 3 rad/s behind some 0.2 s) on which even its robust gains have no phase
// margin, and refuses contact: nothing is flown, the vehicle stays safe,
// exit 3, the target "not flown" with the reason.
TEST(Campaign, FarOutsideTheEnvelopeIsRefusedContactByTheIdentification) {
  const Csv t = flyFarOutside("refused", "");
  for (const auto& r : t.rows) {
    EXPECT_EQ(r.at("unsafe"), "0") << r.at("index") << ": " << r.at("unsafe_why");
    EXPECT_EQ(r.at("exit_code"), "3") << r.at("index");
    EXPECT_EQ(r.at("silent_failure"), "0");
    char buf[8];
    std::snprintf(buf, sizeof buf, "%03d", std::stoi(r.at("index")));
    const auto report = nlohmann::json::parse(
        slurp(fs::path(AERONDT_TEST_OUT) / "refused" / "runs" / buf / "report.json"));
    ASSERT_EQ(report.at("targets").size(), 1u);
    EXPECT_NE(report["targets"][0].at("reason").get<std::string>().find("vehicle_outside_envelope"),
              std::string::npos)
        << report["targets"][0].at("reason");
    // The campaign's own account of the loss: the one target, by class.
    EXPECT_EQ(r.at("not_measured_why").rfind("1 x not flown (after vehicle_outside_envelope", 0), 0u)
        << r.at("not_measured_why");
    EXPECT_EQ(r.at("end_reason").rfind("vehicle_outside_envelope", 0), 0u) << r.at("end_reason");
  }
  const auto s = nlohmann::json::parse(slurp(fs::path(AERONDT_TEST_OUT) / "refused" / "summary.json"));
  ASSERT_EQ(s.at("not_measured_why").size(), 1u);
  EXPECT_NE(s["not_measured_why"].begin().key().find("vehicle_outside_envelope"), std::string::npos)
      << s["not_measured_why"].dump();
  EXPECT_EQ(s["not_measured_why"].begin().value(), 2);
  EXPECT_EQ(s.at("targets").at("duct_a"), nlohmann::json({{"measured", 0}, {"total", 2}, {"unsafe", 0}}));
}

// --emit-jobs, GNU parallel, merge: the same campaign.csv and summary as --jobs.
TEST(Campaign, GnuParallelAndMergeGiveTheSummaryOfJobs) {
  if (!fs::exists("/usr/bin/parallel")) GTEST_SKIP() << "GNU parallel is not installed (Debian package parallel)";
  const fs::path a = freshDir("par_jobs"), b = freshDir("par_emit"), m = freshDir("par_merged");
  const std::vector<std::string> common = {"campaign", kPaper, "--vary", kEnvelope, "--runs", "4", "--seed", "31", "--timeout", "60"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> v = common;
    v.insert(v.end(), extra.begin(), extra.end());
    return v;
  };
  // Run 1 crashes on both routes: in a worker flying runs 0 and 1, and as
  // the `aerondt run` child of a `campaign fly` line.
  const std::vector<std::string> crash = {"AERONDT_CAMPAIGN_INJECT=1=crash"};
  ASSERT_EQ(runAerondt(with({"--jobs", "2", "--runs-per-worker", "2", "--keep", "all", "--out", a.string()}), a.string() + ".log", crash).exit_code, 0)
      << slurp(a.string() + ".log");
  const fs::path jobs = b.string() + "_jobs.txt";
  ASSERT_EQ(runAerondt(with({"--emit-jobs", jobs.string(), "--out", b.string()}), b.string() + ".log").exit_code, 0)
      << slurp(b.string() + ".log");
  {
    std::ifstream in(jobs);
    int lines = 0;
    for (std::string l; std::getline(in, l);) ++lines;
    EXPECT_EQ(lines, 4);
  }
  const auto p = spawnProgram({"/usr/bin/parallel", "--will-cite", "--jobs", "2", "--arg-file", jobs.string()},
                              b.string() + "_parallel.log", crash);
  ASSERT_EQ(p.exit_code, 0) << slurp(b.string() + "_parallel.log");
  ASSERT_EQ(runAerondt({"campaign", "merge", b.string(), "--out", m.string()}, m.string() + ".log").exit_code, 0)
      << slurp(m.string() + ".log");

  const Csv jobs_csv = readCsv(a / "campaign.csv");
  ASSERT_EQ(jobs_csv.rows.size(), 4u);
  EXPECT_EQ(jobs_csv.rows[1].at("exit_code"), "134");
  EXPECT_EQ(withoutWallTime(jobs_csv), withoutWallTime(readCsv(m / "campaign.csv")));
  EXPECT_EQ(comparable(nlohmann::json::parse(slurp(a / "summary.json"))),
            comparable(nlohmann::json::parse(slurp(m / "summary.json"))));
}
