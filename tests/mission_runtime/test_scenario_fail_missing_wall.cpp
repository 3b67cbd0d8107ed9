// Failure path: the duct the target lies on is not there (disabled in the
// world). Move Forward travels to the goal depth, finds no force, reports
// no_contact and backs off to the standoff; Measure and Detach never run.
#include "scenario.hpp"

#include "aerondt/sim/world.hpp"

#include <gtest/gtest.h>

namespace aerondt::test {
namespace {

TEST(ScenarioMissingWall, ReportsNoContactAndBacksOff) {
  ScenarioOptions opt;
  opt.name = "fail_missing_wall";
  opt.edit_world = [](sim::World& w) { ASSERT_TRUE(w.setEnabled("duct", false)); };
  const ScenarioResult r = runInspection(opt);
  std::printf("%s", describe(r).c_str());
  const StepRecord* f = r.failed();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->element, "MoveForward");
  EXPECT_EQ(f->result.status.reason().rfind("no_contact", 0), 0u) << f->result.status.reason();
  EXPECT_EQ(r.metrics.outcome, "no_contact");
  EXPECT_TRUE(hasEvent(r, "backoff: MoveForward: no_contact"));
  // Backed off: the probe tip back at the 0.5 m standoff (tolerance: the
  // back-off's 0.1 m arrival tolerance), nothing touched.
  EXPECT_NEAR(r.final_tip_distance_m, 0.5, 0.1);
  EXPECT_LT(r.max_truth_force_n, 1e-9);
  EXPECT_FALSE(r.cage_collision);
}

}  // namespace
}  // namespace aerondt::test
