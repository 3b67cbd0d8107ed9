// Force observer (Eq. 2): time constant 1/L, the low-pass cascade, world
// frame with a tilted vehicle, bias subtraction, saturation, bad input.
#include "force_observer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace aerondt::contact_controller {
namespace {

constexpr double kCf = 1.5e-5;
constexpr double kMass = 2.3;

/// Telemetry of a vehicle at rest with attitude R under external force F:
/// thrust balances gravity and F is balanced by nothing else, i.e. the
/// accelerometer reads (f_rot + F) / m in the body frame.
Telemetry staticTelemetry(const Eigen::Quaterniond& q, const Eigen::Vector3d& thrust_world,
                          const Eigen::Vector3d& f_ext_world, double cf_true = kCf) {
  Telemetry t;
  t.pose.orientation = q;
  const double thrust_along_z = (q.inverse() * thrust_world).z();
  const double w = std::sqrt(thrust_along_z / (4 * cf_true));
  t.rotor_speed_radps = {w, w, w, w};
  t.imu_specific_force_body = q.inverse() * (thrust_world + f_ext_world) / kMass;
  return t;
}

ObserverConfig config(double cutoff = 31.42) {
  ObserverConfig c;
  c.mass_kg = kMass;
  c.thrust_coefficient = kCf;
  c.cutoff_radps = cutoff;
  return c;
}

TEST(ForceObserver, FirstOrderWithTimeConstantOneOverL) {
  ForceObserver obs;
  obs.configure(config(1e6));  // low-pass out of the way: e^{-wc dt} = 0
  const Eigen::Vector3d F(2.0, -1.0, 0.5);
  const Telemetry tel = staticTelemetry(Eigen::Quaterniond::Identity(),
                                        Eigen::Vector3d(0, 0, kMass * kGravity), F);
  const double L = 7.5, dt = 0.01;
  for (int k = 1; k <= 100; ++k) {
    obs.update(tel);
    // Exact ZOH of Eq. (2) for a constant input: F (1 - e^{-L k dt}).
    const double expected = 1.0 - std::exp(-L * k * dt);
    ASSERT_NEAR((obs.estimate() - expected * F).norm(), 0.0, 1e-9) << "step " << k;
  }
}

// contact_observer_gain: the bandwidth changes on the fly, the states stay.
TEST(ForceObserver, SetBandwidthKeepsTheEstimateAndTakesTheNewTimeConstant) {
  ForceObserver obs;
  obs.configure(config(1e6));
  const Eigen::Vector3d F(2.0, 0.0, 0.0);
  const Telemetry tel = staticTelemetry(Eigen::Quaterniond::Identity(),
                                        Eigen::Vector3d(0, 0, kMass * kGravity), F);
  const double dt = 0.01;
  for (int k = 0; k < 10; ++k) obs.update(tel);
  const double e0 = F.x() - obs.estimate().x();
  ASSERT_NEAR(e0, F.x() * std::exp(-7.5 * 10 * dt), 1e-9);
  obs.setBandwidth(Eigen::Vector3d::Constant(25.0), 1e6);
  EXPECT_NEAR(F.x() - obs.estimate().x(), e0, 1e-12);  // no jump
  for (int k = 1; k <= 10; ++k) {
    obs.update(tel);
    ASSERT_NEAR(F.x() - obs.estimate().x(), e0 * std::exp(-25.0 * k * dt), 1e-9) << k;
  }
  // Nonsense is ignored (the bandwidth stays).
  obs.setBandwidth(Eigen::Vector3d::Zero(), 60.0);
  obs.setBandwidth(Eigen::Vector3d::Constant(25.0), std::nan(""));
  EXPECT_EQ(obs.config().gain, Eigen::Vector3d::Constant(25.0));
}

TEST(ForceObserver, LowPassCascadeMatchesContinuousModelAndConverges) {
  ForceObserver obs;
  obs.configure(config());
  const Eigen::Vector3d F(-2.0, 0.0, 0.0);
  const Telemetry tel = staticTelemetry(Eigen::Quaterniond::Identity(),
                                        Eigen::Vector3d(0, 0, kMass * kGravity), F);
  const double L = 7.5, wc = 31.42;
  double worst = 0.0;
  for (int k = 1; k <= 300; ++k) {
    obs.update(tel);
    const double t = k * 0.01;
    // Continuous cascade 1/(s/L + 1) 1/(s/wc + 1): step response.
    const double y = 1.0 - (wc * std::exp(-L * t) - L * std::exp(-wc * t)) / (wc - L);
    worst = std::max(worst, std::abs(obs.estimate().x() - y * F.x()));
  }
  // The low-pass is discretized with the newest observer value held over the
  // step (one-sample lead of at most dt * dF/dt = 0.01 * L * |F| = 0.15 N).
  EXPECT_LT(worst, 0.15);
  EXPECT_NEAR((obs.estimate() - F).norm(), 0.0, 1e-6);  // after 3 s = 22 time constants
}

TEST(ForceObserver, WorldFrameWhenTilted) {
  ForceObserver obs;
  obs.configure(config());
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()) *
                             Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d thrust = q * Eigen::Vector3d(0, 0, 25.0);
  const Eigen::Vector3d F(1.0, 2.0, -0.5);
  const Telemetry tel = staticTelemetry(q, thrust, F);
  for (int k = 0; k < 400; ++k) obs.update(tel);
  EXPECT_NEAR((obs.estimate() - F).norm(), 0.0, 1e-6);
  EXPECT_NEAR((obs.thrustWorld() - thrust).norm(), 0.0, 1e-9);
}

