// Minimum-snap trajectories: interpolation, continuity up to snap (and, as the
// optimality condition of the snap functional, up to the 6th derivative at
// free inner waypoints), limits, rescaling, yaw, and bad input.
#include "aerondt/trajectory/min_snap.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::trajectory {
namespace {

std::vector<Waypoint> zigzag() {
  std::vector<Waypoint> w(4);
  w[0].position = {0, 0, 1};
  w[1].position = {1.0, 0.5, 1.2};
  w[1].yaw_rad = 0.5;
  w[2].position = {2.0, -0.3, 1.0};
  w[2].yaw_rad = 1.0;
  w[3].position = {2.5, 0.2, 1.5};
  w[3].yaw_rad = 0.2;
  return w;
}

std::vector<double> boundaries(const MinSnapResult& r) {
  std::vector<double> b;
  double t = 0.0;
  for (std::size_t i = 0; i + 1 < r.segment_times_s.size(); ++i) {
    t += r.segment_times_s[i];
    b.push_back(t);
  }
  return b;
}

TEST(MinSnap, PassesThroughWaypointsRestToRest) {
  const auto w = zigzag();
  const MinSnapResult r = generateMinSnap(w);
  ASSERT_TRUE(r.ok()) << r.status.reason();
  ASSERT_EQ(r.segment_times_s.size(), 3u);
  const auto& p = r.polynomial;
  double t = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Eigen::Vector4d x = p.evaluate(t, 0);
    EXPECT_NEAR((x.head<3>() - w[i].position).norm(), 0.0, 1e-9) << "waypoint " << i;
    EXPECT_NEAR(x(3), w[i].yaw_rad, 1e-9) << "waypoint " << i;
    if (i < r.segment_times_s.size()) t += r.segment_times_s[i];
  }
  for (int d = 1; d <= 3; ++d) {
    EXPECT_LT(p.evaluate(0.0, d).norm(), 1e-9) << "start derivative " << d;
    EXPECT_LT(p.evaluate(p.duration_s(), d).norm(), 1e-9) << "end derivative " << d;
  }
  // Sampled at 50 Hz, ending exactly at the last waypoint.
  EXPECT_DOUBLE_EQ(r.trajectory.dt_s, 0.02);
  EXPECT_NEAR(r.trajectory.duration_s(), p.duration_s(), 1e-9);
  EXPECT_NEAR((r.trajectory.samples.back().position - w.back().position).norm(), 0.0, 1e-9);
  EXPECT_LT(r.trajectory.samples.back().velocity.norm(), 1e-9);
}

TEST(MinSnap, ContinuousUpToSnapAndOptimalityCondition) {
  const MinSnapResult r = generateMinSnap(zigzag());
  ASSERT_TRUE(r.ok()) << r.status.reason();
  const auto& p = r.polynomial;
  for (double tb : boundaries(r)) {
    // Derivatives 0..4 are shared by construction; 5 and 6 are continuous only
    // if the free derivatives are the true minimizer (Euler-Lagrange condition
    // of the snap functional: the optimum is C^6 at position-only waypoints).
    for (int d = 0; d <= 6; ++d) {
      const Eigen::Vector4d left = p.evaluate(tb, d);
      const Eigen::Vector4d right = p.evaluate(tb + 1e-10, d);
      const double scale = 1.0 + left.norm();
      EXPECT_LT((left - right).norm() / scale, 1e-5) << "derivative " << d << " at t=" << tb;
    }
    // The 7th is generically discontinuous: proves the evaluation switches segments.
  }
}

TEST(MinSnap, LimitsRespectedAndBinding) {
  MinSnapOptions o;  // Table I: 0.5 m/s, 0.25 m/s^2
  const MinSnapResult r = generateMinSnap(zigzag(), o);
  ASSERT_TRUE(r.ok()) << r.status.reason();
  double vmax = 0.0, amax = 0.0;
  for (const auto& s : r.trajectory.samples) {
    vmax = std::max(vmax, s.velocity.norm());
    amax = std::max(amax, s.acceleration.norm());
  }
  EXPECT_LE(vmax, o.max_vel_mps + 1e-9);
  EXPECT_LE(amax, o.max_acc_mps2 + 1e-9);
  EXPECT_LE(r.max_speed_mps, o.max_vel_mps * 1.0001);
  EXPECT_LE(r.max_acc_mps2, o.max_acc_mps2 * 1.0001);
  // Not needlessly slow: one limit is within 6% of binding (rescale target 0.95..1,
  // plus the rounding of the duration to whole 20 ms samples).
  const double ratio = std::max(r.max_speed_mps / o.max_vel_mps,
                                std::sqrt(r.max_acc_mps2 / o.max_acc_mps2));
  EXPECT_GT(ratio, 0.94);
  // Sampled velocity is the derivative of sampled position (finite difference).
  for (std::size_t k = 1; k + 1 < r.trajectory.samples.size(); ++k) {
    const auto& a = r.trajectory.samples[k - 1];
    const auto& b = r.trajectory.samples[k + 1];
    const Eigen::Vector3d fd = (b.position - a.position) / (2 * r.trajectory.dt_s);
    // Central difference error ~ dt^2/6 * jerk; jerk < 1 m/s^3 here.
    EXPECT_LT((fd - r.trajectory.samples[k].velocity).norm(), 1e-3);
  }
}

