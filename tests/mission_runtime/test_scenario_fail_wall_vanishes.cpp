// Failure path: the wall moves away mid-contact (the duct primitive's
// vanish_after_contact_s). The probe loses the surface and moves in beyond
// the contact point with no force: contact_lost, straight back-off to the
// standoff, no measurement recorded.
#include "scenario.hpp"

#include "aerondt/sim/world.hpp"

#include <gtest/gtest.h>

namespace aerondt::test {
namespace {

TEST(ScenarioWallVanishes, ReportsContactLostAndBacksOff) {
  ScenarioOptions opt;
  opt.name = "fail_wall_vanishes";
  opt.edit_world = [](sim::World& w) {
    const int i = w.indexOf("duct");
    ASSERT_GE(i, 0);
    // First touch is ~1.5 s into the slow move; the wall goes 3 s later,
    // while the controller is settling on the contact force.
    w.primitives[static_cast<std::size_t>(i)].vanish_after_contact_s = 3.0;
  };
  const ScenarioResult r = runInspection(opt);
  std::printf("%s", describe(r).c_str());
  const StepRecord* f = r.failed();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->result.status.reason().rfind("contact_lost", 0), 0u) << f->element << ": " << f->result.status.reason();
  EXPECT_EQ(r.metrics.outcome, "contact_lost");
  EXPECT_TRUE(hasEvent(r, "contact: contact at"));
  EXPECT_TRUE(hasEvent(r, "backoff:"));
  EXPECT_FALSE(r.summary.measured);
  // Back at the standoff from where the surface was, not drifting on into
  // the void; the cage never hit anything.
  EXPECT_NEAR(r.final_tip_distance_m, 0.5, 0.1);
  EXPECT_FALSE(r.final_truth.probe_in_contact);
  EXPECT_FALSE(r.cage_collision);
}

}  // namespace
}  // namespace aerondt::test
