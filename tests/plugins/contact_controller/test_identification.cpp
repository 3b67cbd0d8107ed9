// Estimators and gain schedule of issue 17: the one-state thrust Kalman filter,
// the inner-loop identification on a known second-order + delay response, the
// loop margins against the cases the simulator showed, the schedule's choices.
#include "gain_schedule.hpp"
#include "hover_thrust.hpp"
#include "inner_loop_id.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace aerondt::contact_controller;

TEST(ScalarKalman, ConvergesToTheThrustScale) {
  ScalarKalman k;
  k.configure(1.0, 0.05 * 0.05, 1e-5, 0.3 * 0.3, 0.6, 1.6);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  // 15 % payload unknown to the inner loop: achieved = commanded / 1.15.
  for (int i = 0; i < 1000; ++i) k.update(9.8, 9.8 / 1.15 + noise(rng), 0.01);
  EXPECT_NEAR(k.value(), 1.0 / 1.15, 0.01);  // 10 s at 100 Hz, sigma 0.2/9.8/sqrt(1000)
}

TEST(ScalarKalman, GatesAnOutlier) {
  ScalarKalman k;
  k.configure(1.0, 1e-4, 0.0, 0.01, 0.5, 2.0);
  k.update(10.0, 30.0, 0.01);  // a bump, far beyond 3 sigma
  EXPECT_DOUBLE_EQ(k.value(), 1.0);
}

namespace {
// The identifier's input/output from a known response (semi-implicit Euler at 1 kHz).
IdentifyResult identify(double wn, double zeta, double delay_s, double noise_rad) {
  InnerLoopIdentifier id;
  IdentifyConfig cfg;
  id.configure(cfg);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, noise_rad);
  const int delay = static_cast<int>(std::lround(delay_s * 1000.0));
  std::vector<double> hist_x(5000, 0.0), hist_y(5000, 0.0);
  double x = 0, vx = 0, y = 0, vy = 0;
  for (int k = 0; k < 5000 && !id.done(); ++k) {
    const double t = k * 0.001;
    const auto e = id.excitation(t);
    hist_x[static_cast<std::size_t>(k)] = e[0] / 9.8;
    hist_y[static_cast<std::size_t>(k)] = e[1] / 9.8;
    const double ux = k >= delay ? hist_x[static_cast<std::size_t>(k - delay)] : 0.0;
    const double uy = k >= delay ? hist_y[static_cast<std::size_t>(k - delay)] : 0.0;
    vx += 0.001 * (wn * wn * (ux - x) - 2 * zeta * wn * vx);
    x += 0.001 * vx;
    vy += 0.001 * (wn * wn * (uy - y) - 2 * zeta * wn * vy);
    y += 0.001 * vy;
    if (k % 5 == 0) id.record(t, e[0] / 9.8, e[1] / 9.8, x + n(rng), y + n(rng));
  }
  for (int i = 0; i < 1000 && !id.step(); ++i) {
  }
  return id.result();
}
}  // namespace

TEST(InnerLoopIdentifier, RecoversBandwidthDampingDelay) {
  for (const auto& [wn, zeta, delay] : {std::tuple{14.0, 0.8, 0.04}, std::tuple{9.0, 1.0, 0.10},
                                        std::tuple{25.0, 0.6, 0.02}}) {
    const IdentifyResult r = identify(wn, zeta, delay, 0.003);  // odometry attitude noise
    ASSERT_TRUE(r.valid) << wn;
    EXPECT_NEAR(r.model.bandwidth_radps, wn, 0.12 * wn);
    EXPECT_NEAR(r.model.damping, zeta, 0.12);
    EXPECT_NEAR(r.model.delay_s, delay, 0.011);  // the 5 ms grid plus a sample
    EXPECT_GT(r.fit_r2, 0.8);
  }
}

TEST(InnerLoopIdentifier, NoDataNoResult) {
  const IdentifyResult r = identify(14.0, 0.8, 0.04, 1.0);  // noise 25x the signal
  EXPECT_FALSE(r.valid);
}

TEST(LoopMargins, TableOneAgainstTheSimulatorsBoundaries) {
  // Table I (14, 4) has a little margin on the nominal vehicle (14 rad/s, 0.8,
  // ~50 ms to the measured attitude) and none at 11 rad/s or +40 ms: where the
  // simulated vehicle began to oscillate (README, one factor at a time).
  const LoopMargins nom = loopMargins(14, 4, 0, {14, 0.8, 0.05}, true);
  EXPECT_GT(nom.phase_margin_deg, 5.0);
  EXPECT_LT(nom.phase_margin_deg, 12.0);
  EXPECT_NEAR(nom.crossover_radps, 4.9, 0.3);
  EXPECT_LT(loopMargins(14, 4, 0, {10, 0.8, 0.05}, true).phase_margin_deg, 0.0);
  EXPECT_LT(loopMargins(14, 4, 0, {14, 0.8, 0.09}, true).phase_margin_deg, 0.0);
  // Vertical (no attitude in the path): comfortable.
  EXPECT_GT(loopMargins(20, 8, 0, {14, 0.8, 0.05}, false).phase_margin_deg, 40.0);
}

TEST(GainSchedule, KeepsTableOneNominallyAndSoftensAtTheCorner) {
  ScheduleConfig cfg;
  const ScheduledGains nom = scheduleGains(cfg, {14, 0.8, 0.05}, false);
  EXPECT_DOUBLE_EQ(nom.kp.x(), 14.0);
  EXPECT_DOUBLE_EQ(nom.kv.x(), 4.0);
  EXPECT_DOUBLE_EQ(nom.kp.z(), 20.0);
  for (const double wn : {9.0, 12.0, 25.0}) {
    for (const double delay : {0.05, 0.08, 0.11}) {
      const ScheduledGains g = scheduleGains(cfg, {wn, 1.0, delay}, true);
      EXPECT_LE(g.kp.x(), 14.0);
      // Either Table I with its own margin or the target margin.
      EXPECT_GE(g.xy.phase_margin_deg, g.scale_xy == 1.0 ? cfg.keep_table_margin_deg
                                                         : cfg.target_margin_deg - 1e-6)
          << wn << " " << delay;
      EXPECT_GE(g.z.phase_margin_deg, cfg.target_margin_z_deg - 1e-6);
      EXPECT_GT(g.ki.x(), 0.0);
    }
  }
  const ScheduledGains worst = scheduleGains(cfg, {9, 1.0, 0.11}, true);
  EXPECT_LT(worst.kp.x(), 5.0);
}