TEST(MinSnap, RescalesWhenInitialAllocationViolates) {
  // Trapezoidal allocation is too aggressive for a polynomial (peak speed of a
  // rest-to-rest degree-9 segment is ~2.5x the mean), so the first solve
  // violates and the times must be stretched.
  std::vector<Waypoint> w(2);
  w[1].position = {3.0, 0, 0};
  MinSnapOptions o;
  o.max_vel_mps = 0.3;
  o.max_acc_mps2 = 0.1;
  const MinSnapResult r = generateMinSnap(w, o);
  ASSERT_TRUE(r.ok()) << r.status.reason();
  EXPECT_GE(r.rescale_iterations, 1);
  EXPECT_LE(r.max_speed_mps, 0.3 * 1.0001);
  EXPECT_LE(r.max_acc_mps2, 0.1 * 1.0001);
  EXPECT_GT(r.trajectory.duration_s(), 3.0 / 0.3 + 0.3 / 0.1);  // slower than a trapezoid
}

TEST(MinSnap, YawTakesTheShortWayWithinRateLimit) {
  std::vector<Waypoint> w(2);
  w[0].yaw_rad = 3.0;
  w[1].position = {0.2, 0, 0};
  w[1].yaw_rad = -3.0;  // 0.283 rad away across +-pi
  MinSnapOptions o;
  o.max_yaw_rate_radps = 0.1;
  const MinSnapResult r = generateMinSnap(w, o);
  ASSERT_TRUE(r.ok()) << r.status.reason();
  const double dyaw = 2 * M_PI - 6.0;
  EXPECT_NEAR(r.polynomial.evaluate(r.polynomial.duration_s(), 0)(3), 3.0 + dyaw, 1e-9);
  EXPECT_NEAR(std::remainder(r.trajectory.samples.back().yaw_rad - (-3.0), 2 * M_PI), 0.0, 1e-9);
  EXPECT_LE(r.max_yaw_rate_radps, 0.1 * 1.0001);
  // Yaw is the binding limit here: a 0.28 rad turn at 0.1 rad/s takes > 2.8 s,
  // while 0.2 m alone would take ~2 s.
  EXPECT_GT(r.max_yaw_rate_radps, 0.094);
  for (const auto& s : r.trajectory.samples) {
    EXPECT_LE(std::abs(s.yaw_rate_radps), 0.1 * 1.0001);
    EXPECT_GE(s.yaw_rate_radps, -1e-9);  // monotone, the short (positive) way
  }
}

TEST(MinSnap, FixedInnerVelocityIsHonoured) {
  auto w = zigzag();
  w[1].velocity = Eigen::Vector3d(0.2, 0.0, 0.0);
  const MinSnapResult r = generateMinSnap(w);
  ASSERT_TRUE(r.ok()) << r.status.reason();
  const double t1 = r.segment_times_s[0];
  EXPECT_NEAR((r.polynomial.evaluate(t1, 1).head<3>() - *w[1].velocity).norm(), 0.0, 1e-9);
  EXPECT_LE(r.max_speed_mps, 0.5 * 1.0001);
}

TEST(MinSnap, DuplicatesMergedAndDegenerateHold) {
  auto w = zigzag();
  w.insert(w.begin() + 1, w[0]);
  const MinSnapResult r = generateMinSnap(w);
  ASSERT_TRUE(r.ok()) << r.status.reason();
  EXPECT_EQ(r.segment_times_s.size(), 3u);

  std::vector<Waypoint> same(3);
  const MinSnapResult h = generateMinSnap(same);
  ASSERT_TRUE(h.ok()) << h.status.reason();
  EXPECT_EQ(h.trajectory.samples.size(), 1u);
}

TEST(MinSnap, BadInputIsAValueNotACrash) {
  EXPECT_FALSE(generateMinSnap({}).ok());
  EXPECT_FALSE(generateMinSnap(std::vector<Waypoint>(1)).ok());
  auto w = zigzag();
  w[2].position.x() = std::nan("");
  const MinSnapResult r = generateMinSnap(w);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status.reason().find("waypoint 2"), std::string::npos) << r.status.reason();
  MinSnapOptions o;
  o.max_vel_mps = 0.0;
  EXPECT_FALSE(generateMinSnap(zigzag(), o).ok());
  std::vector<Waypoint> far(2);
  far[1].position = {1e5, 0, 0};  // would take ~55 h at 0.5 m/s
  const MinSnapResult f = generateMinSnap(far);
  EXPECT_FALSE(f.ok());
  EXPECT_FALSE(f.status.reason().empty());
}

}  // namespace
}  // namespace aerondt::trajectory
