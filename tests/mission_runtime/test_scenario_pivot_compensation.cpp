// The pivot compensation on the paper's experiment: what it buys and how much
// a wrong inner-loop model costs.
//
// Without it the vehicle, pinned at the probe tip by the hood, rocks about
// the tip (its pitch and height are one rotation with 7.7x the free-flight
// pitch inertia): the wall turbulence's vertical part alone moves the pitch
// by ~10 mrad, i.e. the pressing thrust's horizontal part by ~0.2 N, and the
// force std comes to 0.28-0.34 N on seeds 1-3. With it the inner loop turns
// the vehicle as in free flight: 0.13-0.17 N. Both figures are measured on
// the same seed here, so the test shows the mechanism, not a tuning.
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace aerondt::test {
namespace {

mission::ExperimentMetrics fly(const std::string& name, ParamSet p, unsigned seed = 1) {
  ScenarioOptions opt;
  opt.name = name;
  opt.seed = seed;
  opt.controller_params = std::move(p);
  const ScenarioResult r = runInspection(opt);
  std::printf("%s: force %.3f +- %.3f N (true contact std %.3f), yz %.4f m, rmse %.4f %.4f %.4f m\n",
              name.c_str(), r.metrics.measure_force_mean_n, r.metrics.measure_force_std_n,
              r.metrics.measure_force_truth_std_n, r.metrics.contact_yz_error_m,
              r.metrics.rmse_m.x(), r.metrics.rmse_m.y(), r.metrics.rmse_m.z());
  EXPECT_TRUE(r.allSucceeded()) << describe(r);
  EXPECT_FALSE(r.cage_collision);
  return r.metrics;
}

TEST(ScenarioPivotCompensation, SteadiesTheContactForce) {
  ParamSet off;
  off.set("pivot_compensation", 0.0);
  const auto without = fly("pivot_off", off);
  const auto with = fly("pivot_on", ParamSet{});
  // The estimate (what the paper plots) and the true contact force both
  // steady; the mean is where the admittance puts it either way.
  EXPECT_LT(with.measure_force_std_n, 0.7 * without.measure_force_std_n);
  EXPECT_LT(with.measure_force_truth_std_n, 0.9 * without.measure_force_truth_std_n);
  EXPECT_NEAR(with.measure_force_mean_n, 2.0, 0.15);
  EXPECT_NEAR(without.measure_force_mean_n, 2.0, 0.15);
  EXPECT_LT(with.contact_yz_error_m, 0.03);
}

TEST(ScenarioPivotCompensation, ToleratesAWrongInnerLoopModel) {
  // The simulated inner loop is 14 rad/s, damping 0.8. Assumed 30 % slower
  // or faster, or with the damping 25 % off, the compensation still more
  // than halves the rocking: the force std stays under the 0.2 N target.
  for (const auto& [name, value] : {std::pair{"inner_loop_bandwidth", 10.0},
                                    {"inner_loop_bandwidth", 18.0},
                                    {"inner_loop_damping", 0.6},
                                    {"inner_loop_damping", 1.0}}) {
    ParamSet p;
    p.set(name, value);
    const auto m = fly(std::string(name) + "_" + std::to_string(value), p);
    EXPECT_LT(m.measure_force_std_n, 0.2) << name << " = " << value;
    EXPECT_LT(m.contact_yz_error_m, 0.03) << name << " = " << value;
  }
}

}  // namespace
}  // namespace aerondt::test
