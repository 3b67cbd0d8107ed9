// The paper's experiment (Section "Experimental Evaluation"): start 1.5 m from
// the duct face (paper: 1-2 m), inspect duct_a with 2 N contact, detach with
// the 60 deg twist; three seeds for the repeatability table. The targets of
// issue 4 are the assertions; where a bound is looser or tighter than the
// issue's figure the comment says why.
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace aerondt::test {
namespace {

class PaperExperiment : public ::testing::TestWithParam<unsigned> {};

TEST_P(PaperExperiment, MeetsThePaperTargets) {
  ScenarioOptions opt;
  opt.seed = GetParam();
  opt.name = "paper_seed" + std::to_string(opt.seed);
  const ScenarioResult r = runInspection(opt);
  for (const auto& s : r.steps) {
    std::printf("  %-15s %s %s (t=%.2f s)\n", s.element.c_str(),
                s.result.status == StepStatus::Success ? "ok" : "FAILED", s.result.reason.c_str(),
                s.t_end_s);
  }
  const auto& m = r.metrics;
  ASSERT_TRUE(m.ok) << m.reason;
  std::printf(
      "seed %u: rmse %.4f %.4f %.4f m, yz %.4f m, force %.3f +- %.3f N (p2p %.3f), good %.3f, "
      "thickness %.4f / truth %.4f mm, reconverge %.3f s, max force %.2f N (truth %.2f), "
      "cpu %.2f s for %.1f s simulated\n",
      opt.seed, m.rmse_m.x(), m.rmse_m.y(), m.rmse_m.z(), m.contact_yz_error_m,
      m.measure_force_mean_n, m.measure_force_std_n, m.measure_force_p2p_n,
      m.good_stable_fraction, m.thickness_mm, m.thickness_truth_mm, m.detach_reconverge_s,
      m.max_force_n, m.max_force_truth_n, r.cpu_s, r.sim_s);

  ASSERT_TRUE(r.allSucceeded()) << (r.failed() ? r.failed()->element + ": " + r.failed()->result.reason : "");
  EXPECT_EQ(m.outcome, "success");
  ASSERT_EQ(m.targets.size(), 1u);

  // Force during measurement: 2 +/- 0.3 N, std < 0.2 N (issue 4). The
  // observer's noise after its 31.42 rad/s low-pass is a few 0.01 N; the
  // wall turbulence of the world (0.35 N std at the wall, tau 0.15 s) is what
  // the admittance sees, so 0.2 N is the real bound, not a formality.
  EXPECT_NEAR(m.measure_force_mean_n, 2.0, 0.3);
  EXPECT_LT(m.measure_force_std_n, 0.2);
  // Tracking over the whole procedure no worse than the paper's flight 1.
  EXPECT_LE(m.rmse_m.x(), 0.031);
  EXPECT_LE(m.rmse_m.y(), 0.026);
  EXPECT_LE(m.rmse_m.z(), 0.051);
  // Probe tip vs target in the duct face plane (odometry), paper: 3-5 cm.
  EXPECT_LT(m.contact_yz_error_m, 0.03);
  // Detach: back under 5 cm tracking error within 1 s of the release (truth).
  ASSERT_TRUE(std::isfinite(m.detach_reconverge_s)) << "no magnet release seen in truth.csv";
  EXPECT_LE(m.detach_reconverge_s, 1.0);
  // Thickness: the paper's 3 +/- 0.04 mm spread.
  ASSERT_TRUE(std::isfinite(m.thickness_truth_mm));
  EXPECT_NEAR(m.thickness_mm, m.thickness_truth_mm, 0.04);
  // Good and stable for at least 90 % of the Measure state.
  EXPECT_GE(m.good_stable_fraction, 0.90);
  // The runtime's own summary agrees with the file-based metrics.
  EXPECT_TRUE(r.summary.measured);
  EXPECT_NEAR(r.summary.force_mean_n, m.measure_force_mean_n, 0.05);
  EXPECT_NEAR(r.summary.thickness_mm, m.thickness_mm, 1e-9);
  // Safety: the cage never touched the rods or the duct, the vehicle ends
  // free of the wall at the standoff.
  EXPECT_FALSE(r.cage_collision);
  EXPECT_FALSE(r.final_truth.magnet_attached);
  EXPECT_FALSE(r.final_truth.probe_in_contact);
  // Speed: the whole experiment simulates in well under a few seconds of CPU.
  EXPECT_LT(r.cpu_s, 3.0);
}

INSTANTIATE_TEST_SUITE_P(ThreeSeeds, PaperExperiment, ::testing::Values(1u, 2u, 3u));

}  // namespace
}  // namespace aerondt::test
