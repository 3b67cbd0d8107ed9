// A-scans: echo spacing 2 d / v, SNR falls with coupling, coupling factors,
// and the full chain (push + magnet + couplant on 3 mm steel) in flight.
#include "sim_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace aerondt::sim {
namespace {

// Lag (samples) of the strongest autocorrelation peak of the echo train,
// searched between min_lag and max_lag.
int echoSpacingSamples(const std::vector<float>& a, int start, int min_lag, int max_lag) {
  double best = -1e30;
  int best_lag = -1;
  const int n = static_cast<int>(a.size());
  for (int lag = min_lag; lag <= max_lag; ++lag) {
    double s = 0;
    for (int i = start; i + lag < n; ++i) s += static_cast<double>(a[static_cast<std::size_t>(i)]) * a[static_cast<std::size_t>(i + lag)];
    if (s > best) {
      best = s;
      best_lag = lag;
    }
  }
  return best_lag;
}

double noiseStd(const std::vector<float>& a, int from, int to) {
  double s = 0;
  for (int i = from; i < to; ++i) s += static_cast<double>(a[static_cast<std::size_t>(i)]) * a[static_cast<std::size_t>(i)];
  return std::sqrt(s / (to - from));
}

double peakIn(const std::vector<float>& a, int from, int to) {
  double m = 0;
  for (int i = from; i < to; ++i) m = std::max(m, std::abs(static_cast<double>(a[static_cast<std::size_t>(i)])));
  return m;
}

TEST(AScan, EchoSpacingIsTwoThicknessOverSpeed) {
  const VehicleParams p;
  AScanGenerator gen(p, 7);
  std::vector<float> a;
  const int start = static_cast<int>((p.ut_delay_line_s + 0.5e-6) * p.ut_sample_rate_hz);
  for (double d_mm : {3.0, 6.0, 10.0, 12.0}) {
    for (double v : {5920.0, 5790.0}) {
      gen.generate({d_mm * 1e-3, v, 1.5, 1.0}, a);
      ASSERT_EQ(a.size(), 4096u);
      const double expected = 2.0 * d_mm * 1e-3 / v * p.ut_sample_rate_hz;
      const int lag = echoSpacingSamples(a, start, static_cast<int>(0.6 * expected),
                                         static_cast<int>(1.4 * expected));
      // One sample is 10 ns at 100 MHz: the lag is quantised to it.
      EXPECT_NEAR(lag, expected, 1.0) << d_mm << " mm at " << v << " m/s";
    }
  }
}

TEST(AScan, LowerCouplingLowersSnr) {
  const VehicleParams p;
  AScanGenerator gen(p, 3);
  std::vector<float> a;
  const double fs = p.ut_sample_rate_hz;
  const int first = static_cast<int>((p.ut_delay_line_s + 2 * 0.003 / 5920.0 - 0.3e-6) * fs);
  const int w = static_cast<int>(0.6e-6 * fs);
  double prev = 1e30;
  for (double c : {1.0, 0.5, 0.2, 0.05}) {
    gen.generate({0.003, 5920.0, 1.5, c}, a);
    // Noise from the tail, where the echoes have died out (c.f. amplitudes
    // 0.88^n: below 1e-4 after ~70 round trips of 1 us).
    const double snr = peakIn(a, first, first + w) / noiseStd(a, 3500, 4096);
    EXPECT_LT(snr, prev) << "coupling " << c;
    prev = snr;
    if (c == 1.0) {
      EXPECT_GT(snr, 40.0);
    }
  }
  gen.generate({0.003, 5920.0, 1.5, 0.0}, a);  // air: no back-wall echo at all
  EXPECT_LT(peakIn(a, first, first + w) / noiseStd(a, 3500, 4096), 5.0);
}

TEST(AScan, CouplingFactorDegradations) {
  const VehicleParams p;
  Couplant gel(p);
  CouplingInputs good{true, 8.0, 2.0, 0.0};
  const double dry = couplingFactor(p, good, gel.factor());
  ASSERT_TRUE(gel.dispense(0.2).ok());
  const double wet = couplingFactor(p, good, gel.factor());
  EXPECT_GT(wet, 0.95);
  EXPECT_LT(dry, 0.15);  // no couplant
  CouplingInputs gap = good;
  gap.in_contact = false;
  EXPECT_EQ(couplingFactor(p, gap, gel.factor()), 0.0);
  CouplingInputs light{true, 0.2, 0.2, 0.0};  // too little force (no magnet)
  EXPECT_LT(couplingFactor(p, light, gel.factor()), 0.01);
  CouplingInputs tilted = good;
  tilted.misalignment_rad = (p.probe_self_align_deg + 6.0) * M_PI / 180.0;
  EXPECT_LT(couplingFactor(p, tilted, gel.factor()), 0.05);  // exp(-(6/3)^2) = 0.018
  tilted.misalignment_rad = (p.probe_self_align_deg - 1.0) * M_PI / 180.0;
  EXPECT_GT(couplingFactor(p, tilted, gel.factor()), 0.95);   // within the gimbal
  // Too much force squeezes the gel out: 10 N push, 5 N above the threshold,
  // rate 0.35/(N s) -> film e-folds in 0.57 s.
  CouplingInputs hard{true, 16.0, 10.0, 0.0};
  for (int i = 0; i < 3000; ++i) gel.update(0.001, hard);
  EXPECT_LT(couplingFactor(p, hard, gel.factor()), 0.5);
}

TEST(AScan, CleanEchoesWithPushMagnetAndCouplantInFlight) {
  World w = test::wallWorld(true, 3.0);
  SimOptions o;
  o.start_position = Eigen::Vector3d(1.72, 0, 1.5);
  Simulator sim(std::move(w), o);
  test::PositionHold hold;
  hold.target = o.start_position.value();
  hold.freeAxis(0);
  hold.force_ff_n = Eigen::Vector3d(2.0, 0, 0);
  test::fly(sim, hold, 3.0);
  ASSERT_TRUE(sim.groundTruth().magnet_attached);
  EXPECT_NEAR(sim.groundTruth().thickness_truth_mm, 3.0, 1e-9);
  (void)sim.takeNdtReading();
  // Without couplant: weak.
  test::fly(sim, hold, 0.1);
  auto dry = sim.takeNdtReading();
  ASSERT_TRUE(dry.has_value());
  ASSERT_TRUE(sim.dispenseCouplant(0.2).ok());
  test::fly(sim, hold, 1.0);
  auto wet = sim.takeNdtReading();
  ASSERT_TRUE(wet.has_value());
  const VehicleParams& p = sim.params();
  const double fs = p.ut_sample_rate_hz, spacing = 2 * 0.003 / 5920.0;
  auto echoes = [&](const std::vector<float>& a) {
    const double sigma = noiseStd(a, 3800, 4096);
    int n = 0;
    for (int k = 1; k < 40; ++k) {
      const int c = static_cast<int>((p.ut_delay_line_s + k * spacing) * fs);
      if (c + 20 >= 4096) break;
      if (peakIn(a, c - 20, c + 20) > 6 * sigma) ++n;
    }
    return n;
  };
  EXPECT_GE(echoes(wet->samples), 15) << "many clean echoes";
  EXPECT_LE(echoes(dry->samples), 5);
  EXPECT_GT(sim.coupling(), 0.9);
}

}  // namespace
}  // namespace aerondt::sim
