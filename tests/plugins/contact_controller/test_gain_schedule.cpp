// Inner-loop identification (calibration/inner_loop.hpp) on recordings the
// model itself generates, with the attitude noise of the simulated odometry,
// and the gain schedule (gain_schedule.hpp) that uses it.
#include "gain_schedule.hpp"

#include "aerondt/calibration/inner_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace aerondt;                    // NOLINT(google-build-using-namespace)
using namespace aerondt::contact_controller;  // NOLINT(google-build-using-namespace)
using calibration::InnerLoopModel;

constexpr double kDt = 0.005;  // the controller's 200 Hz

/// The <Identify/> step's kind of excitation: two chirps, 6-25 rad/s, 6 s,
/// through `truth`, measured with white noise of `noise` rad.
std::vector<calibration::TiltSample> recording(const InnerLoopModel& truth, double noise,
                                               unsigned seed) {
  const int n = 1300;
  std::vector<double> cx(n), cy(n), mx(n), my(n);
  const double w0 = 6.0, w1 = 25.0, T = 6.0, k = std::log(w1 / w0);
  for (int i = 0; i < n; ++i) {
    const double t = i * kDt, u = std::min(t, T);
    cx[i] = 0.02 * std::sin(w0 * T / k * (std::exp(k * u / T) - 1.0));
    cy[i] = 0.02 * std::sin(w0 * T / k * (std::exp(k * (T - u) / T) - 1.0) + 1.0);
  }
  calibration::simulateInnerLoop(truth, kDt, cx, mx);
  calibration::simulateInnerLoop(truth, kDt, cy, my);
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, noise);
  std::vector<calibration::TiltSample> s(n);
  for (int i = 0; i < n; ++i) {
    s[i].t_s = i * kDt;
    s[i].command = {cx[i], cy[i]};
    s[i].measured = {mx[i] + nd(rng) + 0.01, my[i] + nd(rng) - 0.005};  // with a trim offset
  }
  return s;
}

/// The shipped Table I and robust gains (controller_params.cpp).
const Gains kTable{{14, 14, 20}, {4, 4, 8}, {0, 0, 0}};
const Gains kRobust{{6, 6, 12}, {3, 3, 5.5}, {2, 2, 4}};

/// A fit the schedule trusts (status ok, explaining `r2` of the tilt); the
/// caller sets its model.
calibration::InnerLoopFit trustedFit(double r2) {
  calibration::InnerLoopFit fit;
  fit.status = Status::success();
  fit.r2 = r2;
  return fit;
}

}  // namespace

// The fit finds what matters for the schedule: the response near the
// position loop's crossover (lag at 5 rad/s within 2 deg) on the nominal
// vehicle and on the envelope's slow, late corner, through 3x the
// odometry's attitude noise.
TEST(InnerLoopFit, RecoversTheLagOfNominalAndSlowLoops) {
  for (const InnerLoopModel truth : {InnerLoopModel{14.0, 0.8, 0.045}, InnerLoopModel{9.0, 0.6, 0.1},
                                     InnerLoopModel{25.0, 1.0, 0.02}}) {
    const auto fit = calibration::fitInnerLoop(recording(truth, 0.009, 3));
    ASSERT_TRUE(fit.ok()) << fit.status.reason();
    EXPECT_GT(fit.r2, 0.5);
    EXPECT_NEAR(calibration::innerLoopLagDeg(fit.model, 5.0), calibration::innerLoopLagDeg(truth, 5.0), 2.0)
        << truth.bandwidth_radps << " rad/s: fitted " << fit.model.bandwidth_radps << ", "
        << fit.model.damping << ", " << fit.model.delay_s;
    // Noise-free, the response is found over the whole excited band. (A
    // well-damped fast loop and a slightly faster one behind a little more
    // dead time are alike there; the bandwidth alone is not identifiable to
    // better than that, and the schedule does not use it alone.)
    const auto exact = calibration::fitInnerLoop(recording(truth, 0.0, 3));
    ASSERT_TRUE(exact.ok());
    EXPECT_GT(exact.r2, 0.999);
    EXPECT_NEAR(exact.model.delay_s, truth.delay_s, 0.015);
    // (At 20 rad/s the slow loop passes 4 % of the command: 3 deg there.)
    for (const auto& [w, tol] : {std::pair{5.0, 1.5}, {10.0, 1.5}, {20.0, 3.0}}) {
      EXPECT_NEAR(calibration::innerLoopLagDeg(exact.model, w), calibration::innerLoopLagDeg(truth, w), tol) << w;
    }
  }
}

