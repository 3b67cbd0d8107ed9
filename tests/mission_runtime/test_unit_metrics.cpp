// Metrics from synthetic run files with known answers: RMSE over states 2..6,
// force mean/std along the normal in Measure, tangent-plane tip error,
// good-and-stable share, detach re-convergence from the truth release,
// outcome from the event log.
#include "flight_recorder.hpp"

#include "aerondt/mission/metrics.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

namespace aerondt::mission {
namespace {

using detail::FlightRecorder;

std::string dirFor(const std::string& name) {
  const auto d = std::filesystem::path(AERONDT_TEST_OUT_DIR) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

/// Writes one CSV from per-row maps of column values (missing ones = 0).
void writeCsv(const std::string& path, const std::vector<std::string>& cols,
              const std::vector<std::map<std::string, double>>& rows) {
  std::ofstream f(path);
  f << "t_s";
  for (const auto& c : cols) f << ',' << c;
  f << '\n';
  for (const auto& r : rows) {
    f << r.at("t_s");
    for (const auto& c : cols) {
      auto it = r.find(c);
      f << ',' << (it == r.end() ? 0.0 : it->second);
    }
    f << '\n';
  }
}

struct Synthetic {
  std::vector<std::map<std::string, double>> flight, truth;
};

/// 100 Hz: Approach 0..4 s, Measure 4..6 s, Detach 6..10 s, then Idle.
Synthetic makeRun() {
  Synthetic s;
  for (int i = 0; i < 1100; ++i) {
    const double t = 0.01 * i;
    std::map<std::string, double> f{{"t_s", t}, {"target_index", 0}};
    std::map<std::string, double> g{{"t_s", t}};
    const int state = t < 4 ? 2 : t < 6 ? 5 : t < 10 ? 6 : 1;
    f["state"] = state;
    g["state"] = state;
    f["px"] = 1.0;
    f["py"] = 0.0;
    f["pz"] = 1.4;
    f["pr_x"] = 1.0 + 0.01;
    f["pr_y"] = -0.02;
    f["pr_z"] = 1.4 + 0.03;
    if (state == 6 && t < 7.0) f["pr_x"] = 1.2;  // the detach spike, back under 5 cm at 7 s
    if (state == 1) f["pr_x"] = 5.0;             // outside the procedure: ignored
    if (state == 5) {
      const double fn = (i % 2 == 0) ? 1.9 : 2.1;
      f["f_normal"] = fn;
      f["fx"] = -fn;  // normal is -x
      f["tip_x"] = 2.0;
      f["tip_y"] = 0.003;
      f["tip_z"] = 1.404;
      f["ndt_good_stable"] = (i % 10 == 0) ? 0.0 : 1.0;
      g["in_contact"] = 1;
      g["thickness_truth_mm"] = 3.0;
      g["fx"] = (i % 4 < 2) ? -1.7 : -2.3;  // true contact 2.0 +- 0.3 N
    }
    g["magnet_attached"] = (t < 6.5) && t >= 4 ? 1.0 : 0.0;
    s.flight.push_back(f);
    s.truth.push_back(g);
  }
  return s;
}

void writeEvents(const std::string& dir, bool failure) {
  std::ofstream e(dir + "/events.jsonl");
  e << R"({"t_s":0.0,"kind":"target","message":"target duct_a","id":"duct_a","index":0,"normal":[-1.0,0.0,0.0],"position":[2.0,0.0,1.4]})"
    << '\n';
  if (failure) {
    e << R"({"t_s":5.0,"kind":"failure","message":"contact_lost: force 0.1 N"})" << '\n';
  } else {
    e << R"({"t_s":6.0,"kind":"measurement","message":"thickness","thickness_mm":3.01,"target_index":0})"
      << '\n';
  }
}

TEST(Metrics, KnownAnswersFromSyntheticFiles) {
  const std::string dir = dirFor("metrics_synthetic");
  const Synthetic s = makeRun();
  writeCsv(dir + "/flight.csv", FlightRecorder::flightColumns(), s.flight);
  writeCsv(dir + "/truth.csv", FlightRecorder::truthColumns(), s.truth);
  writeEvents(dir, false);
  const ExperimentMetrics m = writeMetrics(dir);
  ASSERT_TRUE(m.ok()) << m.status.reason();
  // Detach rows before 7 s carry a 0.2 m x error: 100 of the 1000 procedure rows.
  EXPECT_NEAR(m.rmse_m.x(), std::sqrt((900 * 0.01 * 0.01 + 100 * 0.2 * 0.2) / 1000.0), 1e-9);
  EXPECT_NEAR(m.rmse_m.y(), 0.02, 1e-9);
  EXPECT_NEAR(m.rmse_m.z(), 0.03, 1e-9);
  EXPECT_NEAR(m.measure_force_mean_n, 2.0, 1e-9);
  EXPECT_NEAR(m.measure_force_std_n, 0.1, 1e-9);
  EXPECT_NEAR(m.measure_force_p2p_n, 0.2, 1e-9);
  EXPECT_NEAR(m.targets.at(0).measure_force_truth_mean_n, 2.0, 1e-9);
  EXPECT_NEAR(m.measure_force_truth_std_n, 0.3, 1e-9);
  EXPECT_NEAR(m.contact_yz_error_m, 0.005, 1e-9);
  EXPECT_NEAR(m.good_stable_fraction, 0.9, 1e-9);
  EXPECT_NEAR(m.thickness_mm, 3.01, 1e-12);
  EXPECT_NEAR(m.thickness_truth_mm, 3.0, 1e-12);
  // Release (truth) at 6.5 s, error under 5 cm from 7.0 s on.
  EXPECT_NEAR(m.detach_reconverge_s, 0.5, 1e-9);
  EXPECT_NEAR(m.max_force_n, 2.1, 1e-9);
  EXPECT_EQ(m.outcome, "success");
  ASSERT_EQ(m.targets.size(), 1u);
  EXPECT_EQ(m.targets[0].outcome, "measured");
  EXPECT_EQ(m.targets[0].id, "duct_a");
  // The file carries the same figures.
  std::ifstream f(dir + "/metrics.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_NEAR(j.at("rmse_m").at(1).get<double>(), 0.02, 1e-9);
  EXPECT_EQ(j.at("outcome").get<std::string>(), "success");
  for (const char* k : {"contact_yz_error_m", "measure_force_mean_n", "measure_force_std_n",
                        "good_stable_fraction", "thickness_mm", "thickness_truth_mm",
                        "detach_reconverge_s", "max_force_n", "measure_force_truth_std_n"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
}

TEST(Metrics, FailureOutcomeIsTheReasonCode) {
  const std::string dir = dirFor("metrics_failure");
  const Synthetic s = makeRun();
  writeCsv(dir + "/flight.csv", FlightRecorder::flightColumns(), s.flight);
  writeEvents(dir, true);  // and no truth.csv
  const ExperimentMetrics m = computeMetrics(dir);
  ASSERT_TRUE(m.ok()) << m.status.reason();
  EXPECT_EQ(m.outcome, "contact_lost");
  EXPECT_EQ(m.targets.at(0).outcome_detail, "contact_lost: force 0.1 N");
  EXPECT_TRUE(std::isnan(m.detach_reconverge_s));  // no truth: no release time
  EXPECT_TRUE(std::isnan(m.max_force_truth_n));
}

TEST(Metrics, MissingOrBrokenFilesAreAResultNotACrash) {
  const std::string dir = dirFor("metrics_missing");
  ExperimentMetrics m = writeMetrics(dir);
  EXPECT_FALSE(m.ok());
  EXPECT_NE(m.status.reason().find("flight.csv"), std::string::npos);
  EXPECT_EQ(m.status.code(), StatusCode::IoError);
  std::ofstream(dir + "/flight.csv") << "t_s,foo\n1,2\n3";
  m = computeMetrics(dir);
  EXPECT_FALSE(m.ok());
  EXPECT_NE(m.status.reason().find("missing column"), std::string::npos);
  EXPECT_EQ(m.status.code(), StatusCode::InvalidInput);
}

}  // namespace
}  // namespace aerondt::mission
