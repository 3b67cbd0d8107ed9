// Contact controllers through the plugin registry: Table I defaults, PD law
// (Eq. 5, 6) and its limits, admittance on/off, command ordering, and a
// closed loop against a stiff wall (point mass with an ideal inner loop) that
// checks the sign convention and the stiffness the mission steps rely on.
#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "aerondt/trajectory/min_snap.hpp"
#include "contact_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_contact_controller();

namespace aerondt::contact_controller {
namespace {

constexpr double kCf = 1.5e-5;

VehicleInfo vehicle() {
  VehicleInfo v;
  v.mass_kg = 2.3;
  v.thrust_coefficient = kCf;
  v.max_tilt_rad = 0.6;
  return v;
}

std::unique_ptr<InteractionController> make(const std::string& name, ParamSet p = {}) {
  static plugin::Registry reg = [] {
    plugin::Registry r;
    aerondt_plugin_descriptor_contact_controller()->register_components(&r);
    return r;
  }();
  auto c = reg.create<InteractionController>(name, p);
  c->setVehicle(vehicle());
  return c;
}

const ContactController& impl(const InteractionController& c) {
  return dynamic_cast<const ContactController&>(c);
}

Telemetry at(const Eigen::Vector3d& p, double yaw = 0.0, double t = 0.0) {
  Telemetry tel;
  tel.t_s = t;
  tel.pose = Pose::fromYaw(p, yaw);
  tel.imu_specific_force_body = Eigen::Vector3d(0, 0, kGravity);
  const double w = std::sqrt(2.3 * kGravity / (4 * kCf));
  tel.rotor_speed_radps = {w, w, w, w};
  return tel;
}

ReferenceState refAt(const Eigen::Vector3d& p, double yaw = 0.0) {
  ReferenceState r;
  r.position = p;
  r.yaw_rad = yaw;
  return r;
}

TEST(ContactController, DefaultsAreTableI) {
  auto c = make("admittance");
  const ControllerParams& p = impl(*c).params();
  EXPECT_EQ(p.admittance.mass_kg, Eigen::Vector3d::Constant(0.5));
  EXPECT_EQ(p.admittance.damping_nspm, Eigen::Vector3d::Constant(7.5));
  EXPECT_EQ(p.admittance.stiffness_npm, Eigen::Vector3d(30, 30, 100));
  EXPECT_EQ(p.observer.gain, Eigen::Vector3d::Constant(7.5));
  EXPECT_EQ(p.pd.kp, Eigen::Vector3d(14, 14, 20));
  EXPECT_EQ(p.pd.kv, Eigen::Vector3d(4, 4, 8));
  EXPECT_EQ(p.pd.k_yaw, 3.0);
  EXPECT_EQ(p.observer.cutoff_radps, 31.42);
  EXPECT_EQ(c->rates().control_hz, 200.0);
  EXPECT_EQ(c->rates().estimator_hz, 100.0);
  EXPECT_EQ(c->rates().reference_hz, 50.0);
  EXPECT_DOUBLE_EQ(impl(*c).mass_kg(), 2.3);
}

TEST(ContactController, ParametersOverridable) {
  ParamSet p;
  p.set("admittance_stiffness", Eigen::Vector3d(60, 60, 200));
  p.set("mass_kg", 3.0);
  p.set("kp", Eigen::Vector3d(10, 10, 10));
  auto c = make("admittance", p);
  EXPECT_DOUBLE_EQ(c->stiffnessAlong(Eigen::Vector3d::UnitX()), 60.0);
  EXPECT_DOUBLE_EQ(impl(*c).mass_kg(), 3.0);
  EXPECT_EQ(impl(*c).params().pd.kp, Eigen::Vector3d(10, 10, 10));
}

TEST(ContactController, StiffnessAlong) {
  auto a = make("admittance");
  EXPECT_DOUBLE_EQ(a->stiffnessAlong(Eigen::Vector3d(2, 0, 0)), 30.0);
  EXPECT_DOUBLE_EQ(a->stiffnessAlong(Eigen::Vector3d::UnitZ()), 100.0);
  EXPECT_NEAR(a->stiffnessAlong(Eigen::Vector3d(1, 0, 1)), 65.0, 1e-12);
  EXPECT_EQ(a->stiffnessAlong(Eigen::Vector3d::Zero()), 0.0);
  auto b = make("pd_baseline");
  EXPECT_NEAR(b->stiffnessAlong(-Eigen::Vector3d::UnitX()), 2.3 * 14.0, 1e-12);
  EXPECT_NEAR(b->stiffnessAlong(Eigen::Vector3d::UnitZ()), 2.3 * 20.0, 1e-12);
}

TEST(ContactController, PdLawEquationFive) {
  auto c = make("admittance");
  const Eigen::Vector3d p0(1, 2, 3);
  c->hold(refAt(p0));
  c->updateReference(0.0);
  // On the reference at rest: pure hover thrust, no yaw rate.
  Setpoint sp = c->computeSetpoint(at(p0));
  EXPECT_NEAR((sp.thrust_acceleration_world - Eigen::Vector3d(0, 0, kGravity)).norm(), 0, 1e-9);
  EXPECT_NEAR(sp.yaw_rate_radps, 0.0, 1e-12);
  // 0.1 m behind in x, 0.05 m high, moving +y at 0.1 m/s.
  Telemetry tel = at(p0 + Eigen::Vector3d(-0.1, 0, 0.05));
  tel.twist.linear_world = Eigen::Vector3d(0, 0.1, 0);
  sp = c->computeSetpoint(tel);
  const Eigen::Vector3d expected(14 * 0.1, -4 * 0.1, kGravity - 20 * 0.05);
  EXPECT_NEAR((sp.thrust_acceleration_world - expected).norm(), 0.0, 1e-9);
  // Yaw, Eq. (6), wrapped: ref 3.1, yaw -3.1 -> error -0.083 rad.
  c->hold(refAt(p0, 3.1));
  sp = c->computeSetpoint(at(p0, -3.1));
  EXPECT_NEAR(sp.yaw_rate_radps, 3.0 * (6.2 - 2 * M_PI), 1e-9);  // short way: decreasing
}

// free_flight_lead: the PD leads the error in free flight (tiltLead), not
// with the admittance on, and not for a second after the force estimate is
// forgotten (the probe may still touch).
TEST(ContactController, FreeFlightLeadOffAtTheSurfaceAndForASecondAfterAForget) {
  ParamSet p;
  p.set("free_flight_lead", 0.1);
  auto led = make("admittance", p);
  auto plain = make("admittance");
  const Eigen::Vector3d p0(1, 2, 3);
  for (auto* c : {led.get(), plain.get()}) {
    c->hold(refAt(p0));
    c->updateReference(0.0);
  }
  // On the reference, level, moving +x at 0.2 m/s: led by T = 0.1 s the PD
  // sees the vehicle T v = 0.02 m on (level: no acceleration to lead the
  // velocity by) and brakes by Kp (Table I, 14) times that more.
  auto tel = [&](double t) {
    Telemetry x = at(p0, 0.0, t);
    x.twist.linear_world = Eigen::Vector3d(0.2, 0, 0);
    return x;
  };
  const double kp = impl(*plain).params().pd.kp.x();
  const double ax_plain = plain->computeSetpoint(tel(1.0)).thrust_acceleration_world.x();
  const double ax_led = led->computeSetpoint(tel(1.0)).thrust_acceleration_world.x();
  EXPECT_NEAR(ax_led - ax_plain, -kp * 0.1 * 0.2, 1e-9);
  // Forgotten at t = 2: for a second the two agree, then the lead is back.
  for (auto* c : {led.get(), plain.get()}) c->forgetForceEstimate();
  for (const double t : {2.0, 2.5, 2.99}) {
    EXPECT_NEAR(led->computeSetpoint(tel(t)).thrust_acceleration_world.x(),
                plain->computeSetpoint(tel(t)).thrust_acceleration_world.x(), 1e-9)
        << t;
  }
  EXPECT_NEAR(led->computeSetpoint(tel(3.01)).thrust_acceleration_world.x() -
                  plain->computeSetpoint(tel(3.01)).thrust_acceleration_world.x(),
              -kp * 0.1 * 0.2, 1e-9);
  // At the surface (admittance on): no lead.
  for (auto* c : {led.get(), plain.get()}) c->enableAdmittance(true);
  EXPECT_NEAR(led->computeSetpoint(tel(4.0)).thrust_acceleration_world.x(),
              plain->computeSetpoint(tel(4.0)).thrust_acceleration_world.x(), 1e-9);
}

TEST(ContactController, ForceFeedForwardOnlyInAdmittanceMode) {
  for (const char* name : {"admittance", "pd_baseline"}) {
    auto c = make(name);
    const Eigen::Vector3d p0(0, 0, 1);
    c->hold(refAt(p0));
    // A steady 2.3 N push in -x seen by the observer (IMU reads the extra
    // specific force, rotors unchanged).
    Telemetry tel = at(p0);
    tel.imu_specific_force_body.x() = -1.0;
    for (int k = 0; k < 300; ++k) c->updateEstimator(tel);
    EXPECT_NEAR(c->state().force_estimate_world.x(), -2.3, 1e-6) << name;
    const Setpoint sp = c->computeSetpoint(tel);
    const double expected_ax = std::string(name) == "admittance" ? 1.0 : 0.0;  // -f/m
    EXPECT_NEAR(sp.thrust_acceleration_world.x(), expected_ax, 1e-6) << name;
  }
}

// Prepare Contact's bias with vertical_bias_feedforward (default): the PD
// keeps the bias's z in the feed-forward, so the free-flight integral's z
// (what it found of a mass or thrust-model error) stays too: the thrust does
// not step. Zeroing it stepped a vehicle of another mass up to 12 cm off the
// target's height for the whole contact.
TEST(ContactController, BiasKeepsTheVerticalIntegralWhereTheVerticalBiasStays) {
  for (const bool vertical : {true, false}) {
    ParamSet p;
    p.set("ki", Eigen::Vector3d(2, 2, 4));
    p.set("vertical_bias_feedforward", vertical);
    auto c = make("admittance", p);
    const Eigen::Vector3d p0(0, 0, 1);
    c->hold(refAt(p0));
    const Telemetry tel = at(p0 + Eigen::Vector3d(-0.05, -0.05, -0.05));
    for (int k = 0; k < 400; ++k) {  // 2 s at 200 Hz: the integral builds
      c->updateEstimator(tel);
      (void)c->computeSetpoint(tel);
    }
    const Eigen::Vector3d before = c->computeSetpoint(tel).thrust_acceleration_world;
    c->beginBiasEstimation();
    c->updateEstimator(tel);
    c->endBiasEstimation();
    const Eigen::Vector3d after = c->computeSetpoint(tel).thrust_acceleration_world;
    // what the integral held: Ki * 0.05 m per second over ~2 s
    const Eigen::Vector3d held = before - after;
    if (vertical) {
      EXPECT_NEAR(held.z(), 0.0, 1e-3);
    } else {
      EXPECT_GT(held.z(), 0.3);  // 4 * 0.05 * 2 = 0.4 m/s^2 dropped
    }
    EXPECT_GT(held.x(), 0.15);  // 2 * 0.05 * 2 = 0.2: the horizontal part is reset either way
  }
}

TEST(ContactController, IntegralRemovesSteadyTrackingError) {
  // The inner loop delivers only 60% of the commanded horizontal acceleration
  // (an attitude loop without integral under a contact torque): Eq. (5) alone
  // leaves a steady error; Ki (off by default) removes it.
  for (double ki : {0.0, 4.0}) {
    ParamSet p;
    p.set("ki", Eigen::Vector3d::Constant(ki));
    auto c = make("pd_baseline", p);
    c->hold(refAt(Eigen::Vector3d(1, 0, 1)));
    Eigen::Vector3d pos(1, 0, 1), vel = Eigen::Vector3d::Zero();
    const Eigen::Vector3d disturbance(-0.5, 0, 0);  // m/s^2, e.g. a steady push
    for (int k = 0; k < 20000; ++k) {  // 20 s at 1 kHz, PD at 200 Hz
      static Setpoint sp;
      Telemetry tel = at(pos, 0.0, k * 0.001);
      tel.twist.linear_world = vel;
      if (k % 5 == 0) sp = c->computeSetpoint(tel);
      Eigen::Vector3d acc = sp.thrust_acceleration_world - Eigen::Vector3d(0, 0, kGravity);
      acc.head<2>() *= 0.6;
      vel += (acc + disturbance) * 0.001;
      pos += vel * 0.001;
    }
    const double err = 1.0 - pos.x();
    if (ki == 0.0) {
      EXPECT_NEAR(err, 0.5 / (0.6 * 14.0), 1e-3);  // d / (gamma Kp)
    } else {
      EXPECT_LT(std::abs(err), 1e-3);
    }
  }
}

TEST(ContactController, CommandLimits) {
  ParamSet p;
  p.set("max_accel", 3.0);
  p.set("max_yaw_rate", 0.5);
  auto c = make("admittance", p);
  c->hold(refAt(Eigen::Vector3d(10, 0, 1), 2.0));
  Setpoint sp = c->computeSetpoint(at(Eigen::Vector3d(0, 0, 1)));
  const Eigen::Vector3d a = sp.thrust_acceleration_world - Eigen::Vector3d(0, 0, kGravity);
  EXPECT_LE(a.norm(), 3.0 + 1e-9);
  EXPECT_NEAR(a.x(), 3.0, 1e-9);
  EXPECT_NEAR(sp.yaw_rate_radps, 0.5, 1e-12);
  // Tilt limit (0.6 rad) binds before the acceleration limit when it is large.
  ParamSet q;
  q.set("max_accel", 20.0);
  auto d = make("admittance", q);
  d->hold(refAt(Eigen::Vector3d(10, 0, 1)));
  sp = d->computeSetpoint(at(Eigen::Vector3d(0, 0, 1)));
  const Eigen::Vector3d& t = sp.thrust_acceleration_world;
  EXPECT_NEAR(std::atan2(t.head<2>().norm(), t.z()), 0.6, 1e-9);
  // Falling fast: the vertical thrust never drops below the floor.
  d->hold(refAt(Eigen::Vector3d(0, 0, -10)));
  sp = d->computeSetpoint(at(Eigen::Vector3d(0, 0, 1)));
  EXPECT_GE(sp.thrust_acceleration_world.z(), 0.3 * kGravity - 1e-9);
  // Garbage telemetry: hover thrust, finite.
  Telemetry bad = at(Eigen::Vector3d(0, 0, 1));
  bad.pose.position.x() = std::nan("");
  sp = d->computeSetpoint(bad);
  EXPECT_TRUE(sp.thrust_acceleration_world.allFinite());
  EXPECT_TRUE(std::isfinite(sp.yaw_rate_radps));
}

TEST(ContactController, AdmittanceShiftsReferenceByForceOverStiffness) {
  auto c = make("admittance");
  const Eigen::Vector3d p0(0, 0, 1);
  c->hold(refAt(p0));
  Telemetry tel = at(p0);
  tel.imu_specific_force_body = Eigen::Vector3d(-2.0 / 2.3, 0, kGravity + 1.0 / 2.3);
  const Eigen::Vector3d F(-2.0, 0, 1.0);
  // Disabled: p_r = p_d whatever the force.
  for (int k = 0; k < 200; ++k) {
    c->updateEstimator(tel);
    if (k % 2 == 0) c->updateReference(k * 0.01);
  }
  EXPECT_EQ(c->state().reference.position, p0);
  c->enableAdmittance(true);
  EXPECT_TRUE(c->state().admittance_enabled);
  for (int k = 200; k < 800; ++k) {
    c->updateEstimator(tel);
    if (k % 2 == 0) c->updateReference(k * 0.01);
  }
  const Eigen::Vector3d expected = p0 + F.cwiseQuotient(Eigen::Vector3d(30, 30, 100));
  EXPECT_NEAR((c->state().reference.position - expected).norm(), 0.0, 1e-6);
  EXPECT_EQ(c->state().nominal.position, p0);
  // Disabled in contact: no jump toward the wall, the offset decays (tau 1 s).
  const double t_off = 7.98;  // last reference update above
  c->enableAdmittance(false);
  EXPECT_FALSE(c->state().admittance_enabled);
  EXPECT_NEAR((c->state().reference.position - expected).norm(), 0.0, 1e-12);
  c->updateReference(t_off + 1.0);
  EXPECT_NEAR((c->state().reference.position - p0).norm(),
              std::exp(-1.0) * (expected - p0).norm(), 1e-9);
  c->updateReference(t_off + 20.0);
  EXPECT_NEAR((c->state().reference.position - p0).norm(), 0.0, 1e-6);
  ParamSet at_once;
  at_once.set("admittance_release_tau", 0.0);
  auto d = make("admittance", at_once);
  d->hold(refAt(p0));
  d->enableAdmittance(true);
  for (int k = 0; k < 300; ++k) {
    d->updateEstimator(tel);
    if (k % 2 == 0) d->updateReference(k * 0.01);
  }
  EXPECT_GT((d->state().reference.position - p0).norm(), 0.01);
  d->enableAdmittance(false);
  EXPECT_EQ(d->state().reference.position, p0);
  // The baseline ignores admittance requests.
  auto b = make("pd_baseline");
  b->enableAdmittance(true);
  EXPECT_FALSE(b->state().admittance_enabled);
}

// contact_observer_gain: the controller's observer at 1/L = 0.04 s from the
// first press on, the free-flight 0.13 s before it, with the admittance off,
// in robust mode and with the pivot compensation (which it rang up); the
// reported estimate is the paper's throughout.
TEST(ContactController, ContactObserverFromTheFirstPressOnly) {
  // 90 % rise of the push along the probe (+x) after a 2 N step.
  const auto rise = [](bool admittance, bool robust, double pivot, double contact_gain = 25.0) {
    ParamSet p;
    p.set("pivot_compensation", pivot);
    p.set("contact_observer_gain", Eigen::Vector3d::Constant(contact_gain));
    auto c = make("admittance", p);
    VehicleInfo v = vehicle();
    v.probe_tip_body = Eigen::Vector3d(0.27, 0, 0);
    c->setVehicle(v);
    const Eigen::Vector3d p0(0, 0, 1);
    c->hold(refAt(p0));
    c->enableAdmittance(admittance);
    if (robust) c->setRobustMode(true);
    Telemetry tel = at(p0);
    tel.imu_specific_force_body = Eigen::Vector3d(-2.0 / 2.3, 0, kGravity);  // the wall pushes back
    for (int k = 1; k <= 200; ++k) {
      tel.t_s = k * 0.01;
      c->updateEstimator(tel);
      if (-impl(*c).observer().estimate().x() > 0.9 * 2.0) return k * 0.01;
    }
    return 2.0;
  };
  const double fast = rise(true, false, 0.0);
  // The cascade 1/L, 1/wc: 0.36 s at 7.5/s, 31.4 rad/s; 0.11 s at 25/s,
  // 60 rad/s, reached once the push passes 0.5 N (~0.05 s in).
  EXPECT_LT(fast, 0.2);
  EXPECT_GT(rise(false, false, 0.0), 0.3);
  EXPECT_GT(rise(true, true, 0.0), 0.3);
  EXPECT_GT(rise(true, false, 1.0), 0.3);
  EXPECT_GT(rise(true, false, 0.0, 0.0), 0.3);  // 0: the paper's observer throughout
  // What the steps and the supervisor read: the paper's observer.
  ParamSet p;
  p.set("pivot_compensation", 0.0);
  auto c = make("admittance", p);
  VehicleInfo v = vehicle();
  v.probe_tip_body = Eigen::Vector3d(0.27, 0, 0);
  c->setVehicle(v);
  c->hold(refAt(Eigen::Vector3d(0, 0, 1)));
  c->enableAdmittance(true);
  Telemetry tel = at(Eigen::Vector3d(0, 0, 1));
  tel.imu_specific_force_body = Eigen::Vector3d(-2.0 / 2.3, 0, kGravity);
  for (int k = 1; k <= 20; ++k) c->updateEstimator(tel);
  EXPECT_EQ(c->state().force_estimate_world, impl(*c).reportObserver().estimate());
  EXPECT_LT(-c->state().force_estimate_world.x(), -impl(*c).observer().estimate().x() - 0.3);
}

TEST(ContactController, TipTrackingMovesTheBodyReferenceByWhatTheTiltMovesTheTip) {
  const Eigen::Vector3d p0(0, 0, 1);
  Telemetry tel = at(p0);
  // Pitched 0.1 rad nose down (pressing), heading 0.3 rad, no external force.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  tel.pose.orientation = Eigen::Quaterniond(R);
  const Eigen::Vector3d tip = vehicle().probe_tip_body;
  // Level at the same heading minus tilted: the tip sits L sin(0.1) lower.
  const Eigen::Vector3d shift = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * tip - R * tip;
  ASSERT_NEAR(shift.z(), tip.x() * std::sin(0.1), 1e-12);
  auto run = [&](InteractionController& c) {
    c.hold(refAt(p0, 0.3));
    c.enableAdmittance(true);
    for (int k = 0; k < 400; ++k) {  // 4 s: the 1 Hz low-pass has settled
      c.updateEstimator(tel);
      if (k % 2 == 0) c.updateReference(k * 0.01);
    }
  };
  auto c = make("admittance");
  run(*c);
  EXPECT_NEAR((c->state().reference.position - (p0 + shift)).norm(), 0.0, 1e-6);
  // Switched off: no jump, the offset decays like the admittance's.
  const Eigen::Vector3d before = c->state().reference.position;
  c->enableAdmittance(false);
  EXPECT_NEAR((c->state().reference.position - before).norm(), 0.0, 1e-12);
  c->updateReference(3.98 + 20.0);
  EXPECT_NEAR((c->state().reference.position - p0).norm(), 0.0, 1e-6);
  // Off by parameter: Eq. (5) on the body centre.
  ParamSet off;
  off.set("tip_tracking", false);
  auto d = make("admittance", off);
  run(*d);
  EXPECT_NEAR((d->state().reference.position - p0).norm(), 0.0, 1e-9);
}

TEST(ContactController, YawRateOutputDoesNotWindUpAgainstAHeldYaw) {
  // The hood holds the heading at 0 while the reference asks for 1 rad: a
  // rate-integrating inner loop would build a heading setpoint from the
  // integral of the yaw-rate output. It stays within max_yaw_lead (0.1 rad),
  // whatever the reference does next.
  auto integrate = [](InteractionController& c, double ref_yaw, double t0, double seconds) {
    c.hold(refAt(Eigen::Vector3d(0, 0, 1), ref_yaw));
    double integral = 0.0;
    for (int k = 0; k < static_cast<int>(seconds * 200); ++k) {
      const Telemetry tel = at(Eigen::Vector3d(0, 0, 1), 0.0, t0 + k * 0.005);
      integral += c.computeSetpoint(tel).yaw_rate_radps * 0.005;
    }
    return integral;
  };
  auto c = make("admittance");
  const double wound = integrate(*c, 1.0, 0.0, 3.0);
  EXPECT_NEAR(wound, 0.1, 0.006);  // the first tick still uses the rate it had
  const double back = integrate(*c, -1.0, 3.0, 3.0);  // the other way
  EXPECT_NEAR(wound + back, -0.1, 0.006);
  ParamSet off;
  off.set("max_yaw_lead", 0.0);
  auto d = make("admittance", off);
  EXPECT_GT(integrate(*d, 1.0, 0.0, 3.0), 2.5);  // Eq. (6) alone: 1 rad/s for 3 s
}

TEST(ContactController, FollowsTrajectoryAndToleratesAnyCommandOrder) {
  auto c = make("admittance");
  // Before any command: holds the first telemetry pose.
  Setpoint sp = c->computeSetpoint(at(Eigen::Vector3d(1, 1, 1), 0.5));
  EXPECT_NEAR((sp.thrust_acceleration_world - Eigen::Vector3d(0, 0, kGravity)).norm(), 0, 1e-9);
  EXPECT_NEAR(c->state().reference.yaw_rad, 0.5, 1e-12);
  c->endBiasEstimation();
  c->beginBiasEstimation();
  c->beginBiasEstimation();
  c->enableAdmittance(true);
  c->enableAdmittance(true);
  c->setTrajectory(SampledTrajectory{}, 0.0);  // empty: ignored
  EXPECT_TRUE(c->state().trajectory_finished);

  SampledTrajectory traj;
  traj.dt_s = 0.02;
  for (int k = 0; k <= 100; ++k) {
    ReferenceState s;
    s.position = Eigen::Vector3d(0.01 * k, 0, 1);
    s.velocity = Eigen::Vector3d(0.5, 0, 0);
    traj.samples.push_back(s);
  }
  c->setTrajectory(traj, 10.0);
  EXPECT_FALSE(c->state().trajectory_finished);
  EXPECT_EQ(c->state().nominal.position, traj.samples[0].position);  // immediate
  c->updateReference(11.0);
  EXPECT_NEAR((c->state().nominal.position - Eigen::Vector3d(0.5, 0, 1)).norm(), 0, 1e-12);
  EXPECT_FALSE(c->state().trajectory_finished);
  c->updateReference(12.5);
  EXPECT_TRUE(c->state().trajectory_finished);
  EXPECT_NEAR((c->state().nominal.position - Eigen::Vector3d(1.0, 0, 1)).norm(), 0, 1e-12);
  c->endBiasEstimation();
  c->hold(refAt(Eigen::Vector3d(0, 0, 2)));
  EXPECT_TRUE(c->state().trajectory_finished);
  EXPECT_EQ(c->state().nominal.position, Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(c->state().nominal.velocity, Eigen::Vector3d::Zero());
}

/// Point mass with an ideal inner loop (thrust along the commanded
/// direction, first-order lag 30 ms) whose probe (at the centre, for
/// simplicity) touches a rigid wall at x = wall_x through the compliant mount
/// of the simulated Elios-3 probe (sim/vehicles/elios3.xml: 250 N/m, 6 N s/m,
/// 3 cm stroke, then 8000 N/m). Unilateral: the wall only pushes. Perfect
/// sensing, so the test isolates the control law.
struct WallWorld {
  double wall_x = 1.0;
  double m = 2.3;
  double k_probe = 250.0, c_probe = 6.0;
  Eigen::Vector3d p = Eigen::Vector3d(0.9, 0, 1), v = Eigen::Vector3d::Zero();
  Eigen::Vector3d thrust_acc = Eigen::Vector3d(0, 0, kGravity);
  Eigen::Vector3d f_wall = Eigen::Vector3d::Zero();
  double t = 0.0;

  Telemetry telemetry() const {
    Telemetry tel;
    tel.t_s = t;
    tel.pose.position = p;
    tel.pose.orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), thrust_acc);
    tel.twist.linear_world = v;
    const double w = std::sqrt(m * thrust_acc.norm() / (4 * kCf));
    tel.rotor_speed_radps = {w, w, w, w};
    tel.imu_specific_force_body = tel.pose.orientation.inverse() * (m * thrust_acc + f_wall) / m;
    return tel;
  }
  void step(const Setpoint& sp, double dt) {
    thrust_acc += (sp.thrust_acceleration_world - thrust_acc) * (dt / 0.03);
    const double pen = p.x() - wall_x;
    f_wall.setZero();
    if (pen > 0) {
      const double stop = pen > 0.03 ? 8000.0 * (pen - 0.03) : 0.0;
      f_wall.x() = -std::max(0.0, k_probe * pen + c_probe * v.x() + stop);
    }
    const Eigen::Vector3d acc = thrust_acc - Eigen::Vector3d(0, 0, kGravity) + f_wall / m;
    v += acc * dt;
    p += v * dt;
    t += dt;
  }
};

/// One 1 kHz tick of the closed loop: the controller at its rates (k counts
/// the ticks), then the world.
void tickLoop(InteractionController& c, WallWorld& w, Setpoint& sp, int k) {
  const Telemetry tel = w.telemetry();
  if (k % 10 == 0) c.updateEstimator(tel);
  if (k % 20 == 0) c.updateReference(w.t);
  if (k % 5 == 0) sp = c.computeSetpoint(tel);
  w.step(sp, 0.001);
}

/// The admittance controller, admittance on, for the point mass of
/// WallWorld: it touches the wall with its centre, not with a probe tip
/// ahead of it, so tip tracking (on by default, which would move it by the
/// tip's L (1 - cos pitch) ~ 1 mm) is off.
std::unique_ptr<InteractionController> pointMassAdmittance() {
  ParamSet no_tip;
  no_tip.set("tip_tracking", false);
  auto c = make("admittance", no_tip);
  c->enableAdmittance(true);
  return c;
}

struct PushResult {
  double mean_force_n = 0.0, std_force_n = 0.0, max_force_n = 0.0;
};

/// Moves slowly (Move Forward style, 5 cm/s min-snap) to goal_x and pushes;
/// runs the controller at its rates on a 1 kHz grid; force statistics over
/// the last two seconds.
PushResult pushAgainstWall(InteractionController& c, WallWorld& w, double goal_x, double seconds) {
  std::vector<trajectory::Waypoint> wp(2);
  wp[0].position = w.p;
  wp[1].position = Eigen::Vector3d(goal_x, 0, 1);
  trajectory::MinSnapOptions o;
  o.max_vel_mps = 0.05;
  const auto traj = trajectory::generateMinSnap(wp, o);
  EXPECT_TRUE(traj.ok()) << traj.status.reason();
  c.setTrajectory(traj.trajectory, 0.0);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  PushResult r;
  Setpoint sp;
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k) {
    tickLoop(c, w, sp, k);
    r.max_force_n = std::max(r.max_force_n, -w.f_wall.x());
    if (w.t > seconds - 2.0) {
      sum += -w.f_wall.x();
      sum2 += w.f_wall.x() * w.f_wall.x();
      ++n;
    }
  }
  r.mean_force_n = sum / n;
  r.std_force_n = std::sqrt(std::max(0.0, sum2 / n - r.mean_force_n * r.mean_force_n));
  return r;
}

