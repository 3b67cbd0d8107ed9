// Non-ferromagnetic surface (the duct made of a non-magnetic material, like
// the plant world's stainless pipes): the hood cannot hold, so contact rests
// on the admittance push alone. The inspection still measures (2 N with
// couplant couples fully in the simulator) and Detach reports that the probe
// came free without any pull, i.e. there was no magnetic hold; the magnet
// never attached in the ground truth.
#include "scenario.hpp"

#include "aerondt/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::test {
namespace {

TEST(ScenarioNonFerromagnetic, MeasuresAndReportsNoMagneticHold) {
  ScenarioOptions opt;
  opt.name = "non_ferromagnetic";
  opt.edit_world = [](sim::World& w) {
    const int i = w.indexOf("duct");
    ASSERT_GE(i, 0);
    w.primitives[static_cast<std::size_t>(i)].material.ferromagnetic = false;
  };
  const ScenarioResult r = runInspection(opt);
  std::printf("%s", describe(r).c_str());
  ASSERT_TRUE(r.allSucceeded()) << describe(r);
  EXPECT_TRUE(hasEvent(r, "no magnetic hold"));
  const auto& m = r.metrics;
  // Force regulation without the magnet: 2 +/- 0.3 N; the std bound is
  // looser than the paper test's 0.2 N: friction alone (0.35 x 2 N) pins the
  // tip less firmly than the hood, so the pivot compensation (which assumes a
  // pinned tip) steadies it less and the tip can slip under a gust
  // (0.18 N here, 0.12-0.23 N over seeds 1-6; 0.29-0.42 N without it).
  EXPECT_NEAR(m.measure_force_mean_n, 2.0, 0.3);
  EXPECT_LT(m.measure_force_std_n, 0.25);
  EXPECT_NEAR(m.thickness_mm, m.thickness_truth_mm, 0.04);
  // Nothing to tear off: re-convergence is immediate, forces stay small.
  EXPECT_LE(m.detach_reconverge_s, 1.0);
  EXPECT_LT(r.max_truth_force_n, 8.0);
  EXPECT_FALSE(r.cage_collision);
  EXPECT_FALSE(r.final_truth.magnet_attached);
}

}  // namespace
}  // namespace aerondt::test
