// The robustness envelope's corners (missions/campaigns/robustness.xml) of
// what the controller cannot know: the inner loop's bandwidth (9 / 25 rad/s)
// and damping (0.6 / 1.0), its latency (+0 / +60 ms over the nominal 20) and
// the mass (-15 / +15 %), each corner flown once through `aerondt campaign`
// with everything else nominal. Every corner must end safe by ground truth
// (truth.csv), never silently (the slowest, least damped, latest and lightest
// corner was skipped as unsafe until the contact re-based on the touch and
// the runaway unload: measured now), with the identification's outcome in the
// events; whether it measures is the controller's figure (2026-12-17: 20 of
// the 32 runs of seeds 1-2), not this test's.
#include "cli_helpers.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <tuple>

namespace {

using namespace aerondt::test;  // NOLINT(google-build-using-namespace): test helpers

using Corner = std::tuple<double, double, double, double>;  // bw, damping, latency, mass

class EnvelopeCorner : public ::testing::TestWithParam<Corner> {};

TEST_P(EnvelopeCorner, EndsSafeAndSaysWhatItIdentified) {
  const auto [bw, zeta, latency, mass] = GetParam();
  const std::string name = fmt::format("corner_{:g}_{:g}_{:g}_{:g}", bw, zeta, latency, mass);
  const fs::path out = freshDir(name);
  const fs::path vary = out.string() + ".vary.xml";
  std::ofstream(vary) << fmt::format(R"(<Vary name="{}">
  <Set on="vehicle" param="fc_attitude_bandwidth_radps" value="{}"/>
  <Set on="vehicle" param="fc_attitude_damping" value="{}"/>
  <Set on="vehicle" param="fc_latency_s" value="{}"/>
  <Set on="platform" param="added_mass_kg" value="{}"/>
</Vary>)", name, bw, zeta, latency, mass);
  const auto o = runAerondt({"campaign", kPaper, "--vary", vary.string(), "--runs", "1", "--jobs",
                             "1", "--seed", "1", "--keep", "all", "--out", out.string()},
                            out.string() + ".log");
  ASSERT_EQ(o.exit_code, 0) << slurp(out.string() + ".log");
  const Csv table = readCsv(out / "campaign.csv");
  ASSERT_EQ(table.rows.size(), 1u);
  const auto& r = table.rows.front();
  const fs::path dir = out / "runs" / "000";
  EXPECT_EQ(r.at("unsafe"), "0") << dir << ": " << r.at("unsafe_why");
  EXPECT_EQ(r.at("silent_failure"), "0") << dir;
  // Measured (0), or a target failed with a reason (1), or a guard stopped
  // it safely (3); nothing else.
  EXPECT_TRUE(r.at("exit_code") == "0" || r.at("exit_code") == "1" || r.at("exit_code") == "3")
      << dir << ": exit " << r.at("exit_code");
  // Identified, or the excitation cut short because the vehicle rang (the
  // light, underdamped corners on the robust gains): then no model, and the
  // controller stays on its robust gains. Either way it says so.
  const std::string events = slurp(dir / "events.jsonl");
  EXPECT_TRUE(events.find("\"kind\":\"identification\",\"message\":\"inner loop ") != std::string::npos ||
              events.find("\"kind\":\"identification\",\"message\":\"no model: ") != std::string::npos)
      << dir;
  const auto report = nlohmann::json::parse(slurp(dir / "report.json"));
  ASSERT_EQ(report.at("targets").size(), 1u) << dir;
  const auto& t = report["targets"][0];
  if (t.at("status") != "measured") EXPECT_FALSE(t.at("reason").get<std::string>().empty()) << dir;
}

INSTANTIATE_TEST_SUITE_P(Corners, EnvelopeCorner,
                         ::testing::Combine(::testing::Values(9.0, 25.0), ::testing::Values(0.6, 1.0),
                                            ::testing::Values(0.02, 0.08),
                                            ::testing::Values(-0.345, 0.345)));

}  // namespace
