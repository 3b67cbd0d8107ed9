// The PD's free-flight lead (tiltLead, controller parameter free_flight_lead):
// what it adds to the fed-back state, and that it damps a lagging inner loop.
#include "pd_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>

namespace aerondt::contact_controller {
namespace {

Telemetry pitched(double pitch_rad, const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
  Telemetry t;
  t.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()));
  t.twist.linear_world = v;
  return t;
}

TEST(TiltLead, LevelAndAtRestOnTheReferenceIsNoLead) {
  const StateLead l = tiltLead(pitched(0.0), ReferenceState{}, kGravity, 0.1);
  EXPECT_NEAR(l.position.norm(), 0.0, 1e-12);
  EXPECT_NEAR(l.velocity.norm(), 0.0, 1e-12);
}

TEST(TiltLead, ATiltLeadsByTheAccelerationItGives) {
  // Pitched 0.1 rad at the collective that holds the weight: a = g tan(0.1)
  // forward; moving at 0.3 m/s; the reference at rest.
  const double th = 0.1, tau = 0.1;
  const double thrust = kGravity / std::cos(th);
  const StateLead l = tiltLead(pitched(th, {0.3, 0, 0}), ReferenceState{}, thrust, tau);
  const double a = thrust * std::sin(th);
  EXPECT_NEAR(a, kGravity * std::tan(th), 1e-12);
  EXPECT_NEAR(l.velocity.x(), tau * a, 1e-12);
  EXPECT_NEAR(l.position.x(), tau * 0.3 + 0.5 * tau * tau * a, 1e-12);
  EXPECT_NEAR(l.velocity.y(), 0.0, 1e-12);
  // Horizontal only: the vertical loop has no attitude lag to lead.
  EXPECT_EQ(l.position.z(), 0.0);
  EXPECT_EQ(l.velocity.z(), 0.0);
  // No collective known: the one that holds the weight at this tilt.
  const StateLead d = tiltLead(pitched(th, {0.3, 0, 0}), ReferenceState{}, 0.0, tau);
  EXPECT_NEAR(d.velocity.x(), l.velocity.x(), 1e-12);
}

TEST(TiltLead, LeadsTheErrorNotTheState) {
  // Tracking perfectly a reference that moves and accelerates as the vehicle
  // does: nothing to correct ahead either (a lead of the state alone would
  // leave the vehicle tau v behind a moving reference).
  const double th = 0.05, tau = 0.1;
  const double thrust = kGravity / std::cos(th);
  ReferenceState r;
  r.velocity = {0.4, 0, 0};
  r.acceleration = {thrust * std::sin(th), 0, 0};
  const StateLead l = tiltLead(pitched(th, {0.4, 0, 0}), r, thrust, tau);
  EXPECT_NEAR(l.position.norm(), 0.0, 1e-12);
  EXPECT_NEAR(l.velocity.norm(), 0.0, 1e-12);
}

TEST(TiltLead, ATiltHeldAgainstAnExternalForceGivesNoAcceleration) {
  // Leaning into a steady 1.2 N push on a 2.3 kg vehicle: the tilt's
  // acceleration and the push's cancel.
  const double th = std::atan(1.2 / (2.3 * kGravity));
  const double thrust = kGravity / std::cos(th);
  const Eigen::Vector3d push(-1.2 / 2.3, 0, 0);
  const StateLead l = tiltLead(pitched(th), ReferenceState{}, thrust, 0.1, push);
  EXPECT_NEAR(l.velocity.norm(), 0.0, 1e-12);
  EXPECT_NEAR(l.position.norm(), 0.0, 1e-12);
}

