// Magnetic hood: attraction and attachment, straight pull vs pull + twist.
#include "sim_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::sim {
namespace {

struct Attached {
  Simulator sim;
  test::PositionHold hold;
  Attached() : sim(world(), options()) {
    hold.target = Eigen::Vector3d(1.72, 0, 1.5);
    hold.freeAxis(0);
    hold.force_ff_n = Eigen::Vector3d(1.0, 0, 0);  // gentle push to touch
    test::fly(sim, hold, 3.0);
  }
  static World world() {
    World w = test::wallWorld(true);
    w.vehicle.fc_thrust_model_error = 0.0;
    return w;
  }
  static SimOptions options() {
    SimOptions o;
    o.start_position = Eigen::Vector3d(1.72, 0, 1.5);  // tip 1 cm from the wall
    return o;
  }
  /// Pulls back, ramping to `force_n` over 1 s (as the admittance filter's
  /// reference moves away), for duration_s, optionally yawing; while yawing
  /// the vehicle is free sideways (it pivots about the pinned probe).
  bool pullAndStillAttached(double force_n, double yaw_rate, double duration_s) {
    const double f0 = hold.force_ff_n.x();
    const double t0 = sim.time();
    const double t_end = t0 + duration_s;
    if (yaw_rate != 0.0) {
      hold.freeAxis(1);
      hold.kd.y() = 0.5;
    }
    while (sim.time() < t_end) {
      const double ramp = std::min(1.0, (sim.time() - t0) / 1.0);
      hold.force_ff_n.x() = f0 + (-force_n - f0) * ramp;
      hold.yaw_rate = yaw_rate;
      if (max_twist > 60.0 * M_PI / 180.0) hold.yaw_rate = 0.0;  // the paper's 60 deg
      test::fly(sim, hold, 0.005);
      max_twist = std::max(max_twist, std::abs(sim.contact().twist_rad));
      if (!sim.contact().magnet_attached) return false;
    }
    return true;
  }
  double max_twist = 0;
};

TEST(Magnet, AttractsAndAttachesOnFerromagneticWall) {
  Attached a;
  EXPECT_TRUE(a.sim.groundTruth().magnet_attached);
  EXPECT_TRUE(a.sim.groundTruth().probe_in_contact);
}

TEST(Magnet, DoesNotAttachToStainless) {
  World w = test::wallWorld(false);
  SimOptions o;
  o.start_position = Eigen::Vector3d(1.72, 0, 1.5);
  Simulator sim(std::move(w), o);
  test::PositionHold hold;
  hold.target = Eigen::Vector3d(1.72, 0, 1.5);
  hold.freeAxis(0);
  hold.force_ff_n = Eigen::Vector3d(1.0, 0, 0);
  test::fly(sim, hold, 3.0);
  EXPECT_TRUE(sim.groundTruth().probe_in_contact);
  EXPECT_FALSE(sim.groundTruth().magnet_attached);
}

TEST(Magnet, StraightPullBelowReleaseForceHolds) {
  Attached a;
  ASSERT_TRUE(a.sim.contact().magnet_attached);
  // Defaults: 11 N straight. 8 N (within the controller's ~15 N) holds.
  EXPECT_TRUE(a.pullAndStillAttached(8.0, 0.0, 3.0));
  EXPECT_TRUE(a.pullAndStillAttached(5.0, 0.0, 2.0));
}

TEST(Magnet, StraightPullAboveReleaseForceDetaches) {
  Attached a;
  ASSERT_TRUE(a.sim.contact().magnet_attached);
  // Commanded beyond the tilt limit (m g tan 35 deg = 15.8 N available).
  EXPECT_FALSE(a.pullAndStillAttached(18.0, 0.0, 3.0));
}

TEST(Magnet, PullWithYawTwistDetachesAtSmallerForce) {
  Attached a;
  ASSERT_TRUE(a.sim.contact().magnet_attached);
  // 5 N straight holds (shown above); with a yaw it lets go long before the
  // paper's 60 deg: peel / F_release(twist) + M_pry / M_release reaches 1
  // at 5/10.x + 1.3 twist / 0.22, i.e. near 5 deg.
  EXPECT_FALSE(a.pullAndStillAttached(5.0, 1.0, 3.0));
  EXPECT_GT(a.max_twist, 2.0 * M_PI / 180.0) << "released by the twist, not by the pull";
  EXPECT_LT(a.max_twist, 15.0 * M_PI / 180.0);
}

TEST(Magnet, TwistAloneWithoutPullPriesTheHoodOff) {
  Attached a;
  ASSERT_TRUE(a.sim.contact().magnet_attached);
  // No pull: only the prying moment k_pry twist (+ damping) releases it, at
  // M_release / k_pry = 0.22 / 1.3 = 0.17 rad (the vehicle pivots about the
  // probe, so the tip is not dragged; the anchor's share widens the band).
  EXPECT_FALSE(a.pullAndStillAttached(0.0, 0.3, 4.0));
  EXPECT_GT(a.max_twist, 0.10);
  EXPECT_LT(a.max_twist, 0.25);
  EXPECT_FALSE(a.sim.contact().magnet_attached);
}

TEST(Magnet, ReleasedHoodDoesNotReattachUntilTheProbeLeaves) {
  Attached a;
  ASSERT_TRUE(a.sim.contact().magnet_attached);
  ASSERT_FALSE(a.pullAndStillAttached(0.0, 0.3, 4.0));
  // Pried off, still touching (the hold keeps pushing gently): stays free.
  a.hold.yaw_rate = 0.0;
  a.hold.force_ff_n.x() = 0.5;
  test::fly(a.sim, a.hold, 1.0);
  EXPECT_FALSE(a.sim.contact().magnet_attached);
}

}  // namespace
}  // namespace aerondt::sim
