// Core value types: Pose yaw round trip, SampledTrajectory interpolation.
#include "aerondt/core/types.hpp"
#include "aerondt/trajectory/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt {
namespace {

TEST(Pose, YawRoundTripsOverTheFullCircle) {
  for (double yaw = -3.1; yaw <= 3.1; yaw += 0.1) {
    const Pose p = Pose::fromYaw(Eigen::Vector3d(1, 2, 3), yaw);
    EXPECT_NEAR(p.yaw_rad(), yaw, 1e-12) << "yaw " << yaw;
    EXPECT_EQ(p.position, Eigen::Vector3d(1, 2, 3));
  }
}

TEST(Pose, YawIgnoresRollAndPitchOfAZyxRotation) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): the yaw extracted is the Z-Y-X yaw.
  const double yaw = 0.7;
  Pose p;
  p.orientation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(p.yaw_rad(), yaw, 1e-12);
}

TEST(Pose, TransformAppliesRotationThenTranslation) {
  const Pose p = Pose::fromYaw(Eigen::Vector3d(1, 0, 0), M_PI / 2);
  const Eigen::Vector3d w = p.transform(Eigen::Vector3d(1, 0, 0));  // body front
  EXPECT_NEAR((w - Eigen::Vector3d(1, 1, 0)).norm(), 0.0, 1e-12);
}

SampledTrajectory line() {
  SampledTrajectory t;
  t.dt_s = 0.5;
  for (int k = 0; k < 3; ++k) {
    ReferenceState s;
    s.position = Eigen::Vector3d(k, 2.0 * k, 0);
    s.velocity = Eigen::Vector3d(2.0 * k, 0, 0);
    s.yaw_rad = 0.1 * k;
    t.samples.push_back(s);
  }
  return t;
}

TEST(SampledTrajectory, InterpolatesLinearlyBetweenSamples) {
  const SampledTrajectory t = line();
  EXPECT_DOUBLE_EQ(t.duration_s(), 1.0);
  const ReferenceState r = t.at(0.25);  // halfway between samples 0 and 1
  EXPECT_NEAR((r.position - Eigen::Vector3d(0.5, 1.0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.velocity.x(), 1.0, 1e-12);
  EXPECT_NEAR(r.yaw_rad, 0.05, 1e-12);
}

TEST(SampledTrajectory, HoldsEndStatesOutsideTheRange) {
  const SampledTrajectory t = line();
  EXPECT_EQ(t.at(-1.0).position, t.samples.front().position);
  EXPECT_EQ(t.at(5.0).position, t.samples.back().position);
  EXPECT_EQ(t.at(1.0).position, t.samples.back().position);
  EXPECT_TRUE(SampledTrajectory{}.empty());
  EXPECT_EQ(SampledTrajectory{}.at(0.3).position, Eigen::Vector3d::Zero());
}

TEST(SampledTrajectory, YawInterpolatesTheShortWayAcrossPi) {
  SampledTrajectory t;
  t.dt_s = 1.0;
  ReferenceState a, b;
  a.yaw_rad = M_PI - 0.1;
  b.yaw_rad = -M_PI + 0.1;  // 0.2 rad further counter-clockwise, not 2pi - 0.2 back
  t.samples = {a, b};
  EXPECT_NEAR(std::abs(t.at(0.5).yaw_rad), M_PI, 1e-12);
  EXPECT_NEAR(t.at(0.25).yaw_rad, M_PI - 0.05, 1e-12);
  EXPECT_NEAR(t.at(0.75).yaw_rad, -M_PI + 0.05, 1e-12);
}

}  // namespace
}  // namespace aerondt