TEST(ForceObserver, BiasSubtractionRemovesConstantOffset) {
  ForceObserver obs;
  obs.configure(config());
  // True c_f 2% below the model: at hover the model overestimates thrust by
  // 2% of m g = 0.45 N, a constant downward "force" the bias must absorb.
  const Eigen::Vector3d hover(0, 0, kMass * kGravity);
  const Telemetry free_flight =
      staticTelemetry(Eigen::Quaterniond::Identity(), hover, Eigen::Vector3d::Zero(), kCf * 0.98);
  for (int k = 0; k < 200; ++k) obs.update(free_flight);
  const double offset = obs.estimate().z();
  EXPECT_NEAR(offset, -0.02 / 0.98 * kMass * kGravity, 1e-3);  // the bias is really there
  obs.endBias();  // without begin: no-op
  EXPECT_NEAR(obs.bias().norm(), 0.0, 1e-12);
  obs.beginBias();
  for (int k = 0; k < 150; ++k) obs.update(free_flight);
  obs.endBias();
  EXPECT_NEAR(obs.estimate().norm(), 0.0, 1e-6);
  EXPECT_FALSE(obs.estimatingBias());
  // Contact force afterwards is seen without the offset.
  const Eigen::Vector3d F(-2.0, 0.0, 0.3);
  const Telemetry contact =
      staticTelemetry(Eigen::Quaterniond::Identity(), hover, F, kCf * 0.98);
  for (int k = 0; k < 300; ++k) obs.update(contact);
  EXPECT_NEAR((obs.estimate() - F).norm(), 0.0, 1e-3);
}

TEST(ForceObserver, SaturatesImplausibleAndSkipsBadInput) {
  ObserverConfig c = config();
  c.saturation_n = 10.0;
  ForceObserver obs;
  obs.configure(c);
  const Telemetry huge = staticTelemetry(Eigen::Quaterniond::Identity(),
                                         Eigen::Vector3d(0, 0, kMass * kGravity),
                                         Eigen::Vector3d(500, 0, 0));
  for (int k = 0; k < 300; ++k) obs.update(huge);
  EXPECT_LE(obs.estimate().norm(), 10.0 + 1e-12);
  EXPECT_GT(obs.estimate().norm(), 9.9);
  const Eigen::Vector3d before = obs.estimate();
  Telemetry bad = huge;
  bad.imu_specific_force_body.x() = std::nan("");
  obs.update(bad);
  EXPECT_TRUE(obs.estimate().allFinite());
  EXPECT_EQ(obs.estimate(), before);
  // No thrust model (c_f unknown): no estimate rather than the whole weight.
  c.thrust_coefficient = 0.0;
  ForceObserver blind;
  blind.configure(c);
  for (int k = 0; k < 100; ++k) blind.update(huge);
  EXPECT_EQ(blind.estimate(), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace aerondt::contact_controller

namespace aerondt::contact_controller {
namespace {

// Issue 17, item 6: a link without rotor speeds (PX4 without ESC
// telemetry). The rotor force is the commanded collective through the
// inner loop's lag; a tilted vehicle pressed by F reads F once the lag and
// the observer have settled, and a step in the collective the vehicle has
// not yet followed is not read as a force for longer than the lag.
TEST(ForceObserver, CommandedThrustVariantEstimatesTheForceWithoutRotorSpeeds) {
  ObserverConfig c = config(1e6);
  c.commanded_thrust = true;
  c.thrust_lag_s = 0.04;
  ForceObserver obs;
  obs.configure(c);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
  const Eigen::Vector3d thrust_world = q * Eigen::Vector3d(0, 0, kMass * kGravity / std::cos(0.1));
  const Eigen::Vector3d F(-2.0, 0.5, 0.0);
  Telemetry tel = staticTelemetry(q, thrust_world, F);
  tel.rotor_speed_radps = {0.0, 0.0, 0.0, 0.0};  // none reported
  obs.setCommandedThrust((q.inverse() * thrust_world).z());
  for (int k = 0; k < 200; ++k) obs.update(tel);  // 2 s
  EXPECT_NEAR((obs.estimate() - F).norm(), 0.0, 1e-6);
  // The collective steps up 3 N; the vehicle's thrust follows through the
  // lag (the IMU reads it the same way): the estimate stays at F all along
  // (taken as the command at once, it read 0.47 N that is not there).
  const double T0 = (q.inverse() * thrust_world).z();
  obs.setCommandedThrust(T0 + 3.0);
  double T = T0, worst = 0.0;
  for (int k = 0; k < 30; ++k) {
    T += (1.0 - std::exp(-0.01 / 0.04)) * (T0 + 3.0 - T);
    Telemetry t2 = staticTelemetry(q, q * Eigen::Vector3d(0, 0, T), F);
    t2.rotor_speed_radps = {0.0, 0.0, 0.0, 0.0};
    obs.update(t2);
    worst = std::max(worst, (obs.estimate() - F).norm());
  }
  EXPECT_LT(worst, 0.05);
  // Rotor speeds alone would read nothing here: the variant works without a c_f.
  c.thrust_coefficient = 0.0;
  ForceObserver no_cf;
  no_cf.configure(c);
  no_cf.setCommandedThrust((q.inverse() * thrust_world).z());
  for (int k = 0; k < 200; ++k) no_cf.update(tel);
  EXPECT_NEAR((no_cf.estimate() - F).norm(), 0.0, 1e-6);
}

}  // namespace
}  // namespace aerondt::contact_controller
