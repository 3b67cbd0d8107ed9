// Failure path: excessive force. The map is wrong by 10 cm (the target lies
// 10 cm behind the real duct face), so the brisk part of Move Forward runs
// the probe into the wall: the force along the normal exceeds max_force_n,
// the step reports force_limit and backs off with the detach twist (the
// magnet may hold), never pushing on. The vehicle has no range sensor here
// (with one, PrepareContact finds the real face and the target is corrected:
// SupervisorFault.WallFartherAndTiltedIsSensedAndMeasured), and the goal
// depth is the paper's, from the target (rebase_on_contact="false"; re-based
// on the touched face, the same wall is pressed at 2 N:
// SupervisorFault.WallNearerThanItsTargetIsPressedAtTheDesiredForce).
#include "scenario.hpp"

#include "aerondt/sim/world.hpp"

#include <gtest/gtest.h>

namespace aerondt::test {
namespace {

TEST(ScenarioExcessiveForce, ReportsForceLimitAndBacksOff) {
  ScenarioOptions opt;
  opt.name = "fail_excessive_force";
  opt.target_offset = Eigen::Vector3d(0.10, 0.0, 0.0);  // behind the face (normal -x)
  opt.edit_world = [](sim::World& w) { w.vehicle.range_zones_per_side = 0; };
  opt.step_params["MoveForward"]["max_force_n"] = 4.0;
  opt.step_params["MoveForward"]["rebase_on_contact"] = false;
  opt.step_params["Measure"]["max_force_n"] = 4.0;
  const ScenarioResult r = runInspection(opt);
  std::printf("%s", describe(r).c_str());
  const StepRecord* f = r.failed();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->result.status.reason().rfind("force_limit", 0), 0u) << f->element << ": " << f->result.status.reason();
  EXPECT_EQ(r.metrics.outcome, "force_limit");
  EXPECT_TRUE(hasEvent(r, "backoff:"));
  // Off the wall, free of the magnet, at about the standoff (from the real
  // face: the back-off is computed from the believed target, 0.1 m off).
  EXPECT_FALSE(r.final_truth.probe_in_contact);
  EXPECT_FALSE(r.final_truth.magnet_attached);
  EXPECT_GT(r.final_tip_distance_m, 0.3);
}

}  // namespace
}  // namespace aerondt::test