TEST(InnerLoopFit, RefusesShortFlatAndNonFiniteRecordings) {
  auto s = recording({14.0, 0.8, 0.045}, 0.003, 1);
  EXPECT_FALSE(calibration::fitInnerLoop(std::span(s).first(100)).ok());  // 0.5 s
  auto flat = s;
  for (auto& x : flat) x.command.setConstant(0.01);
  const auto f = calibration::fitInnerLoop(flat);
  EXPECT_FALSE(f.ok());
  EXPECT_NE(f.status.reason().find("no excitation"), std::string::npos) << f.status.reason();
  s[500].measured.x() = std::nan("");
  EXPECT_FALSE(calibration::fitInnerLoop(s).ok());
}

// PD on a double integrator with an ideal inner loop: crossover where
// |kp + j kv w| = w^2, margin atan(kv w / kp); a dead time takes w T off it.
TEST(LoopMargins, PdOnADoubleIntegratorAndADeadTime) {
  const InnerLoopModel ideal{1e4, 0.7, 0.0};
  const auto m = calibration::positionLoopMargins(6.0, 3.0, ideal);
  EXPECT_NEAR(m.crossover_radps, std::sqrt(12.0), 0.05);
  EXPECT_NEAR(m.phase_margin_deg, 60.0, 0.5);
  const auto d = calibration::positionLoopMargins(6.0, 3.0, {1e4, 0.7, 0.05});
  EXPECT_NEAR(d.phase_margin_deg, 60.0 - std::sqrt(12.0) * 0.05 * 180.0 / M_PI, 0.5);
  EXPECT_TRUE(d.stable());
  EXPECT_FALSE(calibration::positionLoopMargins(14.0, 4.0, {9.0, 0.6, 0.1}).stable());
}

// Led by T (free_flight_lead) on an ideal inner loop, the PD is
// kp (1 + T s + T^2 s^2 / 2) + kv s (1 + T s): a dead time of T, which a
// lead of T cancels to first order, leaves about the margin of no delay.
TEST(LoopMargins, ALeadGivesBackWhatTheDelayTakes) {
  const auto none = calibration::positionLoopMargins(6.0, 3.0, {1e4, 0.7, 0.0});
  const auto late = calibration::positionLoopMargins(6.0, 3.0, {1e4, 0.7, 0.1});
  const auto led = calibration::positionLoopMargins(6.0, 3.0, {1e4, 0.7, 0.1}, 0.0, 0.1);
  EXPECT_LT(late.phase_margin_deg, none.phase_margin_deg - 15.0);
  EXPECT_NEAR(led.phase_margin_deg, none.phase_margin_deg, 8.0);
  // The envelope's median identified loop (19 rad/s, 0.7, 97 ms).
  const InnerLoopModel median{19.0, 0.7, 0.097};
  EXPECT_NEAR(calibration::positionLoopMargins(6.0, 3.0, median, 0.0025).phase_margin_deg, 25.0, 1.5);
  EXPECT_NEAR(calibration::positionLoopMargins(6.0, 3.0, median, 0.0025, 0.1).phase_margin_deg, 46.0,
              1.5);
  // No lead (0, negative or NaN) is the plain PD.
  for (const double t : {0.0, -0.1, std::nan("")}) {
    EXPECT_EQ(calibration::positionLoopMargins(6.0, 3.0, median, 0.0025, t).phase_margin_deg,
              calibration::positionLoopMargins(6.0, 3.0, median, 0.0025).phase_margin_deg);
  }
}