// Regression: with the admittance filter's acceleration fed into a_r (the
// literal Eq. 5 with a_r from Eq. 4) this loop rings at ~0.4 Hz and does not
// settle within 12 s: the 0.5 kg virtual mass, lighter than the vehicle,
// asks for force feedback faster than the observer's 1/L = 0.13 s.
TEST(ContactController, ClosedLoopContactForceMatchesStiffness) {
  // Goal F/K behind the wall: at equilibrium K (p_d - p) = k_probe (p - wall),
  // so the force is F k_probe / (K + k_probe) -- the probe mount is in series
  // with the virtual stiffness (mission steps may add 1/k_probe to the depth).
  const double F = 2.0;
  {
    auto c = pointMassAdmittance();
    WallWorld w;
    const double K = c->stiffnessAlong(Eigen::Vector3d::UnitX());
    const PushResult r = pushAgainstWall(*c, w, w.wall_x + F / K, 12.0);
    const double expected = F * w.k_probe / (K + w.k_probe);
    EXPECT_NEAR(r.mean_force_n, expected, 0.01 * expected);
    EXPECT_LT(r.std_force_n, 0.01);                  // settled, no oscillation
    EXPECT_LT(r.max_force_n, 1.3 * expected);        // no impact spike
    EXPECT_NEAR(c->state().force_estimate_world.x(), -r.mean_force_n, 0.01);
  }
  {
    auto b = make("pd_baseline");
    WallWorld w;
    const double K = b->stiffnessAlong(Eigen::Vector3d::UnitX());
    const PushResult r = pushAgainstWall(*b, w, w.wall_x + F / K, 12.0);
    const double expected = F * w.k_probe / (K + w.k_probe);
    EXPECT_NEAR(r.mean_force_n, expected, 0.01 * expected);
    EXPECT_NEAR(b->state().force_estimate_world.x(), -r.mean_force_n, 0.01);  // logged
  }
}

