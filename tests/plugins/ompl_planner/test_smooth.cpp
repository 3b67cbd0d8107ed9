// Minimum-snap smoothing with corner repair: a polyline turning around a
// pillar's corner with 5 cm to spare is cut by the first polynomial (free
// velocity at the corner); added waypoints pull it back until every sample
// interval is free. An impossible radius fails with a reason.
#include "aerondt/map/collision_checker.hpp"

#include "../../planning/test_maps.hpp"
#include "smooth.hpp"

#include <gtest/gtest.h>

namespace aerondt::ompl_planner {
namespace {

std::shared_ptr<octomap::OcTree> pillarRoom() {
  // 5 x 5 x 2.5 m, pillar x, y in [1, 3], floor and ceiling 0.1 m.
  return test::buildMap(
      Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, 5, 2.5)), 0.1,
      [](const Eigen::Vector3d& p) {
        if (p.z() < 0.1 || p.z() > 2.4) return test::Cell::Occupied;
        if (test::inBox(p, {1, 1, 0}, {3, 3, 2.5})) return test::Cell::Occupied;
        return test::Cell::Free;
      });
}

TEST(Smooth, CornerCutIsRepairedWithAddedWaypoints) {
  const CollisionChecker cc(pillarRoom());
  // 0.5 m from the pillar's faces, turning at its corner.
  const std::vector<Eigen::Vector3d> path = {
      {0.5, 0.5, 1.2}, {3.5, 0.5, 1.2}, {3.5, 3.5, 1.2}, {0.5, 3.5, 1.2}};
  SmoothOptions o;
  o.radius_m = 0.47;
  o.max_iterations = 12;
  const SmoothResult r = smoothTrajectory(cc, path, 0.0, 1.0, o, Deadline::in(10.0));
  ASSERT_TRUE(r.ok) << r.reason;
  // The first polynomial cut a corner (waypoints were added) ...
  EXPECT_GE(r.iterations, 1);
  EXPECT_GT(r.waypoints.size(), path.size());
  // ... and the final one is clear everywhere, ends where the path ends.
  EXPECT_EQ(firstBlockedSample(cc, r.trajectory, o.radius_m), -1);
  EXPECT_LT((r.trajectory.samples.back().position - path.back()).norm(), 1e-3);
  EXPECT_NEAR(r.trajectory.samples.back().yaw_rad, 1.0, 1e-3);
}

TEST(Smooth, ImpossibleClearanceFailsWithReason) {
  const CollisionChecker cc(pillarRoom());
  const std::vector<Eigen::Vector3d> path = {{0.5, 0.5, 1.2}, {3.5, 0.5, 1.2}, {3.5, 3.5, 1.2}};
  SmoothOptions o;
  o.radius_m = 0.6;  // more than the path's 0.5 m: nothing can fix that
  o.max_iterations = 3;
  const SmoothResult r = smoothTrajectory(cc, path, 0.0, 0.0, o, Deadline::in(10.0));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("regenerations"), std::string::npos) << r.reason;
  EXPECT_FALSE(smoothTrajectory(cc, {path[0]}, 0, 0, o, Deadline::in(1.0)).ok);
}

}  // namespace
}  // namespace aerondt::ompl_planner