TEST(GainSchedule, TableIWhereItHasTheMarginRobustGainsOrRefusalElsewhere) {
  const Gains& table = kTable;
  const Gains& robust = kRobust;
  ScheduleConfig cfg;
  cfg.min_phase_margin_deg = 30.0;
  cfg.refuse_phase_margin_deg = 0.0;
  cfg.min_r2 = 0.5;
  cfg.pivot_max_lag_deg = 50.0;
  calibration::InnerLoopFit fit = trustedFit(0.95);
  // A fast, prompt inner loop: Table I keeps 30 deg.
  fit.model = {40.0, 0.8, 0.01};
  GainChoice c = scheduleGains(fit, table, robust, cfg);
  EXPECT_DOUBLE_EQ(c.share, 1.0);
  EXPECT_GE(c.margins.phase_margin_deg, 30.0);
  EXPECT_EQ(c.gains.kp, table.kp);
  EXPECT_EQ(c.gains.ki, robust.ki);  // the integral action stays
  EXPECT_TRUE(c.pivot && c.contact_allowed);
  // The nominal vehicle as identified (lag ~46 deg): Table I keeps ~10 deg only.
  fit.model = {21.9, 0.69, 0.096};
  c = scheduleGains(fit, table, robust, cfg);
  EXPECT_LT(c.share, 1.0);
  EXPECT_TRUE(c.pivot);
  // The envelope's corner: robust gains, no pivot compensation.
  fit.model = {9.1, 0.66, 0.104};
  c = scheduleGains(fit, table, robust, cfg);
  EXPECT_DOUBLE_EQ(c.share, 0.0);
  EXPECT_FALSE(c.pivot);
  EXPECT_TRUE(c.contact_allowed);
  // Beyond it: refused, with the reason.
  fit.model = {5.0, 0.5, 0.2};
  c = scheduleGains(fit, table, robust, cfg);
  EXPECT_FALSE(c.contact_allowed);
  EXPECT_NE(c.refusal.find("phase margin"), std::string::npos) << c.refusal;
  // A fit not trusted: robust gains, no pivot compensation.
  fit.model = {40.0, 0.8, 0.01};
  fit.r2 = 0.2;
  c = scheduleGains(fit, table, robust, cfg);
  EXPECT_DOUBLE_EQ(c.share, 0.0);
  EXPECT_FALSE(c.pivot);
}

// A vehicle refused contact still flies home and lands: on a loop where even
// the robust gains ring (campaign seed 4179: 7.6 rad/s behind 91 ms, 2.4
// deg; it grew to +-29 deg beside the duct) they are softened, the
// horizontal bandwidth in steps of 0.15, until the margin holds or down to
// kMinSoftScale; the vertical loop keeps them. A vehicle allowed contact is
// never softened (at a surface the softer loop did worse).
TEST(GainSchedule, ARefusedVehicleFliesHomeOnSoftenedRobustGains) {
  const Gains& table = kTable;
  const Gains& robust = kRobust;
  ScheduleConfig cfg;
  cfg.min_phase_margin_deg = 30.0;
  cfg.refuse_phase_margin_deg = 12.0;
  cfg.min_r2 = 0.5;
  calibration::InnerLoopFit fit = trustedFit(0.9);
  fit.model = {8.0, 0.52, 0.087};  // seed 2173: robust ~11 deg
  const GainChoice c = scheduleGains(fit, table, robust, cfg);
  ASSERT_FALSE(c.contact_allowed);
  EXPECT_LT(c.scale, 1.0);
  EXPECT_GE(c.scale, kMinSoftScale - 1e-9);
  EXPECT_GE(c.margins.phase_margin_deg, 30.0);
  const auto robust_m = calibration::positionLoopMargins(robust.kp.x(), robust.kv.x(), fit.model,
                                                         cfg.feedback_delay_s);
  EXPECT_LT(robust_m.phase_margin_deg, 12.0);
  EXPECT_NEAR(c.gains.kp.x(), robust.kp.x() * c.scale * c.scale, 1e-12);
  EXPECT_NEAR(c.gains.kv.y(), robust.kv.y() * c.scale, 1e-12);
  EXPECT_NEAR(c.gains.ki.x(), robust.ki.x() * c.scale * c.scale * c.scale, 1e-12);
  EXPECT_EQ(c.gains.kp.z(), robust.kp.z());
  EXPECT_NE(c.label.find("robust x"), std::string::npos) << c.label;
  // Just above the refusal margin: contact allowed, the robust gains as they are.
  fit.model = {12.0, 0.71, 0.107};  // seed 12: ~14 deg
  const GainChoice allowed = scheduleGains(fit, table, robust, cfg);
  EXPECT_TRUE(allowed.contact_allowed);
  EXPECT_DOUBLE_EQ(allowed.scale, 1.0);
  EXPECT_EQ(allowed.gains.kp, robust.kp);
}
