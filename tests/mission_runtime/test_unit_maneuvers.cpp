// Geometry of the inspection maneuvers: facing yaw, standoff pose, probe tip,
// tangent-plane error, detach side direction.
#include "maneuvers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::mission::detail {
namespace {

TEST(Maneuvers, FacingYawPointsBodyXAgainstTheNormal) {
  EXPECT_NEAR(facingYaw({-1, 0, 0}, 9.0), 0.0, 1e-12);        // duct face: fly +x
  EXPECT_NEAR(std::abs(facingYaw({1, 0, 0}, 9.0)), M_PI, 1e-12);
  EXPECT_NEAR(facingYaw({0, -1, 0}, 9.0), M_PI / 2, 1e-12);
  // Tank point of the plant world: normal (-0.966, 0.259, 0) -> yaw -15 deg.
  EXPECT_NEAR(facingYaw({-0.965926, 0.258819, 0}, 9.0), -M_PI / 12, 1e-5);
  // Vertical normal: cannot face it, keep the fallback.
  EXPECT_DOUBLE_EQ(facingYaw({0, 0, 1}, 0.7), 0.7);
}

TEST(Maneuvers, StandoffPosePutsTheTipOnTheNormal) {
  VehicleInfo v;
  v.probe_tip_body = {0.27, 0, 0};
  Target t;
  t.position = {2.0, 0.0, 1.4};
  t.normal = {-1, 0, 0};
  const Pose p = standoffPose(t, 0.5, v, 0.0);
  EXPECT_NEAR(p.yaw_rad(), 0.0, 1e-12);
  const Eigen::Vector3d tip = tipFromPose(p, v);
  EXPECT_NEAR((tip - Eigen::Vector3d(1.5, 0, 1.4)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.position.x(), 1.23, 1e-12);
  EXPECT_NEAR(tipDistance(t, tip), 0.5, 1e-12);
  EXPECT_NEAR(tangentError(t, tip), 0.0, 1e-12);
}

TEST(Maneuvers, TangentErrorIgnoresTheNormalComponent) {
  Target t;
  t.position = {2.0, 0.0, 1.4};
  t.normal = {-1, 0, 0};
  EXPECT_NEAR(tangentError(t, {1.9, 0.03, 1.44}), 0.05, 1e-12);
  EXPECT_NEAR(tipDistance(t, {1.9, 0.03, 1.44}), 0.1, 1e-12);
}

TEST(Maneuvers, SideDirectionIsHorizontalAndLeftWhenFacing) {
  const Eigen::Vector3d s = sideDirection({-1, 0, 0});  // facing +x: left is +y
  EXPECT_NEAR((s - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
  const Eigen::Vector3d s2 = sideDirection({-0.965926, 0.258819, 0});
  EXPECT_NEAR(s2.z(), 0.0, 1e-12);
  EXPECT_NEAR(s2.norm(), 1.0, 1e-12);
  EXPECT_NEAR(s2.dot(Eigen::Vector3d(-0.965926, 0.258819, 0)), 0.0, 1e-6);
}

}  // namespace
}  // namespace aerondt::mission::detail
