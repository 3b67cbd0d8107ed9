// ut_multi_echo on synthetic A-scans written here (not the simulator's):
// gaussian-modulated tone bursts at the back-wall spacing 2 d / v with
// attenuation, an optional opposite-polarity interface echo, excitation
// ring-down and seeded white noise.
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "ut_multi_echo.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_ut_thickness();

namespace aerondt::ut_thickness {
namespace {

struct ScanSpec {
  double thickness_mm = 3.0;
  double speed_mps = 5920.0;
  double fs_hz = 100e6;
  int samples = 4096;
  double f0_hz = 5e6;
  double cycles = 1.5;          ///< gaussian width in periods
  double phase_rad = 0.0;       ///< carrier phase at the echo centre
  double delay_s = 2.0e-6;      ///< delay line round trip
  double interface_amp = 0.6;   ///< 0 = no interface echo
  double echo_amp = 1.0;        ///< first back-wall echo
  double loss_per_trip = 0.85;
  double noise_std = 0.005;
  double jitter_quadratic_samples = 0.0;  ///< non-equal spacing: + c k^2 samples
  unsigned seed = 7;
};

std::vector<float> makeScan(const ScanSpec& s) {
  std::vector<double> x(static_cast<std::size_t>(s.samples), 0.0);
  const double sigma = s.cycles / s.f0_hz / 2.0;
  auto burst = [&](double t0, double amp) {
    for (int i = 0; i < s.samples; ++i) {
      const double t = i / s.fs_hz - t0;
      if (std::abs(t) > 5 * sigma) continue;
      x[static_cast<std::size_t>(i)] +=
          amp * std::exp(-0.5 * t * t / (sigma * sigma)) * std::sin(2 * M_PI * s.f0_hz * t + s.phase_rad);
    }
  };
  for (int i = 0; i < 100; ++i) {  // ring-down, gone by 1 us
    x[static_cast<std::size_t>(i)] += 1.2 * std::exp(-i / 20.0) * std::sin(2 * M_PI * s.f0_hz * i / s.fs_hz);
  }
  if (s.interface_amp > 0) burst(s.delay_s, s.interface_amp);
  const double dt = 2.0 * s.thickness_mm * 1e-3 / s.speed_mps;
  double a = s.echo_amp;
  for (int k = 1; k < 500 && a > 1e-4; ++k) {
    const double jitter = s.jitter_quadratic_samples * k * k / s.fs_hz;
    burst(s.delay_s + k * dt + jitter, -a);  // steel/air: inverted
    a *= s.loss_per_trip;
  }
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> n(0.0, s.noise_std);
  std::vector<float> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = static_cast<float>(x[i] + n(rng));
  return out;
}

RawNdtReading reading(const ScanSpec& s, double t = 0.0) {
  RawNdtReading r;
  r.t_s = t;
  r.sample_rate_hz = s.fs_hz;
  r.samples = makeScan(s);
  return r;
}

std::unique_ptr<NdtSensor> make(ParamSet p = {}) {
  static plugin::Registry reg = [] {
    plugin::Registry r;
    aerondt_plugin_descriptor_ut_thickness()->register_components(&r);
    return r;
  }();
  return reg.create<NdtSensor>("ut_multi_echo", p);
}

TEST(UtMultiEcho, ThicknessWithinHundredthOfAMillimetre) {
  // Clean scans: the 0.01 mm budget is 0.34 samples of spacing at 100 MHz;
  // correlation peaks interpolate to ~0.01 sample, so this is not lenient.
  for (double d : {2.0, 3.0, 4.37, 7.5, 12.7, 25.0}) {
    for (double phase : {0.0, 1.1}) {
      for (double iface : {0.0, 0.6}) {
        ScanSpec s;
        s.thickness_mm = d;
        s.phase_rad = phase;
        s.interface_amp = iface;
        s.cycles = phase > 0 ? 2.0 : 1.5;
        auto sensor = make();
        const NdtMeasurement m = sensor->process(reading(s));
        ASSERT_TRUE(m.valid) << d << " mm: " << m.reason;
        EXPECT_NEAR(m.thickness_mm, d, 0.01) << d << " mm, phase " << phase << ", iface " << iface;
        EXPECT_GE(m.echo_count, 3);
        EXPECT_GT(m.quality, 0.5);
      }
    }
  }
}

TEST(UtMultiEcho, SpeedOfSoundIsConfigurable) {
  ScanSpec s;
  s.thickness_mm = 6.0;
  s.speed_mps = 6320.0;  // aluminium
  ParamSet p;
  p.set("speed_of_sound_mps", 6320.0);
  auto sensor = make(p);
  const NdtMeasurement m = sensor->process(reading(s));
  ASSERT_TRUE(m.valid) << m.reason;
  EXPECT_NEAR(m.thickness_mm, 6.0, 0.01);
  // The same scan read with steel's speed is off by the speed ratio.
  auto steel = make();
  EXPECT_NEAR(steel->process(reading(s)).thickness_mm, 6.0 * 5920.0 / 6320.0, 0.01);
}

TEST(UtMultiEcho, GoodAndStableAfterAWindowOfConsistentReadings) {
  auto sensor = make();  // window 5, tolerance 0.02 mm
  ScanSpec s;
  s.noise_std = 0.01;
  for (int k = 0; k < 4; ++k) {
    s.seed = 100 + k;
    const NdtMeasurement m = sensor->process(reading(s, 0.05 * k));
    EXPECT_TRUE(m.valid) << m.reason;
    EXPECT_FALSE(m.good_and_stable) << "reading " << k;
    EXPECT_NE(m.reason.find("filling window"), std::string::npos) << m.reason;
  }
  s.seed = 200;
  const NdtMeasurement m = sensor->process(reading(s, 0.2));
  EXPECT_TRUE(m.good_and_stable) << m.reason;
  EXPECT_NEAR(m.thickness_mm, 3.0, 0.01);
  sensor->reset();
  EXPECT_FALSE(sensor->process(reading(s, 0.25)).good_and_stable);
}

TEST(UtMultiEcho, InconsistentReadingsAreUnstable) {
  auto sensor = make();
  for (int k = 0; k < 10; ++k) {
    ScanSpec s;
    s.thickness_mm = (k % 2 == 0) ? 3.0 : 3.05;  // 0.05 mm jumps: probe rocking
    const NdtMeasurement m = sensor->process(reading(s, 0.05 * k));
    EXPECT_TRUE(m.valid);
    EXPECT_FALSE(m.good_and_stable) << "reading " << k;
    if (k >= 4) {
      EXPECT_NE(m.reason.find("unstable"), std::string::npos) << m.reason;
    }
  }
}

TEST(UtMultiEcho, WeakEchoesAreValidButNotGood) {
  auto sensor = make();
  ScanSpec s;
  s.echo_amp = 0.12;  // SNR ~ 12: measurable, below the good threshold of 20
  s.noise_std = 0.01;
  s.loss_per_trip = 0.9;
  for (int k = 0; k < 6; ++k) {
    s.seed = 300 + k;
    const NdtMeasurement m = sensor->process(reading(s, 0.05 * k));
    EXPECT_TRUE(m.valid) << m.reason;
    EXPECT_FALSE(m.good_and_stable);
    EXPECT_NE(m.reason.find("weak echoes"), std::string::npos) << m.reason;
  }
}

TEST(UtMultiEcho, RejectsNoContactNoiseTooFewAndIrregularEchoes) {
  auto sensor = make();
  ScanSpec s;
  // Air gap: only the ring-down and the interface echo.
  s.echo_amp = 0.0;
  NdtMeasurement m = sensor->process(reading(s));
  EXPECT_FALSE(m.valid);
  EXPECT_FALSE(m.reason.empty());
  // Buried in noise.
  s = ScanSpec{};
  s.noise_std = 0.5;
  m = sensor->process(reading(s));
  EXPECT_FALSE(m.valid);
  EXPECT_FALSE(m.good_and_stable);
  // Thick, lossy wall: two back-wall echoes above noise.
  s = ScanSpec{};
  s.thickness_mm = 20.0;
  s.loss_per_trip = 0.1;
  s.noise_std = 0.004;
  m = sensor->process(reading(s));
  EXPECT_FALSE(m.valid);
  EXPECT_NE(m.reason.find("too few echoes"), std::string::npos) << m.reason;
  // Not equally spaced (each trip 3 k^2 samples late: no single thickness).
  s = ScanSpec{};
  s.jitter_quadratic_samples = 3.0;
  m = sensor->process(reading(s));
  EXPECT_FALSE(m.valid) << m.thickness_mm;
  // Garbage input.
  RawNdtReading bad;
  bad.samples = {1.0f, std::nanf("")};
  EXPECT_FALSE(sensor->process(bad).valid);
  bad.samples.assign(4096, 0.0f);
  bad.samples[10] = std::nanf("");
  EXPECT_FALSE(sensor->process(bad).valid);
  bad.samples.assign(4096, 0.0f);
  bad.sample_rate_hz = 0.0;
  EXPECT_FALSE(sensor->process(bad).valid);
  bad.kind = "eddy-current";
  EXPECT_NE(sensor->process(bad).reason.find("unsupported"), std::string::npos);
}

TEST(UtMultiEcho, WithinTimeBudget) {
  auto sensor = make();
  ScanSpec s;
  s.thickness_mm = 2.0;  // the most echoes
  const RawNdtReading r = reading(s);
  (void)sensor->process(r);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 20; ++k) (void)sensor->process(r);
  const double per_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 20;
  // Interface budget 1 ms per A-scan; generous for a loaded CI machine.
  EXPECT_LT(per_ms, 5.0);
  std::printf("ut_multi_echo: %.3f ms per 4096-sample A-scan\n", per_ms);
}

}  // namespace
}  // namespace aerondt::ut_thickness
