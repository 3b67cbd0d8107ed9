// PrepareContact's surface fit (surface_sensing.hpp): a plane recovered from
// noisy range returns within the noise's statistical bound, returns from
// behind the target (a wall beyond a duct's edge) outvoted by the zones on
// the face, and a fit refused when the returns do not span a plane.
#include "surface_sensing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace aerondt::mission::detail {
namespace {

/// A 4x4-zone frame (45 deg field of view) from a sensor at the origin,
/// level, looking along +x: each zone's ray direction and the range
/// `range_along(d)` gives for it (NaN: no return), plus Gaussian noise.
RangeFrame frameOf(const std::function<double(const Eigen::Vector3d&)>& range_along, double noise_m,
                   std::mt19937& rng) {
  RangeFrame f;
  f.t_s = 0.0;
  f.zones = 16;
  f.origin_body = Eigen::Vector3d::Zero();
  std::normal_distribution<double> g(0.0, noise_m);
  const double half = std::tan(22.5 * M_PI / 180.0);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const auto k = static_cast<std::size_t>(r * 4 + c);
      const Eigen::Vector3d d =
          Eigen::Vector3d(1.0, half * (2.0 * (c + 0.5) / 4 - 1.0), half * (2.0 * (r + 0.5) / 4 - 1.0))
              .normalized();
      f.direction_body[k] = d;
      f.range_m[k] = range_along(d) + g(rng);
    }
  }
  return f;
}

/// The frame onto the plane n.(p - q) = 0; zones beyond `edge_y` see a wall
/// `behind_m` farther instead.
RangeFrame frameOnPlane(const Eigen::Vector3d& q, const Eigen::Vector3d& n, double noise_m,
                        std::mt19937& rng, double edge_y = 1e9, double behind_m = 0.0) {
  return frameOf(
      [&](const Eigen::Vector3d& d) {
        double t = n.dot(q) / n.dot(d);  // sensor at the origin
        if ((t * d).y() > edge_y) t += behind_m / d.x();
        return t;
      },
      noise_m, rng);
}

TEST(SurfaceSensing, RecoversATiltedPlaneWithinTheNoiseBound) {
  std::mt19937 rng(5);
  const Eigen::Vector3d n = Eigen::Vector3d(-1.0, 0.15, 0.1).normalized();  // ~10 deg off -x
  const Eigen::Vector3d q(0.8, 0.0, 0.0);
  SurfaceSensing s;
  for (int k = 0; k < 60; ++k) {
    RangeFrame f = frameOnPlane(q, n, 0.011, rng);  // VL53L5CX class at 0.8 m
    f.t_s = k / 30.0;
    s.add(f, Pose{}, 4.0);
  }
  EXPECT_EQ(s.frames(), 60);
  const SurfaceFit fit = s.fit(q, 0.5);
  ASSERT_TRUE(fit.valid) << fit.why;
  // 960 returns over +-0.3 m: the normal's error ~ sigma / (sqrt(N) * spread)
  // = 0.011 / (31 * 0.2) = 0.1 deg; the distance ~ sigma / sqrt(N) = 0.4 mm.
  const double angle_deg = std::acos(std::clamp(fit.normal.dot(n), -1.0, 1.0)) * 180.0 / M_PI;
  EXPECT_LT(angle_deg, 0.5);
  EXPECT_LT(std::abs((fit.point - q).dot(n)), 0.002);
  EXPECT_NEAR(fit.rms_m, 0.011, 0.002);
  // Outward: towards the sensor at the origin.
  EXPECT_GT(fit.normal.dot(-fit.point), 0.0);
}

TEST(SurfaceSensing, ReturnsFromBehindTheEdgeAreNotThePlane) {
  std::mt19937 rng(6);
  const Eigen::Vector3d n(-1.0, 0.0, 0.0);
  const Eigen::Vector3d q(0.8, 0.0, 0.0);
  SurfaceSensing s;
  for (int k = 0; k < 30; ++k) {
    // The duct face ends at y = 0.2: the outer zone column sees a wall 1 m behind.
    RangeFrame f = frameOnPlane(q, n, 0.005, rng, 0.2, 1.0);
    f.t_s = k / 30.0;
    s.add(f, Pose{}, 4.0);
  }
  const SurfaceFit fit = s.fit(q, 2.0);  // radius wide enough to include the wall
  ASSERT_TRUE(fit.valid) << fit.why;
  EXPECT_LT(fit.inliers, fit.returns);
  EXPECT_GT(fit.normal.dot(Eigen::Vector3d(-1, 0, 0)), std::cos(0.5 * M_PI / 180.0));
  EXPECT_LT(std::abs(fit.point.x() - 0.8), 0.002);
}

TEST(SurfaceSensing, RefusesTooFewOrCollinearReturns) {
  SurfaceSensing s;
  EXPECT_FALSE(s.fit(Eigen::Vector3d(1, 0, 0), 1.0).valid);  // nothing yet
  RangeFrame f;
  f.t_s = 0.0;
  f.zones = 3;
  for (int i = 0; i < 3; ++i) {
    f.direction_body[static_cast<std::size_t>(i)] = Eigen::Vector3d(1.0, 0.1 * (i - 1), 0.0).normalized();
    f.range_m[static_cast<std::size_t>(i)] = 1.0;
  }
  s.add(f, Pose{}, 4.0);
  const SurfaceFit fit = s.fit(Eigen::Vector3d(1, 0, 0), 1.0);
  EXPECT_FALSE(fit.valid);  // three points on one line: no plane
  EXPECT_FALSE(fit.why.empty());
  // The same frame again (same time stamp) is not counted twice.
  s.add(f, Pose{}, 4.0);
  EXPECT_EQ(s.frames(), 1);
}

}  // namespace
}  // namespace aerondt::mission::detail

