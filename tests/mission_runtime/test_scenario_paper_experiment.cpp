// The paper's experiment (Section "Experimental Evaluation"): start 1.5 m from
// the duct face (paper: 1-2 m), inspect duct_a with 2 N contact, detach with
// the 60 deg twist; three seeds for the repeatability table.
//
// Every target of issue 4 is asserted, at the bounds: RMSE, yz
// error, force 2 +/- 0.3 N with std < 0.2 N, thickness, good-and-stable
// share, detach re-convergence <= 1 s (the twist about the probe tip pries
// the hood off with ~1-2 N of pull), no cage contact, a gentle release.
// Measured 2026-12-13, seeds 1-3: force std 0.13-0.17 N (true contact
// 0.33-0.46 N). The std is that of the observer's estimate, which carries the
// world's wall turbulence (0.35 N std, tau 0.15 s, inside the observer's
// 31.42 rad/s band) on top of the contact force; the pivot compensation
// (test_scenario_pivot_compensation.cpp: without it 0.27 N on seed 1) keeps
// the turbulence from rocking the tip-pinned vehicle.
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace aerondt::test {
namespace {

struct Flight {
  ScenarioResult r;
  const mission::ExperimentMetrics& m() const { return r.metrics; }
};

/// `prefix` names the output folder: tests that may run in parallel (ctest
/// -j) must not share one.
Flight fly(unsigned seed, const std::string& prefix = "paper_seed") {
  ScenarioOptions opt;
  opt.seed = seed;
  opt.name = prefix + std::to_string(seed);
  Flight run{runInspection(opt)};
  const auto& m = run.r.metrics;
  std::printf("%s", describe(run.r).c_str());
  std::printf(
      "seed %u: rmse %.4f %.4f %.4f m, yz %.4f m, force %.3f +- %.3f N (p2p %.3f, true contact "
      "std %.3f), good %.3f, "
      "thickness %.4f / truth %.4f mm, reconverge %.3f s, max force %.2f N (truth %.2f), "
      "cpu %.2f s for %.1f s simulated\n",
      seed, m.rmse_m.x(), m.rmse_m.y(), m.rmse_m.z(), m.contact_yz_error_m,
      m.measure_force_mean_n, m.measure_force_std_n, m.measure_force_p2p_n,
      m.measure_force_truth_std_n, m.good_stable_fraction, m.thickness_mm, m.thickness_truth_mm, m.detach_reconverge_s,
      m.max_force_n, run.r.max_truth_force_n, run.r.cpu_s, run.r.sim_s);
  return run;
}

/// Targets met today, at the bounds, plus safety and speed.
void expectMetTargets(const Flight& run) {
  const ScenarioResult& r = run.r;
  const auto& m = run.m();
  ASSERT_TRUE(m.ok()) << m.status.reason();
  ASSERT_TRUE(r.allSucceeded()) << (r.failed() ? r.failed()->element + ": " + r.failed()->result.status.reason() : "");
  EXPECT_EQ(m.outcome, "success");
  ASSERT_EQ(m.targets.size(), 1u);
  // Tracking over the whole procedure no worse than the paper's flight 1.
  EXPECT_LE(m.rmse_m.x(), 0.031);
  EXPECT_LE(m.rmse_m.y(), 0.026);
  EXPECT_LE(m.rmse_m.z(), 0.051);
  // Force during measurement: 2 +/- 0.3 N (issue 4). The mean over the
  // ~4 s window of an estimate with 0.15 N std and ~0.15 s correlation has a
  // standard error of ~0.03 N, so 0.3 N is a real bound.
  EXPECT_NEAR(m.measure_force_mean_n, 2.0, 0.3);
  // Probe tip vs target in the duct face plane (odometry), paper: 3-5 cm.
  EXPECT_LT(m.contact_yz_error_m, 0.03);
  // Thickness: the paper's 3 +/- 0.04 mm spread.
  ASSERT_TRUE(std::isfinite(m.thickness_truth_mm));
  EXPECT_NEAR(m.thickness_mm, m.thickness_truth_mm, 0.04);
  // Good and stable for at least 90 % of the Measure state.
  EXPECT_GE(m.good_stable_fraction, 0.90);
  // Detach: back under 5 cm tracking error within 1 s of the release (truth).
  // The twist about the probe tip pries the hood off with ~1-2 N of pull,
  // so little is released into the vehicle; 1 s is the bound.
  ASSERT_TRUE(std::isfinite(m.detach_reconverge_s)) << "no magnet release seen in truth.csv";
  EXPECT_LE(m.detach_reconverge_s, 1.0);
  EXPECT_FALSE(hasEvent(r, "no magnetic hold")) << "the duct is steel: the hood held";
  // The 60 deg asked for is capped by the geometry: the cage (0.20 m + 0.03 m
  // clearance) on a tip 0.27 m out allows acos(0.23 / 0.27) = 31.6 deg; the
  // hood pries off after ~10-20 deg and the return is re-planned at the
  // release, so what metrics.json records as flown lies between (2026-12-17:
  // 12.7-19.3 deg on seeds 1-3; a little overshoot of the yaw loop allowed).
  EXPECT_GT(m.detach_twist_deg, 5.0);
  EXPECT_LT(m.detach_twist_deg, 31.6 + 3.0);
  // The runtime's own summary agrees with the file-based metrics (the
  // summary samples at 50 Hz, the file at 200 Hz: a few 0.01 N apart).
  EXPECT_TRUE(r.summary.measured);
  EXPECT_NEAR(r.summary.force_mean_n, m.measure_force_mean_n, 0.05);
  EXPECT_NEAR(r.summary.thickness_mm, m.thickness_mm, 1e-9);
  // Safety: the cage never touched the rods or the duct, the vehicle ends
  // free of the wall at the standoff.
  EXPECT_FALSE(r.cage_collision);
  EXPECT_FALSE(r.final_truth.magnet_attached);
  EXPECT_FALSE(r.final_truth.probe_in_contact);
  EXPECT_NEAR(r.final_tip_distance_m, 0.5, 0.1);
  // Speed: the whole experiment simulates in well under a few seconds of CPU.
  EXPECT_LT(r.cpu_s, 3.0);
}

class PaperExperiment : public ::testing::TestWithParam<unsigned> {};

TEST_P(PaperExperiment, MeetsThePaperTargets) {
  const Flight run = fly(GetParam());
  expectMetTargets(run);
  const auto& m = run.m();
  // Force during measurement: std < 0.2 N (issue 4). The observer's own
  // noise after its 31.42 rad/s low-pass is a few 0.01 N (0.04-0.06 N in calm
  // air); the world's wall turbulence, filtered by the observer, alone has
  // ~0.21 N std if the vehicle held still, so 0.2 N is a real bound.
  EXPECT_LT(m.measure_force_std_n, 0.2);
  // No impact: the largest true contact force of the flight (touch-down
  // spikes of the mount damper included, 4.5-9 N on seeds 1-3) stays below
  // what an 11 N straight pull-off of the hood alone would be.
  EXPECT_LT(run.r.max_truth_force_n, 10.0);
}

INSTANTIATE_TEST_SUITE_P(ThreeSeeds, PaperExperiment, ::testing::Values(1u, 2u, 3u));

TEST(PaperExperimentSpread, TwelveSeedsSucceedAndTheForceStdIsTypicallyUnderTarget) {
  // The repeatability beyond the paper's three flights: seeds 1-12 all
  // measure, at 2 +/- 0.3 N; the force std's median is under the 0.2 N
  // target and no seed rings beyond 0.35 N (a touch-down bounce that lands
  // the probe a few cm aside costs ~0.05-0.15 N on one of them: the tail of
  // the nominal distribution is at 0.27-0.31 N, 20 runs of
  // missions/campaigns/nominal.xml and seeds 1-12 here).
  std::vector<double> stds;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Flight run = fly(seed, "paper_spread_seed");
    const auto& m = run.m();
    ASSERT_TRUE(run.r.allSucceeded()) << "seed " << seed;
    EXPECT_NEAR(m.measure_force_mean_n, 2.0, 0.3) << "seed " << seed;
    EXPECT_LT(m.measure_force_std_n, 0.35) << "seed " << seed;
    EXPECT_NEAR(m.thickness_mm, m.thickness_truth_mm, 0.04) << "seed " << seed;
    EXPECT_FALSE(run.r.cage_collision) << "seed " << seed;
    stds.push_back(m.measure_force_std_n);
  }
  std::sort(stds.begin(), stds.end());
  const double median = 0.5 * (stds[5] + stds[6]);
  std::printf("force std over seeds 1-12: median %.3f N, max %.3f N\n", median, stds.back());
  EXPECT_LT(median, 0.2);
}

}  // namespace
}  // namespace aerondt::test
