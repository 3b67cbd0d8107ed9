// Pivot compensation (pivot_compensation.hpp): the arc acceleration of a body
// pinned at its probe tip for the inner loop's intended turn, its gating by
// the push along the probe, its high-pass, and its wiring in the controller.
#include "pivot_compensation.hpp"

#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "contact_controller.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_contact_controller();

namespace aerondt::contact_controller {
namespace {

const Eigen::Vector3d kTip(0.27, 0.0, 0.0);
const Eigen::Vector3d kAt(1.0, 0.0, 1.5);  // body position (odometry)

PivotConfig config() {
  PivotConfig c;
  c.gain = 1.0;
  c.bandwidth_radps = 14.0;
  c.damping = 0.8;
  c.highpass_hz = 0.2;
  c.engage_force_n = 0.5;
  c.engage_ramp_n = 1.0;
  c.dt_s = 0.005;
  return c;
}

Eigen::Matrix3d pitch(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

/// Thrust acceleration commanding the attitude `pitch(a)` at hover.
Eigen::Vector3d thrustFor(double a) { return pitch(a) * Eigen::Vector3d(0, 0, kGravity); }

TEST(PivotCompensation, CommandedPitchNeedsTheLiftOfTheArc) {
  PivotCompensator p;
  p.configure(config());
  // Level body, the inner loop asked to pitch by 0.01 rad toward +x (the tip
  // goes down): it accelerates at wn^2 sin(0.01) about y, and a body pinned
  // at the tip 0.27 m ahead must rise with 0.27 times that.
  const double d = 0.01;
  const Eigen::Vector3d a =
      p.pinnedAcceleration(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), thrustFor(d), kTip);
  EXPECT_NEAR(a.z(), 0.27 * 14.0 * 14.0 * std::sin(d), 1e-12);
  EXPECT_NEAR(a.x(), 0.0, 1e-12);
  EXPECT_NEAR(a.y(), 0.0, 1e-12);
  // Already there: no acceleration.
  EXPECT_LT(p.pinnedAcceleration(pitch(d), Eigen::Vector3d::Zero(), thrustFor(d), kTip).norm(),
            1e-12);
}

TEST(PivotCompensation, PitchRateIsDampedAsTheInnerLoopDampsIt) {
  PivotCompensator p;
  p.configure(config());
  const double q = 0.2;  // rad/s nose-down turn in progress, no attitude error
  const Eigen::Vector3d a = p.pinnedAcceleration(Eigen::Matrix3d::Identity(),
                                                 Eigen::Vector3d(0, q, 0), thrustFor(0.0), kTip);
  EXPECT_NEAR(a.z(), -0.27 * 2.0 * 0.8 * 14.0 * q, 1e-12);
}

TEST(PivotCompensation, RollAboutTheProbeAndYawMoveNothingItModels) {
  PivotCompensator p;
  p.configure(config());
  // Roll turns the body about the probe axis itself; yaw is not modelled.
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0, 0.5)}) {
    EXPECT_LT(p.pinnedAcceleration(Eigen::Matrix3d::Identity(), w, thrustFor(0.0), kTip).norm(),
              1e-12);
  }
  // So does a commanded roll: it turns the body about the probe axis too.
  const Eigen::Vector3d roll_cmd =
      Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, 0, kGravity);
  EXPECT_LT(p.pinnedAcceleration(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), roll_cmd,
                                 kTip)
                .norm(),
            1e-12);
}

TEST(PivotCompensation, EngagesWithThePushAlongTheProbe) {
  const Eigen::Vector3d cmd = thrustFor(0.0);
  const double full = 0.27 * 2.0 * 0.8 * 14.0 * 0.2;  // |a_z| for q = 0.2 rad/s
  for (const auto& [push, share] : {std::pair{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.5}, {1.5, 1.0},
                                    {4.0, 1.0}, {-2.0, 0.0}}) {
    PivotCompensator p;
    p.configure(config());
    // Prime the high-pass at rest, then the turn starts.
    (void)p.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), cmd, kTip, push, kAt);
    const Eigen::Vector3d a =
        p.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.2, 0), cmd, kTip, push, kAt);
    const double hp = std::exp(-2.0 * M_PI * 0.2 * 0.005);  // one filter step taken
    EXPECT_NEAR(a.z(), -share * full * hp, 1e-9) << "push " << push;
    EXPECT_DOUBLE_EQ(p.engagement(), share);
  }
}

