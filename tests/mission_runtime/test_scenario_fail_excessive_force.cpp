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
  // The brisk move into the face tilts the vehicle 13 deg at 4.8 N, before
  // the force reaches max_force_n: the supervisor's runaway detector unloads
  // the probe and backs off straight (the mission ends there, exit 3); the
  // force limit would back off with the twist. Either way, never pushing on.
  const std::string why = f->result.status.reason();
  const bool runaway = why.find("contact_runaway") != std::string::npos;
  EXPECT_TRUE(why.rfind("force_limit", 0) == 0 || runaway) << f->element << ": " << why;
  EXPECT_TRUE(r.metrics.outcome == "force_limit" || (runaway && r.metrics.outcome == "supervisor"))
      << r.metrics.outcome;
  EXPECT_TRUE(hasEvent(r, runaway ? "supervisor:" : "backoff:"));
  // Off the wall, free of the magnet. After the force limit: at about the
  // standoff (from the real face: the back-off is computed from the believed
  // target, 0.1 m off); after the unload: where it held, 0.25 m out along
  // the normal from where the body was, the tip some 0.15 m off the face.
  EXPECT_FALSE(r.final_truth.probe_in_contact);
  EXPECT_FALSE(r.final_truth.magnet_attached);
  EXPECT_GT(r.final_tip_distance_m, runaway ? 0.12 : 0.3);
}

}  // namespace
}  // namespace aerondt::test
