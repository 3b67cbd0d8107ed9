// Eq. (3) least squares on synthetic hovers: known c_f, small attitude
// wobble, rotor-speed noise, 0..400 g added masses.
#include "aerondt/calibration/thrust.hpp"
#include "aerondt/core/types.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace aerondt::calibration {
namespace {

/// A hover of `n` samples: attitude tilted by up to ~2 deg, rotor speeds that
/// balance the weight along body z (each rotor a different share, as a real
/// vehicle trimming a CoG offset), plus white noise on every speed.
std::vector<HoverSample> hover(double mass_kg, double cf, double noise_radps, int n,
                               std::mt19937& rng) {
  std::normal_distribution<double> tilt(0.0, 0.02), noise(0.0, noise_radps);
  const std::array<double, 4> share = {0.26, 0.24, 0.255, 0.245};
  std::vector<HoverSample> out;
  for (int k = 0; k < n; ++k) {
    HoverSample s;
    s.mass_kg = mass_kg;
    s.attitude = Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()) *
                 Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitY());
    // Hover: thrust along body z balances the weight's component on it.
    const double thrust = mass_kg * kGravity / (s.attitude * Eigen::Vector3d::UnitZ()).z();
    for (std::size_t i = 0; i < 4; ++i) {
      s.rotor_speed_radps[i] = std::sqrt(share[i] * thrust / cf) + noise(rng);
    }
    out.push_back(s);
  }
  return out;
}

TEST(ThrustCalibration, RecoversCoefficientWithinOnePercent) {
  const double cf = 8.5e-6;
  std::mt19937 rng(11);
  std::vector<ThrustPair> pairs;
  for (double added : {0.0, 0.1, 0.2, 0.3, 0.4}) {
    ThrustPair p;
    ASSERT_TRUE(averagePair(hover(2.3 + added, cf, 5.0, 750, rng), p));
    pairs.push_back(p);
  }
  const ThrustCalibration r = estimateThrustCoefficient(pairs);
  ASSERT_TRUE(r.ok()) << r.status.reason();
  // Noise of 5 rad/s on ~850 rad/s averaged over 750 samples: ~0.03% per
  // pair; the tilt's horizontal thrust is not balanced in this synthetic hover
  // (~0.04% of |b|). 1% is the paper-level requirement, 0.2% what the model gives.
  EXPECT_NEAR(r.thrust_coefficient / cf, 1.0, 0.002);
  EXPECT_LT(r.relative_residual, 0.005);
  EXPECT_EQ(r.pairs, 5u);
}

TEST(ThrustCalibration, ExactOnNoiseFreeData) {
  const double cf = 1.2e-5;
  std::mt19937 rng(5);
  std::vector<ThrustPair> pairs;
  for (double m : {1.0, 1.5}) {
    for (const HoverSample& s : hover(m, cf, 0.0, 1, rng)) {
      HoverSample level = s;
      level.attitude = Eigen::Quaterniond::Identity();
      const double w = std::sqrt(m * kGravity / (4 * cf));
      level.rotor_speed_radps = {w, w, w, w};
      pairs.push_back(pairOf(level));
    }
  }
  const ThrustCalibration r = estimateThrustCoefficient(pairs);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.thrust_coefficient, cf, 1e-12 * cf);
  EXPECT_NEAR(r.residual_rms_n, 0.0, 1e-9);
}

TEST(ThrustCalibration, BadDataIsAValue) {
  EXPECT_FALSE(estimateThrustCoefficient({}).ok());
  ThrustPair zero;
  zero.weight_n = Eigen::Vector3d(0, 0, 20);
  EXPECT_FALSE(estimateThrustCoefficient({zero}).ok());
  ThrustPair nan = zero;
  nan.rotor_term = Eigen::Vector3d(0, 0, std::nan(""));
  EXPECT_FALSE(estimateThrustCoefficient({nan}).ok());
  ThrustPair upside = zero;
  upside.rotor_term = Eigen::Vector3d(0, 0, -1e6);
  EXPECT_FALSE(estimateThrustCoefficient({upside}).ok());
  ThrustPair out;
  EXPECT_FALSE(averagePair({}, out));
}

}  // namespace
}  // namespace aerondt::calibration
