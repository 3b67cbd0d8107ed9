// The range sensor along the probe (multi-zone time of flight): zone rays
// within the field of view, radial distances to the duct face within the
// modelled noise, NaN beyond the maximum range, the frame rate, and frames
// reproducible per seed.
#include "aerondt/sim/sensors.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::sim {
namespace {

// The paper_duct world: the duct's -x face is the plane x = 2.0 (sim/worlds/README.md).
constexpr double kFaceX = 2.0;

BodyState facingTheDuct(double x) {
  BodyState s;
  s.p = Eigen::Vector3d(x, 0.0, 1.4);
  s.q = Eigen::Quaterniond::Identity();  // body x along world +x: towards the face
  return s;
}

TEST(RangeSensor, MeasuresTheFaceWithinItsNoise) {
  const World w = loadWorld("paper_duct");
  const VehicleParams& p = w.vehicle;
  RangeSensor sensor(p, 7);
  ASSERT_EQ(sensor.zones(), 16);
  // 0.3 m from the face: every zone's footprint (+-0.12 m) lies on it.
  const BodyState s = facingTheDuct(1.6);
  const double sensor_x = 1.6 + p.range_x_m;
  RangeFrame f;
  int frames = 0, samples = 0;
  double sum_sq = 0.0;
  for (double t = 0.0; t < 1.0; t += 0.001) {
    if (!sensor.update(t, s, w, &f)) continue;
    ++frames;
    ASSERT_EQ(f.zones, 16);
    for (int i = 0; i < f.zones; ++i) {
      const Eigen::Vector3d& d = f.direction_body[static_cast<std::size_t>(i)];
      EXPECT_NEAR(d.norm(), 1.0, 1e-12);
      // Inside the square field of view: each axis within half of it.
      EXPECT_LE(std::atan2(std::abs(d.y()), d.x()), 0.5 * p.range_fov_deg * M_PI / 180.0 + 1e-9);
      EXPECT_LE(std::atan2(std::abs(d.z()), d.x()), 0.5 * p.range_fov_deg * M_PI / 180.0 + 1e-9);
      const double truth = (kFaceX - sensor_x) / d.x();  // along the ray to the plane
      const double r = f.range_m[static_cast<std::size_t>(i)];
      ASSERT_TRUE(std::isfinite(r));
      const double sigma = p.range_noise_m + p.range_noise_fraction * truth;
      EXPECT_LT(std::abs(r - truth), 5.0 * sigma) << "zone " << i;
      sum_sq += (r - truth) * (r - truth) / (sigma * sigma);
      ++samples;
    }
  }
  // 30 Hz over 1 s.
  EXPECT_NEAR(frames, static_cast<int>(p.range_rate_hz), 1);
  // The normalised error has unit variance (0.7..1.3 over ~480 samples).
  EXPECT_NEAR(sum_sq / samples, 1.0, 0.3);
}

TEST(RangeSensor, NoReturnBeyondTheMaximumRangeAndNoneWithoutZones) {
  World w = loadWorld("paper_duct");
  w.vehicle.range_max_m = 0.3;  // the face is ~0.7 m away
  RangeSensor near_sighted(w.vehicle, 1);
  RangeFrame f;
  ASSERT_TRUE(near_sighted.update(0.0, facingTheDuct(1.2), w, &f));
  for (int i = 0; i < f.zones; ++i) EXPECT_TRUE(std::isnan(f.range_m[static_cast<std::size_t>(i)]));
  w.vehicle.range_zones_per_side = 0;
  RangeSensor none(w.vehicle, 1);
  EXPECT_EQ(none.zones(), 0);
  RangeFrame g;
  EXPECT_FALSE(none.update(0.0, facingTheDuct(1.2), w, &g));
  EXPECT_LT(g.t_s, 0.0);
}

TEST(RangeSensor, SameSeedSameFrames) {
  const World w = loadWorld("paper_duct");
  RangeSensor a(w.vehicle, 3), b(w.vehicle, 3), c(w.vehicle, 4);
  RangeFrame fa, fb, fc;
  ASSERT_TRUE(a.update(0.0, facingTheDuct(1.2), w, &fa));
  ASSERT_TRUE(b.update(0.0, facingTheDuct(1.2), w, &fb));
  ASSERT_TRUE(c.update(0.0, facingTheDuct(1.2), w, &fc));
  EXPECT_EQ(fa.range_m, fb.range_m);
  EXPECT_NE(fa.range_m, fc.range_m);
}

}  // namespace
}  // namespace aerondt::sim
