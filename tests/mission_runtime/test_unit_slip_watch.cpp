// SlipWatch: tangential drift of the low-passed probe tip from where it touched.
#include "slip_watch.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::mission::detail {
namespace {

const Eigen::Vector3d kNormal(-1, 0, 0);  // a wall facing -x

TEST(SlipWatch, PressingAlongTheNormalIsNoSlip) {
  SlipWatch w;
  w.start(Eigen::Vector3d(2, 0, 1), kNormal, 0.0);
  double s = 0.0;
  for (int i = 1; i <= 400; ++i) s = w.update(Eigen::Vector3d(2.0 + 0.03, 0, 1), 0.005 * i);
  EXPECT_LT(s, 1e-12);  // 3 cm deeper (the mount compressing): tangentially still
}

TEST(SlipWatch, SlideIsSeenThroughTheLowPass) {
  SlipWatch w;
  w.start(Eigen::Vector3d(2, 0, 1), kNormal, 0.0);
  // A 5 cm step down the surface: 1 - 1/e of it after one time constant.
  double s = 0.0;
  const int n = static_cast<int>(SlipWatch::kTimeConstantS / 0.005);
  for (int i = 1; i <= n; ++i) s = w.update(Eigen::Vector3d(2, 0, 0.95), 0.005 * i);
  EXPECT_NEAR(s, 0.05 * (1.0 - std::exp(-1.0)), 1e-4);
  for (int i = n + 1; i <= 10 * n; ++i) s = w.update(Eigen::Vector3d(2, 0, 0.95), 0.005 * i);
  EXPECT_NEAR(s, 0.05, 1e-5);
  EXPECT_DOUBLE_EQ(w.slip_m(), s);
}

TEST(SlipWatch, NoiseAroundTheSpotStaysSmall) {
  // +-1.5 cm of odometry jitter at 20 Hz: the low-pass keeps it near zero.
  SlipWatch w;
  w.start(Eigen::Vector3d(2, 0, 1), kNormal, 0.0);
  double worst = 0.0;
  for (int i = 1; i <= 2000; ++i) {
    const double j = (i / 10) % 2 == 0 ? 0.015 : -0.015;
    worst = std::max(worst, w.update(Eigen::Vector3d(2, j, 1 - j), 0.005 * i));
  }
  EXPECT_LT(worst, 0.01);
}

TEST(SlipWatch, APressIsMeasuredOnlyWhileItLasts) {
  SlipWatch w;
  w.start(Eigen::Vector3d(2, 0, 1), kNormal, 0.0);
  const Eigen::Vector3d aside(2, 0.05, 1);  // 5 cm along the surface
  double t = 0.0;
  auto tick = [&](double f) { return w.press(aside, t += 0.005, f, 0.3, 1.0); };
  for (int i = 0; i < 100; ++i) (void)tick(2.0);  // pressed, sliding: seen
  EXPECT_GT(w.slip_m(), 0.03);
  EXPECT_EQ(tick(0.1), 0.0);   // lifted (bounced off): no slip while off
  EXPECT_FALSE(w.retouched());
  EXPECT_EQ(tick(0.8), 0.0);   // not yet pressed again (below touch_n)
  EXPECT_NEAR(tick(1.5), 0.0, 1e-12);  // touched again: measured from here
  EXPECT_TRUE(w.retouched());
  for (int i = 0; i < 100; ++i) (void)tick(2.0);
  EXPECT_FALSE(w.retouched());
  EXPECT_LT(w.slip_m(), 1e-12);  // has stayed where it landed
}

TEST(SlipWatch, ASlideTowardItsSeatIsNoSlipOneAwayFromBothIs) {
  // Touched 4 cm below the target (the height loop sagging at touch-down),
  // then dragged up onto it: 4 cm from where it touched, 0 from its seat.
  const Eigen::Vector3d touched(2, 0, 0.96), seat(2, 0, 1.0);
  const auto slideTo = [&](const Eigen::Vector3d& to, bool seated) {
    SlipWatch w;
    w.start(touched, kNormal, 0.0);
    if (seated) w.seatAt(seat);
    double s = 0.0;
    for (int i = 1; i <= 1000; ++i) s = w.update(to, 0.005 * i);
    return s;
  };
  EXPECT_NEAR(slideTo(Eigen::Vector3d(2, 0, 1.0), false), 0.04, 1e-4);
  EXPECT_NEAR(slideTo(Eigen::Vector3d(2, 0, 1.0), true), 0.0, 1e-4);
  // Past the seat by 1 cm: 1 cm of slip.
  EXPECT_NEAR(slideTo(Eigen::Vector3d(2, 0, 1.01), true), 0.01, 1e-4);
  // Sideways 5 cm: away from both (6.4 cm from the seat, 5 from the touch).
  EXPECT_NEAR(slideTo(Eigen::Vector3d(2, 0.05, 0.96), true), 0.05, 1e-4);
}

TEST(SlipWatch, InactiveOrBadInputsReportNothingNew) {
  SlipWatch w;
  EXPECT_FALSE(w.active());
  EXPECT_EQ(w.update(Eigen::Vector3d(5, 5, 5), 1.0), 0.0);
  w.start(Eigen::Vector3d(2, 0, 1), Eigen::Vector3d::Zero(), 0.0);  // no normal
  EXPECT_FALSE(w.active());
  w.start(Eigen::Vector3d(2, 0, 1), kNormal, 0.0);
  (void)w.update(Eigen::Vector3d(2, 0.1, 1), 0.5);
  const double before = w.slip_m();
  EXPECT_EQ(w.update(Eigen::Vector3d(std::nan(""), 0, 1), 0.6), before);
}

}  // namespace
}  // namespace aerondt::mission::detail