TEST(PivotCompensation, MaxAccelBoundsTheOutput) {
  // A pitch-rate burst of 2 rad/s asks 0.27 * 2 * 0.8 * 14 * 2 = 12 m/s^2 of
  // lift: bounded to max_accel_mps2 either way, untouched below it.
  const Eigen::Vector3d cmd = thrustFor(0.0);
  for (const double bound : {0.5, 2.0}) {
    PivotConfig c = config();
    c.max_accel_mps2 = bound;
    PivotCompensator p;
    p.configure(c);
    (void)p.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), cmd, kTip, 2.0, kAt);
    const Eigen::Vector3d up =
        p.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, -2.0, 0), cmd, kTip, 2.0, kAt);
    EXPECT_DOUBLE_EQ(up.z(), bound);
    const Eigen::Vector3d down =
        p.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 2.0, 0), cmd, kTip, 2.0, kAt);
    EXPECT_DOUBLE_EQ(down.z(), -bound);
  }
  PivotConfig c = config();
  c.max_accel_mps2 = 2.0;
  PivotCompensator p;
  p.configure(c);
  (void)p.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), cmd, kTip, 2.0, kAt);
  const Eigen::Vector3d small =
      p.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.2, 0), cmd, kTip, 2.0, kAt);
  const double hp = std::exp(-2.0 * M_PI * 0.2 * 0.005);
  EXPECT_NEAR(small.z(), -0.27 * 2.0 * 0.8 * 14.0 * 0.2 * hp, 1e-9);  // 1.2 m/s^2: not bounded
}

TEST(PivotCompensation, SteadyAttitudeErrorFadesWithTheHighPass) {
  // A steady error in contact is the inner loop's integral holding a steady
  // moment: the term passes its onset and forgets it with tau = 1/(2 pi f).
  PivotCompensator p;
  p.configure(config());
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  (void)p.update(level, Eigen::Vector3d::Zero(), thrustFor(0.0), kTip, 2.0, kAt);
  const double step = 0.27 * 14.0 * 14.0 * std::sin(0.01);
  const double k = std::exp(-2.0 * M_PI * 0.2 * 0.005);
  double a = 0.0;
  for (int i = 1; i <= 800; ++i) {  // 4 s
    a = p.update(level, Eigen::Vector3d::Zero(), thrustFor(0.01), kTip, 2.0, kAt).z();
    if (i == 1) {
      EXPECT_NEAR(a, step * k, 1e-9);
    }
    if (i == 160) {
      EXPECT_NEAR(a, step * std::pow(k, 160), 1e-9);  // 0.8 s: ~1/e
    }
  }
  EXPECT_LT(std::abs(a), 0.01 * step);
  // Engaging on an existing steady error adds no step.
  PivotCompensator q;
  q.configure(config());
  EXPECT_NEAR(q.update(level, Eigen::Vector3d::Zero(), thrustFor(0.01), kTip, 2.0, kAt).z(), 0.0, 1e-12);
}

TEST(PivotCompensation, GainZeroAndBadInputsGiveNothing) {
  PivotConfig c = config();
  c.gain = 0.0;
  PivotCompensator p;
  p.configure(c);
  EXPECT_EQ(p.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 1, 0), thrustFor(0.1), kTip, 3.0, kAt),
            Eigen::Vector3d::Zero());
  PivotCompensator q;
  q.configure(config());
  const double nan = std::nan("");
  EXPECT_EQ(q.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d(nan, 0, 0), thrustFor(0.1), kTip, 3.0, kAt),
            Eigen::Vector3d::Zero());
  EXPECT_EQ(q.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                     kTip, 3.0, kAt),
            Eigen::Vector3d::Zero());
  EXPECT_EQ(q.update(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), thrustFor(0.1), kTip, nan, kAt),
            Eigen::Vector3d::Zero());
}

