// The manual-pilot-like baseline (pd_baseline: the same PD without admittance
// and without force feed-forward) flies the same mission and seed as the
// paper's controller. Measured on the simulator: with Table I the PD's own
// stiffness against a wall (m Kp_x = 32.2 N/m) is nearly the admittance's
// (K_x = 30 N/m), so for a well-mapped target both settle at about the same
// force (RMS deviation from 2 N within ~10 % of each other, printed below).
// What admittance buys is the paper's argument for it: the reference yields
// to the contact, so the vehicle tracks it, while the PD-only baseline holds
// a reference 6 cm inside the wall and fights it for the whole contact. That
// is asserted: the x tracking RMSE of the procedure (the contact axis).
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerondt::test {
namespace {

double forceRms(const mission::ExperimentMetrics& m) {
  const double d = m.measure_force_mean_n - 2.0;
  return std::sqrt(m.measure_force_std_n * m.measure_force_std_n + d * d);
}

TEST(ScenarioPdBaseline, AdmittanceTracksWhereThePdBaselineFightsTheWall) {
  ScenarioOptions a;
  a.name = "compare_admittance";
  ScenarioOptions b = a;
  b.name = "compare_pd_baseline";
  b.controller = "pd_baseline";
  const ScenarioResult ra = runInspection(a);
  const ScenarioResult rb = runInspection(b);
  std::printf("admittance:\n%spd_baseline:\n%s", describe(ra).c_str(), describe(rb).c_str());
  std::printf("force RMS deviation from 2 N: admittance %.3f N, pd_baseline %.3f N\n",
              forceRms(ra.metrics), forceRms(rb.metrics));
  ASSERT_TRUE(ra.metrics.ok() && rb.metrics.ok());
  ASSERT_TRUE(ra.summary.measured);
  // Contact axis tracking: the baseline's p_r - p during contact is the full
  // goal depth (force_n / (m Kp_x) = 6 cm), the admittance's a few mm; over
  // the ~44 s procedure that is a factor > 2 in RMSE (measured 0.062 vs 0.023 m).
  EXPECT_GT(rb.metrics.rmse_m.x(), 2.0 * ra.metrics.rmse_m.x());
  // The baseline still must not be unsafe: it ends off the wall.
  EXPECT_FALSE(rb.final_truth.magnet_attached);
}

}  // namespace
}  // namespace aerondt::test
