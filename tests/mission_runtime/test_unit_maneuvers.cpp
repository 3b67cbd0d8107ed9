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

TEST(Maneuvers, SeatOnAHorizontalPipeMeetsThePressingPitch) {
  Target t;
  t.position = {3.9, 1.0, 1.2};  // crest of the plant's 200 mm rack pipe
  t.normal = {-1, 0, 0};
  t.surface = SurfaceType::Cylinder;
  t.radius_m = 0.1;
  t.axis = {0, 1, 0};
  const double pitch = 0.09;
  const Target s = seatedTarget(t, pitch);
  // The normal turns up by the pitch; the point moves up the pipe with it.
  EXPECT_NEAR((s.normal - Eigen::Vector3d(-std::cos(pitch), 0, std::sin(pitch))).norm(), 0, 1e-12);
  const Eigen::Vector3d centre(4.0, 1.0, 1.2);
  EXPECT_NEAR((s.position - (centre + 0.1 * s.normal)).norm(), 0, 1e-12);
  EXPECT_NEAR(s.position.z() - 1.2, 0.1 * std::sin(pitch), 1e-12);  // ~9 mm for 2 N
  // A nose-down probe axis (cos p, 0, -sin p) meets that normal square.
  EXPECT_NEAR(-s.normal.dot(Eigen::Vector3d(std::cos(pitch), 0, -std::sin(pitch))), 1.0, 1e-12);
  // A vertical cylinder (the tank, a column) is straight along the pitch:
  // unchanged; so is a plane.
  Target tank = t;
  tank.axis = {0, 0, 1};
  tank.radius_m = 4.0;
  const Target st = seatedTarget(tank, pitch);
  EXPECT_NEAR((st.position - tank.position).norm(), 0, 1e-12);
  EXPECT_NEAR((st.normal - tank.normal).norm(), 0, 1e-12);
  Target plane = t;
  plane.surface = SurfaceType::Plane;
  EXPECT_EQ(seatedTarget(plane, pitch).position, plane.position);
  // 2 N on 2.3 kg: atan(2 / 22.56).
  VehicleInfo v;
  v.mass_kg = 2.3;
  EXPECT_NEAR(pressPitchRad(2.0, v), std::atan(2.0 / (2.3 * kGravity)), 1e-12);
  EXPECT_EQ(pressPitchRad(0.0, v), 0.0);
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