// setKeepOut: a reference beyond the plane near its point is put back onto
// it, with its motion across it removed (motion back out kept); none again:
// as it was.
TEST(ContactController, KeepOutPlaneBoundsTheReference) {
  auto c = make("admittance");
  ReferenceState r = refAt(Eigen::Vector3d(1.0, 0.2, 1.5));
  r.velocity = Eigen::Vector3d(0.3, 0.1, 0.0);
  r.acceleration = Eigen::Vector3d(-0.5, 0.0, 0.2);
  SampledTrajectory moving;  // a trajectory held at one moving state
  moving.samples = {r, r};
  c->setTrajectory(moving, 0.0);
  c->updateReference(0.0);
  ASSERT_TRUE(c->setKeepOut(KeepOutPlane{Eigen::Vector3d(0.8, 0.1, 1.4), Eigen::Vector3d(-2, 0, 0)}));
  const ReferenceState& k = c->state().reference;
  EXPECT_NEAR((k.position - Eigen::Vector3d(0.8, 0.2, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((k.velocity - Eigen::Vector3d(0.0, 0.1, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((k.acceleration - Eigen::Vector3d(-0.5, 0.0, 0.2)).norm(), 0.0, 1e-12);
  // The PD sees the bounded reference: at the plane with the body at 0.8 m,
  // no push further on than the feedforward of the kept motion.
  const Setpoint sp = c->computeSetpoint(at(Eigen::Vector3d(0.8, 0.2, 1.5)));
  EXPECT_LT(sp.thrust_acceleration_world.x(), 0.0);
  // A reference on the allowed side is left alone ...
  ASSERT_TRUE(c->setKeepOut(KeepOutPlane{Eigen::Vector3d(1.2, 0.1, 1.4), Eigen::Vector3d(-1, 0, 0)}));
  EXPECT_EQ(c->state().reference.position, r.position);
  // ... and so is one beyond the plane but farther than kKeepOutRadiusM
  // from its point: the plane stands for the touched surface there only.
  ASSERT_TRUE(c->setKeepOut(KeepOutPlane{Eigen::Vector3d(0.8, 0.2, 1.5 + kKeepOutRadiusM + 0.01),
                                         Eigen::Vector3d(-1, 0, 0)}));
  EXPECT_EQ(c->state().reference.position, r.position);
  ASSERT_TRUE(c->setKeepOut(std::nullopt));
  EXPECT_EQ(c->state().reference.position, r.position);
  EXPECT_EQ(c->state().reference.velocity, r.velocity);
  // A plane without a direction is none.
  ASSERT_TRUE(c->setKeepOut(KeepOutPlane{Eigen::Vector3d(0.8, 0.1, 1.4), Eigen::Vector3d::Zero()}));
  EXPECT_EQ(c->state().reference.position, r.position);
}

// The probe slips off (the wall is gone) while pressing at 2 N: the
// admittance had the goal F (1/K + 1/k) beyond the wall, and runs the body
// there (7 cm); with a keep-out plane 1 cm beyond where it touched, the body
// stops there (within the loop's overshoot).
TEST(ContactController, KeepOutPlaneStopsTheBodyWhenTheSurfaceIsGone) {
  const double F = 2.0;
  const auto slip = [F](bool keep_out) {
    auto c = pointMassAdmittance();
    WallWorld w;
    const double K = c->stiffnessAlong(Eigen::Vector3d::UnitX());
    if (keep_out) {
      (void)c->setKeepOut(KeepOutPlane{Eigen::Vector3d(w.wall_x + 0.01, 0, 1), -Eigen::Vector3d::UnitX()});
    }
    const double goal = w.wall_x + F * (1.0 / K + 1.0 / w.k_probe);
    const PushResult r = pushAgainstWall(*c, w, goal, 12.0);
    EXPECT_NEAR(r.mean_force_n, F, 0.05);  // the plane does not bind while pressing
    w.wall_x = 100.0;                       // slipped off
    double furthest = w.p.x();
    Setpoint sp;
    for (int k = 0; k < 4000; ++k) {
      tickLoop(*c, w, sp, k);
      furthest = std::max(furthest, w.p.x());
    }
    return std::pair{furthest - 1.0, goal - 1.0};
  };
  const auto [free_run, goal_depth] = slip(false);
  EXPECT_GT(free_run, 0.8 * goal_depth);
  // Kept: the plane's 1 cm and some 5 mm. The look-ahead (kKeepOutBrakeS)
  // starts braking the body once it would reach the plane within 0.5 s; a
  // plain bound on the reference let it overshoot by 2.3 cm (the force
  // feedforward of the lagging estimate and the PD's kv 3-4 1/s against
  // ~0.2 m/s).
  const auto [kept, unused] = slip(true);
  (void)unused;
  EXPECT_LT(kept, 0.018);
  EXPECT_GT(free_run, 5.0 * kept);
}

}  // namespace
}  // namespace aerondt::contact_controller
