// A probe that runs dry: each lift-off leaves part of the couplant film on the
// wall (couplant_detach_keep 0.3 in sim/vehicles/elios3.xml), so a contact
// that bounces in turbulence soon presses a dry face. Here the film is thin
// from the start (0.002 ml against the 0.05 ml that gives 63 % coupling): the
// coupling is ~0.12 at full press, the first back-wall echo's SNR ~10, under
// the gauge's 20. Measure doses again once the probe has been pressed for
// recouple_after_s without a good reading, and measures; without the second
// dose it runs out of time (unstable_measurement, weak echoes).
#include "scenario.hpp"

#include <gtest/gtest.h>

namespace aerondt::test {
namespace {

ScenarioOptions dryProbe(const std::string& name) {
  ScenarioOptions opt;
  opt.name = name;
  opt.step_params["Measure"]["couplant_ml"] = 0.002;
  opt.step_params["Measure"]["timeout_s"] = 9.0;
  return opt;
}

TEST(ScenarioDryProbe, PressedWithoutAGoodEchoTheProbeIsCoupledAgain) {
  const ScenarioResult r = runInspection(dryProbe("dry_probe_recouple"));
  std::printf("%s", describe(r).c_str());
  ASSERT_TRUE(r.allSucceeded()) << describe(r);
  EXPECT_TRUE(hasEvent(r, "ml again (1 of 5)")) << describe(r);
  // One dose restores the film (0.35 ml is 7x the 63 % film): no second one.
  EXPECT_FALSE(hasEvent(r, "ml again (2 of 5)")) << describe(r);
  EXPECT_NEAR(r.metrics.thickness_mm, r.metrics.thickness_truth_mm, 0.04);
}

TEST(ScenarioDryProbe, WithoutASecondDoseTheDryProbeTimesOut) {
  ScenarioOptions opt = dryProbe("dry_probe_no_recouple");
  opt.step_params["Measure"]["recouple_ml"] = 0.0;
  const ScenarioResult r = runInspection(opt);
  const StepRecord* f = r.failed();
  ASSERT_NE(f, nullptr) << describe(r);
  EXPECT_EQ(f->element, "Measure");
  const std::string why = f->result.status.toString();
  EXPECT_NE(why.find("unstable_measurement"), std::string::npos) << why;
  EXPECT_NE(why.find("weak echoes"), std::string::npos) << why;
  EXPECT_FALSE(hasEvent(r, "ml again"));
}

}  // namespace
}  // namespace aerondt::test