namespace aerondt::mission::detail {
namespace {

/// The frame onto a horizontal pipe along y of `radius` with its axis
/// through `center`; zones that miss it return nothing.
RangeFrame frameOnPipe(const Eigen::Vector3d& center, double radius, double noise_m, std::mt19937& rng) {
  return frameOf(
      [&](const Eigen::Vector3d& d) {
        // |(t d - center) x e_y| = radius in the x-z plane: a quadratic in t
        const Eigen::Vector2d dd(d.x(), d.z()), cc(center.x(), center.z());
        const double a = dd.squaredNorm(), b = -2.0 * dd.dot(cc), cq = cc.squaredNorm() - radius * radius;
        const double disc = b * b - 4 * a * cq;
        return disc < 0 ? std::nan("") : (-b - std::sqrt(disc)) / (2 * a);
      },
      noise_m, rng);
}

// A pipe of 0.2 m radius whose axis is 0.12 m nearer and 0.04 m higher than
// believed (the envelope's map error along the normal and across): the
// zone means on it (two rows of the 4x4 grid at 0.55 m) give the axis back
// within a few mm; the mirror solution (the axis in front of the returns)
// is not taken.
TEST(SurfaceSensing, FitsAPipesAxisAlongTheNormalAndAcross) {
  std::mt19937 rng(3);
  const Eigen::Vector3d truth(0.75, 0.0, 0.04);           // axis point, radius 0.2: front at x 0.55
  const Eigen::Vector3d believed(0.87, 0.0, 0.0);          // axis as the target says
  const Eigen::Vector3d target = believed - Eigen::Vector3d(0.2, 0, 0);  // its front, normal -x
  SurfaceSensing s;
  for (int k = 0; k < 60; ++k) {
    RangeFrame f = frameOnPipe(truth, 0.2, 0.008, rng);
    f.t_s = k / 30.0;
    s.add(f, Pose{}, 4.0);
  }
  const CylinderFit fit = s.fitCylinder(target, believed, Eigen::Vector3d::UnitY(), 0.2, 0.35);
  ASSERT_TRUE(fit.valid) << fit.why;
  EXPECT_TRUE(fit.across_observed);
  // 60 frames average the 8 mm noise to ~1 mm per zone mean
  EXPECT_NEAR(fit.shift.x(), -0.12, 0.005);
  EXPECT_NEAR(fit.shift.z(), 0.04, 0.01);
  EXPECT_NEAR(fit.shift.y(), 0.0, 1e-9);  // along the axis: nothing to fit
  EXPECT_LT(fit.rms_m, 0.005);
}

// A small pipe (0.1 m radius) seen by one row of zones only: the depth is
// fitted for the believed height, the height is left as believed.
TEST(SurfaceSensing, OneRowOnAPipeFixesItsDepthOnly) {
  std::mt19937 rng(4);
  const Eigen::Vector3d truth(0.6, 0.0, 0.05);  // a 0.1 m pipe: only the upper middle row hits it
  const Eigen::Vector3d believed(0.7, 0.0, 0.05);
  SurfaceSensing s;
  for (int k = 0; k < 60; ++k) {
    RangeFrame f = frameOnPipe(truth, 0.1, 0.005, rng);
    f.t_s = k / 30.0;
    s.add(f, Pose{}, 4.0);
  }
  const CylinderFit fit = s.fitCylinder(believed - Eigen::Vector3d(0.1, 0, 0), believed, Eigen::Vector3d::UnitY(), 0.1, 0.35);
  ASSERT_TRUE(fit.valid) << fit.why;
  EXPECT_FALSE(fit.across_observed);
  EXPECT_NEAR(fit.shift.x(), -0.10, 0.005);
  EXPECT_NEAR(fit.shift.z(), 0.0, 1e-9);
}

// The same thin pipe 4 cm higher than believed, swept as PrepareContact
// does when one row sees it: frames from the sensor 6 cm up and 6 cm down
// too, each stop its own group (a zone's returns from different heights lie
// round the pipe's face, their mean inside it). Two rows now meet the pipe:
// its height is fixed as well as its depth.
TEST(SurfaceSensing, ASweepAcrossAThinPipeFixesItsHeight) {
  std::mt19937 rng(5);
  const Eigen::Vector3d truth(0.6, 0.0, 0.09);
  const Eigen::Vector3d believed(0.7, 0.0, 0.05);
  SurfaceSensing s;
  int k = 0;
  for (int group = 0; group < SurfaceSensing::kGroups; ++group) {
    const double z = group == 0 ? 0.0 : (group == 1 ? 0.06 : -0.06);
    Pose at;
    at.position = Eigen::Vector3d(0, 0, z);
    for (int i = 0; i < 20; ++i, ++k) {
      RangeFrame f = frameOnPipe(truth - at.position, 0.1, 0.005, rng);
      f.t_s = k / 30.0;
      s.add(f, at, 4.0, group);
    }
  }
  const CylinderFit fit = s.fitCylinder(believed - Eigen::Vector3d(0.1, 0, 0), believed, Eigen::Vector3d::UnitY(), 0.1, 0.35);
  ASSERT_TRUE(fit.valid) << fit.why;
  EXPECT_TRUE(fit.across_observed);
  EXPECT_NEAR(fit.shift.x(), -0.10, 0.01);
  EXPECT_NEAR(fit.shift.z(), 0.04, 0.01);
}

}  // namespace
}  // namespace aerondt::mission::detail
