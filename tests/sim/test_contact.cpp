// Static contact against the spring model, friction cone, cage contact.
#include "sim_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::sim {
namespace {

World nonMagneticWall() {
  World w = test::wallWorld(false);
  w.vehicle.fc_thrust_model_error = 0.0;  // the test controller applies exact forces
  return w;
}

// Pushes the probe into the wall at x = 2 with a feed-forward force along +x.
struct Push {
  Simulator sim;
  test::PositionHold hold;
  explicit Push(World w, double force_n) : sim(std::move(w), options()) {
    hold.target = Eigen::Vector3d(1.70, 0, 1.5);
    hold.freeAxis(0);
    hold.force_ff_n = Eigen::Vector3d(force_n, 0, 0);
  }
  static SimOptions options() {
    SimOptions o;
    o.start_position = Eigen::Vector3d(1.70, 0, 1.5);  // tip 3 cm from the wall
    return o;
  }
};

TEST(Contact, StaticDeflectionIsForceOverStiffness) {
  for (double f : {1.0, 2.0, 4.0}) {
    Push p(nonMagneticWall(), f);
    test::fly(p.sim, p.hold, 6.0);
    double s = 0, thrust_x = 0;
    const int n = 200;
    const VehicleParams& vp = p.sim.params();
    for (int k = 0; k < n; ++k) {
      test::fly(p.sim, p.hold, 0.005);
      s += p.sim.contact().compression_m / n;
      // At rest the only other horizontal force on the body is the thrust:
      // the mount must carry exactly its x component.
      double thrust = 0;
      for (double w : p.sim.dynamics().rotorSpeeds()) thrust += vp.thrust_coefficient * w * w;
      thrust_x += thrust * (p.sim.dynamics().state().q * Eigen::Vector3d::UnitZ()).x() / n;
    }
    ASSERT_TRUE(p.sim.contact().probe_contact);
    // The commanded push is only approximately applied (the inner loop's
    // attitude error under the contact moment, ~20 %).
    EXPECT_NEAR(thrust_x, f, 0.25 * f) << "push " << f;
    // Spring model: s = F / k. 2 % covers the residual motion and the
    // thrust averaging over the motor lag.
    const double k = vp.probe_stiffness_npm;
    EXPECT_NEAR(s, thrust_x / k, 0.02 * thrust_x / k) << "push " << f;
    EXPECT_FALSE(p.sim.groundTruth().cage_collision);
  }
}

TEST(Contact, HardStopBeyondStroke) {
  // 10 N exceeds k * stroke = 7.5 N: compression stays just past the stroke.
  Push p(nonMagneticWall(), 10.0);
  test::fly(p.sim, p.hold, 6.0);
  const double stroke = p.sim.params().probe_stroke_m;
  EXPECT_GT(p.sim.contact().compression_m, stroke);
  EXPECT_LT(p.sim.contact().compression_m, stroke + 0.002);
}

TEST(Contact, FrictionConeStickThenSlip) {
  // Prescribed kinematics: the tip pressed 8 mm into the wall (F_n = k * s),
  // then the body dragged sideways quasi-statically.
  const World w = nonMagneticWall();
  const VehicleParams& vp = w.vehicle;
  ContactModel cm(vp);
  BodyState x;
  const double s = 0.008;
  x.p = Eigen::Vector3d(2.0 - vp.probe_tip_x_m + s, 0, 1.5);
  const double fn = vp.probe_stiffness_npm * s;
  const double mu = 0.4, kt = vp.probe_tangential_stiffness_npm;
  cm.compute(w, x, 0.001);
  ASSERT_TRUE(cm.state().probe_contact);
  EXPECT_NEAR(cm.state().mount_force_n, fn, 1e-9);
  bool slipped = false;
  for (int i = 1; i <= 200; ++i) {
    x.p.y() = 1e-5 * i;  // 0.01 mm per step, v = 1 cm/s (damping share 2e-4 N)
    x.v = Eigen::Vector3d(0, 0.01, 0);
    cm.compute(w, x, 0.001);
    const double ft = cm.state().tangential_force_n;
    EXPECT_LE(ft, mu * fn + 1e-9) << "outside the friction cone at step " << i;
    const double stick = kt * (x.p.y() + 0.02 * 0.01);
    if (stick < 0.98 * mu * fn) {
      EXPECT_NEAR(ft, stick, 1e-6) << "sticking: anchor spring";
    } else if (stick > 1.02 * mu * fn) {
      EXPECT_NEAR(ft, mu * fn, 1e-9) << "slipping: on the cone";
      slipped = true;
    }
  }
  EXPECT_TRUE(slipped);
}

TEST(Contact, FlightNeverLeavesTheFrictionCone) {
  Push p(nonMagneticWall(), 3.0);
  test::fly(p.sim, p.hold, 4.0);
  p.hold.freeAxis(1);
  p.hold.force_ff_n.y() = 1.5;  // more than mu * F_n = 1.2 N
  double max_ratio = 0;
  for (int k = 0; k < 400; ++k) {
    test::fly(p.sim, p.hold, 0.005);
    const auto& c = p.sim.contact();
    if (c.probe_contact && c.mount_force_n > 0.5) {
      max_ratio = std::max(max_ratio, c.tangential_force_n / c.mount_force_n);
    }
  }
  EXPECT_LE(max_ratio, 0.4 + 1e-9);
  EXPECT_GT(max_ratio, 0.3);  // the load did reach the cone
}

TEST(Contact, CageHitsObstacleAndIsPushedOut) {
  SimOptions o;
  o.start_position = Eigen::Vector3d(0, 0, 1.5);
  Simulator sim(test::wallWorld(false), o);
  sim.teleport(Eigen::Vector3d(0, 0, 0.15), 0.0);  // cage 5 cm into the floor
  sim.step();
  const GroundTruth g = sim.groundTruth();
  EXPECT_TRUE(g.cage_collision);
  // Normal force ~ k_series * penetration (velocity zero).
  const double k = 8000.0 * 20000.0 / (8000.0 + 20000.0);  // cage in series with the floor's default
  EXPECT_NEAR(g.contact_force_world_n.z(), k * 0.05, 0.02 * k * 0.05);
}

TEST(Contact, VanishingWallReleasesTheProbe) {
  World w = nonMagneticWall();
  w.primitives[static_cast<std::size_t>(w.indexOf("wall"))].vanish_after_contact_s = 1.0;
  Push p(std::move(w), 2.0);
  test::fly(p.sim, p.hold, 2.0);
  ASSERT_TRUE(p.sim.contact().probe_contact || !p.sim.world().primitives[1].enabled);
  test::fly(p.sim, p.hold, 2.0);
  EXPECT_FALSE(p.sim.world().primitives[static_cast<std::size_t>(p.sim.world().indexOf("wall"))].enabled);
  EXPECT_FALSE(p.sim.groundTruth().probe_in_contact);
}

}  // namespace
}  // namespace aerondt::sim
