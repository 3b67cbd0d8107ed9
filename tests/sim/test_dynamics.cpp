// Hover equilibrium and the thrust model against theory.
#include "sim_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::sim {
namespace {

// Mean rotor speed over `duration_s` of held hover at the start point.
double hoverRotorSpeed(double added_mass, double* z_err) {
  SimOptions o;
  o.start_position = Eigen::Vector3d(0, 0, 1.5);
  o.added_mass_kg = added_mass;
  Simulator sim(test::wallWorld(), o);
  test::PositionHold hold;
  hold.target = Eigen::Vector3d(0, 0, 1.5);
  test::fly(sim, hold, 6.0);  // settle (integral removes the c_f / mass mismatch)
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 400; ++k) {
    test::fly(sim, hold, 0.01);
    for (double w : sim.dynamics().rotorSpeeds()) sum += w;
    n += 4;
  }
  *z_err = std::abs(sim.groundTruth().pose.position.z() - 1.5);
  return sum / n;
}

TEST(Dynamics, HoverRotorSpeedMatchesThrustModel) {
  const VehicleParams p;
  for (double added : {0.0, 0.2, 0.4}) {
    double z_err = 0;
    const double w = hoverRotorSpeed(added, &z_err);
    const double theory = std::sqrt((p.mass_kg + added) * kGravity / (4.0 * p.thrust_coefficient));
    // Tolerance: hover thrust equals weight up to the drag of the residual
    // motion (< 0.5 % of weight) -> 0.25 % in speed; allow 0.5 %.
    EXPECT_NEAR(w, theory, 0.005 * theory) << "added mass " << added;
    EXPECT_LT(z_err, 0.02);
  }
}

TEST(Dynamics, FreeFallAndThrustAccelerationAreExact) {
  // Rotors at their minimum: acceleration = c_f * 4 w_min^2 / m - g (no drag at rest).
  VehicleParams p;
  VehicleDynamics d(p, p.mass_kg);
  BodyState s;
  s.p = Eigen::Vector3d(0, 0, 10);
  d.setState(s);
  const double w = p.rotor_speed_min_radps;
  d.setRotorSpeeds({w, w, w, w});
  d.step(0.001, {w, w, w, w}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
         Eigen::Vector3d::Zero());
  const double expected = 4 * p.thrust_coefficient * w * w / p.mass_kg - kGravity;
  EXPECT_NEAR(d.lastAcceleration().z(), expected, 1e-3);
}

TEST(Dynamics, MotorLagUpIsFasterThanDown) {
  VehicleParams p;
  VehicleDynamics d(p, p.mass_kg);
  const double w0 = 600;
  d.setRotorSpeeds({w0, w0, w0, w0});
  d.step(p.motor_tau_up_s, {1000, 1000, 1000, 1000}, Eigen::Vector3d::Zero(),
         Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  // One time constant: 63.2 % of the step.
  EXPECT_NEAR(d.rotorSpeeds()[0], w0 + 0.632 * 400, 1.0);
  d.setRotorSpeeds({1000, 1000, 1000, 1000});
  d.step(p.motor_tau_down_s, {600, 600, 600, 600}, Eigen::Vector3d::Zero(),
         Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(d.rotorSpeeds()[0], 1000 - 0.632 * 400, 1.0);
}

TEST(Dynamics, RotorSpeedsSaturate) {
  SimOptions o;
  o.start_position = Eigen::Vector3d(0, 0, 1.5);
  Simulator sim(test::wallWorld(), o);
  Setpoint sp;
  sp.thrust_acceleration_world = Eigen::Vector3d(0, 0, 5 * kGravity);  // beyond T/W
  sim.command(sp);
  sim.advanceTo(0.5);
  for (double w : sim.dynamics().rotorSpeeds()) {
    EXPECT_LE(w, sim.params().rotor_speed_max_radps + 1e-9);
    EXPECT_GT(w, 0.99 * sim.params().rotor_speed_max_radps);
  }
  EXPECT_TRUE(sim.flightController().saturated());
}

}  // namespace
}  // namespace aerondt::sim
