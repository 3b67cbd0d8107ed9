// Admittance filter (Eq. 4): steady-state offset F/K per axis, step response
// equal to the continuous second-order model at the sample instants (exact
// ZOH discretization), the safety bound, and reset.
#include "admittance_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::contact_controller {
namespace {

/// Step response of m x'' + c x' + k x = F (underdamped), x(0) = x'(0) = 0.
double stepResponse(double m, double c, double k, double F, double t) {
  const double wn = std::sqrt(k / m);
  const double zeta = c / (2.0 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return F / k *
         (1.0 - std::exp(-zeta * wn * t) *
                    (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t)));
}

TEST(AdmittanceFilter, SteadyStateOffsetIsForceOverStiffness) {
  AdmittanceFilter f;  // Table I: M 0.5, D 7.5, K (30, 30, 100), 50 Hz
  const Eigen::Vector3d F(-2.0, 0.5, 1.0);
  for (int k = 0; k < 500; ++k) f.update(F);  // 10 s
  const Eigen::Vector3d expected = F.cwiseQuotient(Eigen::Vector3d(30, 30, 100));
  EXPECT_NEAR((f.offset() - expected).norm(), 0.0, 1e-9);
  EXPECT_NEAR(f.offsetRate().norm(), 0.0, 1e-9);
  EXPECT_NEAR(f.offsetAcceleration().norm(), 0.0, 1e-8);
}

TEST(AdmittanceFilter, StepResponseMatchesSecondOrderModel) {
  AdmittanceConfig c;
  c.mass_kg = Eigen::Vector3d(0.5, 1.0, 0.5);
  c.damping_nspm = Eigen::Vector3d(7.5, 3.0, 7.5);
  c.stiffness_npm = Eigen::Vector3d(30, 40, 100);  // zeta 0.97, 0.24, 0.53
  AdmittanceFilter f;
  f.configure(c);
  const Eigen::Vector3d F(2.0, 2.0, 2.0);
  double overshoot_y = 0.0;
  for (int k = 1; k <= 200; ++k) {
    f.update(F);
    const double t = k * c.dt_s;
    for (int i = 0; i < 3; ++i) {
      const double x = stepResponse(c.mass_kg(i), c.damping_nspm(i), c.stiffness_npm(i), F(i), t);
      // Exact discretization: equal to the continuous solution up to rounding
      // of the matrix exponential (Pade, ~1e-15 relative).
      ASSERT_NEAR(f.offset()(i), x, 1e-10) << "axis " << i << " t=" << t;
    }
    overshoot_y = std::max(overshoot_y, f.offset().y() / (F.y() / c.stiffness_npm.y()) - 1.0);
  }
  // The lightly damped axis really oscillates: overshoot exp(-pi zeta / sqrt(1-zeta^2)).
  const double zeta = 3.0 / (2.0 * std::sqrt(40.0));
  EXPECT_NEAR(overshoot_y, std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), 0.02);
}

TEST(AdmittanceFilter, OffsetBoundedAndResettable) {
  AdmittanceConfig c;
  c.max_offset_m = 0.05;
  AdmittanceFilter f;
  f.configure(c);
  for (int k = 0; k < 500; ++k) f.update(Eigen::Vector3d(10.0, 0, 0));  // F/K = 0.33 m
  EXPECT_NEAR(f.offset().x(), 0.05, 1e-12);
  f.update(Eigen::Vector3d(std::nan(""), 0, 0));  // ignored
  EXPECT_TRUE(f.offset().allFinite());
  f.reset();
  EXPECT_EQ(f.offset(), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace aerondt::contact_controller