TEST(PivotCompensation, LetsGoOfATipThatSlides) {
  // Pressed, but the tip (body + R tip) creeps 5 mm/s along the surface: a
  // probe seated off a pipe's crest sliding down its flank, not a pivot.
  PivotCompensator p;
  p.configure(config());
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d turn(0, 0.2, 0);
  double slid_at = -1.0;
  for (int i = 0; i <= 1600; ++i) {  // 8 s
    const double t = i * 0.005;
    const Eigen::Vector3d at = kAt + Eigen::Vector3d(0, 0, -0.005 * t);
    (void)p.update(level, turn, thrustFor(0.0), kTip, 2.0, at);
    if (p.engagement() == 0.0 && slid_at < 0.0) slid_at = t;
  }
  // Released once the low-passed (tau 0.25 s) tip is 1.5 cm off: after ~3.25 s.
  EXPECT_NEAR(slid_at, 0.015 / 0.005 + 0.25, 0.05);
  // ... and stays released while the push lasts, whatever the tip does now.
  (void)p.update(level, turn, thrustFor(0.0), kTip, 2.0, kAt);
  EXPECT_EQ(p.engagement(), 0.0);
  // A new contact (the push ended) starts over.
  (void)p.update(level, turn, thrustFor(0.0), kTip, 0.0, kAt);
  (void)p.update(level, turn, thrustFor(0.0), kTip, 2.0, kAt);
  EXPECT_EQ(p.engagement(), 1.0);
  // Pressing harder along the probe (the mount compresses) is no slide.
  PivotCompensator q;
  q.configure(config());
  for (int i = 0; i <= 1600; ++i) {
    const Eigen::Vector3d at = kAt + Eigen::Vector3d(0.00002 * i, 0, 0);  // 3 cm along x
    (void)q.update(level, turn, thrustFor(0.0), kTip, 2.0, at);
  }
  EXPECT_EQ(q.engagement(), 1.0);
}

std::unique_ptr<InteractionController> make(const std::string& name, ParamSet p = {}) {
  static plugin::Registry reg = [] {
    plugin::Registry r;
    aerondt_plugin_descriptor_contact_controller()->register_components(&r);
    return r;
  }();
  auto c = reg.create<InteractionController>(name, p);
  VehicleInfo v;
  v.thrust_coefficient = 1.5e-5;
  v.attitude_bandwidth_radps = 18.0;
  v.attitude_damping = 0.7;
  c->setVehicle(v);
  return c;
}

TEST(PivotCompensation, OnInAdmittanceModeOffInTheBaseline) {
  auto a = make("admittance");
  const auto& pa = dynamic_cast<const ContactController&>(*a).params();
  EXPECT_EQ(pa.pivot.gain, 1.0);
  EXPECT_EQ(pa.pivot.bandwidth_radps, 0.0);  // 0: the vehicle's (18 rad/s here)
  EXPECT_EQ(pa.pivot.highpass_hz, 0.2);
  EXPECT_EQ(pa.pivot.release_slip_m, 0.015);
  auto b = make("pd_baseline");
  EXPECT_EQ(dynamic_cast<const ContactController&>(*b).params().pivot.gain, 0.0);
  ParamSet p;
  p.set("pivot_compensation", 0.0);
  p.set("inner_loop_bandwidth", 12.0);
  auto c = make("admittance", p);
  const auto& pc = dynamic_cast<const ContactController&>(*c).params();
  EXPECT_EQ(pc.pivot.gain, 0.0);
  EXPECT_EQ(pc.pivot.bandwidth_radps, 12.0);
}

}  // namespace
}  // namespace aerondt::contact_controller
