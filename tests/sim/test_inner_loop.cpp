// The vehicle's inner loop: latency, tilt and yaw-rate step responses within
// the designed dynamics (bandwidth 14 rad/s, damping 0.8, yaw 5 rad/s,
// latency 20 ms, motor lag 12.5/25 ms), tilt limit.
#include "sim_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Simulator hovering() {
  World w = test::wallWorld(false);
  SimOptions o;
  o.start_position = Eigen::Vector3d(-3, 0, 2.0);
  return Simulator(std::move(w), o);
}

double tilt(const Simulator& s) {
  const Eigen::Vector3d z = s.dynamics().state().q * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

TEST(InnerLoop, TiltStepWithinDesignedDynamics) {
  Simulator sim = hovering();
  const VehicleParams& p = sim.params();
  Setpoint sp;
  sp.thrust_acceleration_world = Eigen::Vector3d(1.5, 0, kGravity);
  const double target = std::atan2(1.5, kGravity);
  sim.command(sp);
  double t90 = -1, peak = 0;
  while (sim.time() < 1.0) {
    sim.step();
    const double a = tilt(sim);
    if (sim.time() < p.fc_latency_s - 0.002) {
      EXPECT_LT(a, 0.05 * kDeg) << "nothing happens before the latency has passed";
    }
    if (t90 < 0 && a >= 0.9 * target) t90 = sim.time();
    peak = std::max(peak, a);
  }
  // 2nd-order rise to 90 % for zeta 0.8 is ~2.3 / wn (0.16 s), plus the
  // latency and the motor lag: 0.35 s is the design bound.
  EXPECT_GT(t90, p.fc_latency_s);
  EXPECT_LT(t90, p.fc_latency_s + 0.35);
  // zeta 0.8 gives ~2 % overshoot; the integral action's zero and the motor
  // lag add to it: 25 % is the design bound.
  EXPECT_LT(peak, 1.25 * target);
  EXPECT_NEAR(tilt(sim), target, 0.5 * kDeg);
  // Pitch forward (nose down) to accelerate along +x: body x points down.
  EXPECT_LT((sim.dynamics().state().q * Eigen::Vector3d::UnitX()).z(), 0.0);
  // Horizontal acceleration = command minus drag (v ~ 1 m/s after 1 s).
  const double v = sim.dynamics().state().v.x();
  const double drag = (p.drag_linear_nspm * v + p.drag_quadratic_ns2pm2 * v * v) / p.mass_kg;
  EXPECT_NEAR(sim.dynamics().lastAcceleration().x(), 1.5 - drag, 0.1);
}

TEST(InnerLoop, YawRateStep) {
  Simulator sim = hovering();
  const VehicleParams& p = sim.params();
  Setpoint sp;
  sp.yaw_rate_radps = 0.5;
  sim.command(sp);
  double t90 = -1;
  while (sim.time() < 2.0) {
    sim.step();
    if (t90 < 0 && sim.dynamics().state().w.z() >= 0.45) t90 = sim.time();
  }
  // The yaw reference ramps; the loop (5 rad/s, zeta 0.8) lags it by
  // 2 zeta / wn = 0.32 s, so the rate reaches 90 % within ~0.6 s.
  EXPECT_GT(t90, p.fc_latency_s);
  EXPECT_LT(t90, p.fc_latency_s + 0.6);
  EXPECT_NEAR(sim.dynamics().state().w.z(), 0.5, 0.025);
}

TEST(InnerLoop, TiltIsLimited) {
  Simulator sim = hovering();
  Setpoint sp;
  sp.thrust_acceleration_world = Eigen::Vector3d(-30, 0, kGravity);  // away from the wall
  sim.command(sp);
  sim.advanceTo(1.5);
  const double limit = sim.params().fc_max_tilt_deg * kDeg;
  const double desired = std::acos(sim.flightController().desiredAttitude()(2, 2));
  EXPECT_NEAR(desired, limit, 1e-9);
  // Actual attitude within the loop's tracking error at 10 m/s (drag).
  EXPECT_NEAR(tilt(sim), limit, 2.0 * kDeg);
}

TEST(InnerLoop, RejectsNonFiniteSetpoints) {
  Simulator sim = hovering();
  Setpoint bad;
  bad.thrust_acceleration_world = Eigen::Vector3d(NAN, 0, kGravity);
  sim.command(bad);
  sim.advanceTo(0.5);
  EXPECT_TRUE(sim.dynamics().state().p.allFinite());
  EXPECT_LT(tilt(sim), 1.0 * kDeg);
}

}  // namespace
}  // namespace aerondt::sim