TEST(TiltLead, NoLeadWhenOffOrTheInputsAreBad) {
  const Telemetry t = pitched(0.2, {0.5, 0, 0});
  EXPECT_EQ(tiltLead(t, ReferenceState{}, kGravity, 0.0).velocity.norm(), 0.0);
  EXPECT_EQ(tiltLead(t, ReferenceState{}, kGravity, -0.1).velocity.norm(), 0.0);
  EXPECT_EQ(tiltLead(t, ReferenceState{}, kGravity, std::nan("")).velocity.norm(), 0.0);
  EXPECT_EQ(tiltLead(pitched(M_PI), ReferenceState{}, kGravity, 0.1).velocity.norm(), 0.0);
  Telemetry bad = t;
  bad.twist.linear_world.x() = std::nan("");
  const StateLead l = tiltLead(bad, ReferenceState{}, kGravity, 0.1);
  EXPECT_TRUE(l.position.allFinite());
  EXPECT_EQ(l.position.norm(), 0.0);
}

/// Overshoot of a 0.1 m step along x, flown by the robust gains on a point
/// mass whose horizontal acceleration follows the command through a second-
/// order inner loop (wn, zeta) after `delay_s`.
double stepOvershoot(double lead_s, double wn, double zeta, double delay_s) {
  PdConfig cfg;
  cfg.kp = {6, 6, 12};  // the robust gains (controller_params robust_kp / robust_kv)
  cfg.kv = {3, 3, 5.5};
  const double dt = 0.001;
  ReferenceState ref;
  ref.position = {0.1, 0, 0};
  double p = 0, v = 0, a = 0, a_rate = 0, peak = 0;
  std::deque<double> pending(static_cast<std::size_t>(std::lround(delay_s / dt)), 0.0);
  for (int i = 0; i < 8000; ++i) {
    // The tilt the vehicle has now gives its acceleration a.
    Telemetry tel = pitched(std::atan(a / kGravity), {v, 0, 0});
    tel.pose.position = {p, 0, 0};
    const double thrust = std::hypot(a, kGravity);
    const StateLead lead = tiltLead(tel, ref, thrust, lead_s);
    const Setpoint sp = pdSetpoint(cfg, ref, tel, Eigen::Vector3d::Zero(), 2.3,
                                   Eigen::Vector3d::Zero(), lead);
    pending.push_back(sp.thrust_acceleration_world.x());
    const double cmd = pending.front();
    pending.pop_front();
    const double a_acc = wn * wn * (cmd - a) - 2.0 * zeta * wn * a_rate;
    a_rate += a_acc * dt;
    a += a_rate * dt;
    v += a * dt;
    p += v * dt;
    peak = std::max(peak, p);
  }
  EXPECT_NEAR(p, 0.1, 1e-3);  // settled on the step either way
  return (peak - 0.1) / 0.1;
}

TEST(TiltLead, DampsTheRobustGainsOnALaggingInnerLoop) {
  // Inner loops identified over the robustness envelope: the median (19
  // rad/s, damping 0.7, 97 ms) and the p5 corner (9.3 rad/s, 0.5, 124 ms),
  // where the robust gains keep ~25 and ~12 deg of phase margin in the
  // linear model, ~46 and ~32 led by 0.1 s. In this point-mass model the
  // step's overshoot is 20 and 47 % without the lead and 10 % with it.
  const double median = stepOvershoot(0.0, 19.0, 0.7, 0.097);
  EXPECT_GT(median, 0.15);
  EXPECT_LT(stepOvershoot(0.1, 19.0, 0.7, 0.097), 0.6 * median);
  const double corner = stepOvershoot(0.0, 9.3, 0.5, 0.124);
  EXPECT_GT(corner, 0.35);
  EXPECT_LT(stepOvershoot(0.1, 9.3, 0.5, 0.124), 0.3 * corner);
  // The nominal vehicle's prompt loop (14 rad/s, 0.8, 20 ms) rings no more.
  EXPECT_LE(stepOvershoot(0.1, 14.0, 0.8, 0.02), stepOvershoot(0.0, 14.0, 0.8, 0.02));
}

}  // namespace
}  // namespace aerondt::contact_controller
