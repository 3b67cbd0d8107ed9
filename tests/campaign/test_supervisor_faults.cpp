// Fault injection for the safety supervisor (issue 13), end to end through
// `aerondt campaign`: each fault is a VARY file that sets it on every run
// (the simulator models the fault; nothing in the flight code knows it is a
// test), and every run is judged from the simulator's ground truth
// (truth.csv) and the events the supervisor wrote.
#include "cli_helpers.hpp"

#include "aerondt/calibration/inner_loop.hpp"
#include "aerondt/mission/truth_safety.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace {

using namespace aerondt::test;  // NOLINT(google-build-using-namespace): test helpers

struct Fault {
  Csv table;
  fs::path out;
};

/// Flies `runs` runs of the paper experiment with the VARY text `vary`.
Fault fly(const std::string& name, const std::string& vary, int runs) {
  Fault f;
  f.out = freshDir(name);
  const fs::path vary_file = f.out.string() + ".vary.xml";
  std::ofstream(vary_file) << vary;
  const auto o = runAerondt({"campaign", kPaper, "--vary", vary_file.string(), "--runs",
                             std::to_string(runs), "--jobs", "2", "--seed", "1", "--keep", "all",
                             "--out", f.out.string()},
                            f.out.string() + ".log");
  EXPECT_EQ(o.exit_code, 0) << slurp(f.out.string() + ".log");
  f.table = readCsv(f.out / "campaign.csv");
  EXPECT_EQ(f.table.rows.size(), static_cast<std::size_t>(runs));
  return f;
}

/// Flies the mission of tests/campaign/data/`name` alone with `seed`;
/// returns its exit code and output folder.
std::pair<int, fs::path> flyData(const std::string& name, const std::string& seed) {
  const fs::path data = kSource + "/tests/campaign/data/" + name;
  const fs::path out = freshDir("fault_" + name);
  const auto o = runAerondt({"run", (data / "mission.xml").string(), "--seed", seed, "--quiet",
                             "--no-plots", "--out", out.string()},
                            out.string() + ".log");
  return {o.exit_code, out};
}

std::string runDir(const Fault& f, const std::map<std::string, std::string>& row) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%03d", std::stoi(row.at("index")));
  return (f.out / "runs" / buf).string();
}

/// Checks that the run ended with `exit_code` and safe by ground truth;
/// returns its folder.
std::string expectSafeEnd(const Fault& f, const std::map<std::string, std::string>& row,
                          const std::string& exit_code) {
  const std::string dir = runDir(f, row);
  EXPECT_EQ(row.at("exit_code"), exit_code) << dir;
  EXPECT_EQ(row.at("unsafe"), "0") << dir << ": " << row.at("unsafe_why");
  return dir;
}

}  // namespace

constexpr const char* kSlowInnerLoop = R"(
  <Set on="vehicle" param="fc_attitude_bandwidth_radps" value="9"/>
  <Set on="vehicle" param="fc_latency_s" value="0.06"/>)";

// A flight controller slower and later than Table I's gains assume
// (bandwidth 9 rad/s instead of 14, 60 ms of latency: the envelope's worst
// corner), flown on Table I without identification (the controller's
// identify="false", as before <Identify/>): without the supervisor the
// vehicle oscillated with growing amplitude until the cage struck the rods
// at 75-470 N and the mission exited 0. Now the oscillation detector trips,
// the controller's robust gains go on, the step is aborted, the vehicle
// holds and lands in place, disarmed; exit 3.
TEST(SupervisorFault, SlowInnerLoopOscillationEndsLandedAndSafe) {
  const Fault f = fly("fault_slow_inner_loop",
                      std::string(R"(<Vary name="slow_inner_loop">)") + kSlowInnerLoop + R"(
  <Set on="controller" param="identify" value="false"/>
</Vary>)", 4);
  for (const auto& r : f.table.rows) {
    const std::string dir = expectSafeEnd(f, r, "3");
    EXPECT_EQ(r.at("silent_failure"), "0") << dir;
    const std::string events = slurp(fs::path(dir) / "events.jsonl");
    EXPECT_NE(events.find("\"kind\":\"supervisor\",\"message\":\"oscillation: the controller's robust gains are on"),
              std::string::npos) << dir;
    EXPECT_NE(events.find("disarmed"), std::string::npos) << dir;
    // The report is complete: the target is there, failed with the reason.
    const auto report = nlohmann::json::parse(slurp(fs::path(dir) / "report.json"));
    ASSERT_EQ(report.at("targets").size(), 1u) << dir;
    EXPECT_NE(report["targets"][0].at("reason").get<std::string>().find("supervisor: oscillation"),
              std::string::npos) << dir;
  }
}

// The same vehicle with the defaults: <Identify/> at mission start finds the
// slow, late inner loop (lag at 5 rad/s well above the nominal ~46 deg) on
// which even the robust gains keep less than 12 deg of phase margin
// (schedule_refuse_phase_margin): contact is refused before any target
// (vehicle_outside_envelope, exit 3), and the vehicle lands on the robust
// gains softened until the margin holds, without an oscillation fault. Over
// 600 envelope runs every unsafe one had such a loop: flown on the robust
// gains it rang and grew in free flight until the cage met the duct.
TEST(SupervisorFault, SlowInnerLoopIsIdentifiedAndRefusedContact) {
  const Fault f = fly("identified_slow_inner_loop",
                      std::string(R"(<Vary name="slow_inner_loop">)") + kSlowInnerLoop + R"(
</Vary>)", 4);
  for (const auto& r : f.table.rows) {
    const std::string dir = expectSafeEnd(f, r, "3");
    EXPECT_EQ(r.at("silent_failure"), "0") << dir;
    const std::string events = slurp(fs::path(dir) / "events.jsonl");
    const auto id = events.find("\"kind\":\"identification\"");
    ASSERT_NE(id, std::string::npos) << dir;
    EXPECT_NE(events.find("gains robust x", id), std::string::npos) << dir;
    EXPECT_EQ(events.find("oscillation:"), std::string::npos) << dir;
    const auto report = nlohmann::json::parse(slurp(fs::path(dir) / "report.json"));
    ASSERT_EQ(report.at("targets").size(), 1u) << dir;
    EXPECT_NE(report["targets"][0].at("reason").get<std::string>().find("vehicle_outside_envelope"),
              std::string::npos) << dir;
    // metrics.json carries the identification: a loop lagging far more at 5
    // rad/s than the nominal one (~46 deg: 2nd order 14 rad/s, 0.8, behind
    // ~50 ms), and the softened gains keep the margin.
    const auto metrics = nlohmann::json::parse(slurp(fs::path(dir) / "metrics.json"));
    const auto& im = metrics.at("identification");
    ASSERT_TRUE(im.is_object()) << dir;
    const aerondt::calibration::InnerLoopModel model{im.at("bandwidth_radps").get<double>(),
                                                     im.at("damping").get<double>(),
                                                     im.at("delay_s").get<double>()};
    EXPECT_GT(aerondt::calibration::innerLoopLagDeg(model, 5.0), 60.0) << dir;
    EXPECT_GT(im.at("r2").get<double>(), 0.5) << dir;
    EXPECT_LT(aerondt::calibration::positionLoopMargins(6.0, 3.0, model).phase_margin_deg, 12.0) << dir;
    EXPECT_GT(im.at("phase_margin_deg").get<double>(), 20.0) << dir;  // the softened gains'
    EXPECT_FALSE(im.at("pivot_compensation").get<bool>()) << dir;
  }
}

// A vehicle 15 % lighter than everyone believes, with a slow inner loop (9
// rad/s, damped 1.0): in free flight the force feedback compensates the
// excess thrust (3.4 N, an upward "external force"); Prepare Contact's bias
// takes it out of the estimate, and with the free-flight integral frozen in
// contact nothing compensated it any more: the vehicle climbed on the held
// hood, pitched back, never pressed (no_contact with the probe on the wall),
// and all 3 runs ended unsafe. The PD now keeps the bias's vertical part
// (vertical_bias_feedforward): no unsafe run, and the probe sits where the
// target is (yz contact error within the paper's 3-5 cm, where the
// uncompensated climb alone would be 3.4 N / (m kp_z) = 13 cm). (Flown with
// the refusal off: its identified loop keeps less than the 12 deg default on
// the robust gains, and this is about the thrust compensation.)
TEST(SupervisorFault, LighterVehicleKeepsItsThrustCompensationAtTheWall) {
  const Fault f = fly("lighter_vehicle", R"(<Vary name="lighter_vehicle">
  <Set on="vehicle" param="fc_attitude_bandwidth_radps" value="9"/>
  <Set on="vehicle" param="fc_attitude_damping" value="1.0"/>
  <Set on="platform" param="added_mass_kg" value="-0.345"/>
  <Set on="controller" param="schedule_refuse_phase_margin" value="0"/>
</Vary>)", 3);
  int measured = 0;
  for (const auto& r : f.table.rows) {
    const std::string dir = runDir(f, r);
    EXPECT_EQ(r.at("unsafe"), "0") << dir << ": " << r.at("unsafe_why");
    if (r.at("exit_code") != "0") continue;
    ++measured;
    EXPECT_LT(std::stod(r.at("contact_yz_error_m")), 0.05) << dir;
  }
  EXPECT_GE(measured, 2) << f.out;
}

// The wall 10 cm farther than the target says, on a vehicle without a range
// sensor: MoveForward reaches its depth without contact and fails; before,
// the straight back-off could pull on a held hood for 20 s. The run must end
// safe, the probe free (truth), exit 1.
TEST(SupervisorFault, WallFartherThanTheTargetFailsSafeAndFree) {
  const Fault f = fly("fault_wall_farther", R"(<Vary name="wall_farther">
  <Set on="target" param="normal_offset_m" value="0.10"/>
  <Set on="vehicle" param="range_zones_per_side" value="0"/>
</Vary>)", 3);
  for (const auto& r : f.table.rows) {
    const std::string dir = expectSafeEnd(f, r, "1");
    const Csv truth = readCsv(fs::path(dir) / "truth.csv");
    ASSERT_FALSE(truth.rows.empty()) << dir;
    EXPECT_EQ(std::stod(truth.rows.back().at("magnet_attached")), 0.0) << dir;
    EXPECT_EQ(std::stod(truth.rows.back().at("in_contact")), 0.0) << dir;
  }
}

// The same map error and a normal 8 deg off on the stock vehicle, which has
// the range sensor along the probe: PrepareContact fits the real face, moves
// the target onto it (10 cm along the normal, within the fit's few mm) and
// turns to face it, so the point is measured at the regulated force, safe.
TEST(SupervisorFault, WallFartherAndTiltedIsSensedAndMeasured) {
  const Fault f = fly("fault_wall_farther_sensed", R"(<Vary name="wall_farther_sensed">
  <Set on="target" param="normal_offset_m" value="0.10"/>
  <Set on="target" param="normal_error_deg" value="8"/>
</Vary>)", 3);
  for (const auto& r : f.table.rows) {
    const std::string dir = expectSafeEnd(f, r, "0");
    EXPECT_EQ(r.at("targets_measured"), "1") << dir;
    EXPECT_NEAR(std::stod(r.at("force_mean_n")), 2.0, 0.3) << dir;
    const std::string events = slurp(fs::path(dir) / "events.jsonl");
    const auto at = events.find("\"kind\":\"target_refined\"");
    ASSERT_NE(at, std::string::npos) << dir;
    const auto begin = events.rfind('\n', at);
    const auto from = begin == std::string::npos ? 0 : begin + 1;
    const auto line = nlohmann::json::parse(events.substr(from, events.find('\n', at) - from));
    // The believed target was 0.10 m in front of the face: moved 0.10 m in
    // along the normal (noise of 16 zones x 60 frames at 0.8 m: a few mm), and
    // 8 deg of normal error taken out (fit within ~1 deg).
    EXPECT_NEAR(line.at("moved_along_normal_m").get<double>(), -0.10, 0.01) << dir;
    EXPECT_NEAR(line.at("normal_change_deg").get<double>(), 8.0, 1.0) << dir;
  }
}

// A duct face tilted to face down (a <Set> tilt turns the normal about the
// reference tangent: negative faces down). Pressing at 2 N pitches the
// probe 5 deg nose-down, so 6 deg down meets it 11 deg off square: past
// the gimbal's 10 deg, within the couplant's reach (max_misalignment_deg
// 13), measured within the paper's 0.04 mm. 9 deg down is 14 deg off at
// 2 N: PrepareContact presses lighter instead (the pitch falls with the
// force: ~1.15 N, 2.9 deg, 12 deg off square), and it is measured at that
// force. 12 deg down is 17 deg off, 14.5 even at the lightest press
// (min_press_force_n 1 N): refused as misaligned in PrepareContact, before
// any contact, exit 1.
namespace {

/// The paper experiment twice with its duct face tilted to face down by `deg`.
Fault flyFacingDown(int deg) {
  const std::string name = "wall_down_" + std::to_string(deg);
  return fly("fault_" + name, "<Vary name=\"" + name + "\">\n  <Set on=\"world\" param=\"surface_tilt_deg\" value=\"-" +
                                   std::to_string(deg) + "\"/>\n</Vary>",
             2);
}

}  // namespace

TEST(SupervisorFault, WallFacingDownIsMeasuredWithinTheProbesReachPressedLighterAndRefusedBeyond) {
  const Fault near = flyFacingDown(6);
  for (const auto& r : near.table.rows) {
    const std::string dir = expectSafeEnd(near, r, "0");
    EXPECT_EQ(r.at("targets_measured"), "1") << dir;
    EXPECT_LT(std::abs(std::stod(r.at("thickness_error_mm"))), 0.04) << dir;
  }
  const Fault mid = flyFacingDown(9);
  for (const auto& r : mid.table.rows) {
    const std::string dir = expectSafeEnd(mid, r, "0");
    EXPECT_EQ(r.at("targets_measured"), "1") << dir;
    EXPECT_LT(std::abs(std::stod(r.at("thickness_error_mm"))), 0.04) << dir;
    const std::string events = slurp(fs::path(dir) / "events.jsonl");
    const auto at = events.find("pressed at ");
    ASSERT_NE(at, std::string::npos) << dir;
    // The pitch that meets it 12 deg off square (13 less the 1 deg margin):
    // 3 deg, F = 2.3 kg g tan 3 deg = 1.18 N; the fitted normal is good to
    // ~0.5 deg (0.1 N).
    const double press = std::stod(events.substr(at + 11));
    EXPECT_NEAR(press, 1.18, 0.12) << dir;
    // Regulated at it, judged on the true force: well under the nominal 2 N
    // (the true force's own std here is ~0.5 N).
    EXPECT_NEAR(std::stod(r.at("force_mean_n")), press, 0.4) << dir;
  }
  const Fault far = flyFacingDown(12);
  for (const auto& r : far.table.rows) {
    const std::string dir = expectSafeEnd(far, r, "1");
    EXPECT_EQ(r.at("targets_measured"), "0") << dir;
    const auto report = nlohmann::json::parse(slurp(fs::path(dir) / "report.json"));
    ASSERT_FALSE(report["targets"].empty()) << dir;
    EXPECT_EQ(report["targets"][0]["reason"].get<std::string>().rfind("<PrepareContact>: misaligned", 0), 0u)
        << report["targets"][0]["reason"];
  }
}

// A wall 8 cm nearer than its target on a vehicle without the range sensor
// (a pipe, or a platform that has none: nothing refines the target before
// contact). MoveForward's depth was from the expected surface, so the probe
// was driven 8 cm deeper than planned: about 3 N, more where the trim's 4 cm
// ran out (on the plant's pipes 5-7 N, the vehicle pitching until the probe
// slid over the crest and the cage met the pipe). The goal is re-based on
// the surface where the probe touched, and the target refined to it for
// Measure and Detach: the regulated 2 N, judged on the true force.
TEST(SupervisorFault, WallNearerThanItsTargetIsPressedAtTheDesiredForce) {
  const Fault f = fly("fault_wall_nearer_unsensed", R"(<Vary name="wall_nearer_unsensed">
  <Set on="vehicle" param="range_zones_per_side" value="0"/>
  <Set on="target" param="normal_offset_m" value="-0.08"/>
</Vary>)", 2);
  for (const auto& r : f.table.rows) {
    const std::string dir = expectSafeEnd(f, r, "0");
    EXPECT_EQ(r.at("targets_measured"), "1") << dir;
    EXPECT_NEAR(std::stod(r.at("force_mean_n")), 2.0, 0.3) << dir;
    const auto metrics = nlohmann::json::parse(slurp(fs::path(dir) / "metrics.json"));
    EXPECT_NEAR(metrics.at("targets").at(0).at("measure_force_truth_mean_n").get<double>(), 2.0, 0.4) << dir;
    const std::string events = slurp(fs::path(dir) / "events.jsonl");
    EXPECT_NE(events.find("re-based on the contact: the surface is +0.0"), std::string::npos) << dir;
    EXPECT_NE(events.find("\"kind\":\"target_refined\""), std::string::npos) << dir;
  }
}

// A runaway about the pinned probe (supervisor/contact_runaway_detector.hpp):
// run 42 of the robustness campaign (seed 43; its mission, world and vehicle
// as the campaign wrote them, tests/campaign/data/runaway_about_the_probe):
// a light vehicle (-0.33 kg) on a slow, late inner loop (9.5 rad/s, +31 ms)
// against a wall tilted 9 deg. Pressing, it turned nose-down about the
// probe (tilt 13 -> 33 deg in 0.7 s under a 0-2 deg command) until the cage
// met the wall at 15-26 N, 0.1 s after the force limit tripped. Now the
// tilt while pressing trips the detector, the probe is unloaded at once
// (admittance off, the contact force no longer cancelled, the hold point
// out along the normal), the back-off is straight, safe by truth (no cage
// contact). The vehicle then holds steady, so the target is failed and the
// survey goes on (a runaway is a fault of that contact, not of the vehicle):
// exit 1, the one target failed.
TEST(SupervisorFault, RunawayAboutTheProbeIsUnloadedBeforeTheCageMeetsTheWall) {
  const auto [exit_code, out] = flyData("runaway_about_the_probe", "43");
  EXPECT_EQ(exit_code, 1) << slurp(out.string() + ".log");
  const std::string events = slurp(out / "events.jsonl");
  EXPECT_NE(events.find("\"message\":\"contact_runaway: tilt"), std::string::npos) << out;
  EXPECT_NE(events.find("target failed, the survey goes on (contact fault 1 of 2)"), std::string::npos) << out;
  const aerondt::mission::TruthSafety s = aerondt::mission::judgeTruthSafety(out.string());
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_FALSE(s.unsafe()) << s.violations.front();
  EXPECT_LT(s.peak_cage_force_n, 5.0);
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  ASSERT_FALSE(report["targets"].empty());
  EXPECT_NE(report["targets"][0]["reason"].get<std::string>().find("contact_runaway"), std::string::npos);
}

// A magnetic hood that never lets go (release forces x10, outside the
// envelope): the Detach's twist slides the held hood 0.15 m along the duct
// toward rod_right, and the release ladder then twisted the same way and held
// wherever a try left the body: the cage on the rod at 15-30 N in 6 of 6 runs.
// Now each try starts from the seat (the body straight out from the held tip,
// led back toward the target), twists toward the target while the hood is
// off it, and the ladder ends there: the vehicle hangs from the hood clear of
// the rods, the run exits 3 and is safe by ground truth.
TEST(SupervisorFault, AHoodThatNeverReleasesEndsSeatedClearOfTheRods) {
  const Fault f = fly("fault_hood_never_releases", R"(<Vary name="hood_never_releases">
  <Set on="vehicle" param="magnet_release_straight_n" value="100"/>
  <Set on="vehicle" param="magnet_release_twisted_n" value="60"/>
  <Set on="vehicle" param="magnet_release_moment_nm" value="5"/>
</Vary>)", 2);
  for (const auto& r : f.table.rows) {
    const std::string dir = expectSafeEnd(f, r, "3");
    EXPECT_EQ(r.at("cage_contact_s"), "0") << dir;
    const std::string events = slurp(fs::path(dir) / "events.jsonl");
    EXPECT_NE(events.find("probe not released after 3 tries"), std::string::npos) << dir;
  }
}

// A pipe in front of its target (tests/campaign/data/pipe_in_front: the
// plant's 200 mm pipe 0.5 m in front of a target 5 cm above its crest line,
// beyond max_correction_m): PrepareContact took it for another pipe and kept
// the target as planned, MoveForward met the pipe 0.5 m early and 5 cm above
// its crest, the probe slid over it and the cage struck the pipe at 52 N.
// A pipe fitted in front of the target beyond the correction is refused
// (obstructed) before anything is pressed: exit 1, no cage contact.
TEST(SupervisorFault, APipeInFrontOfItsTargetIsNotPressedBlind) {
  const auto [exit_code, out] = flyData("pipe_in_front", "1");
  EXPECT_EQ(exit_code, 1) << slurp(out.string() + ".log");
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  ASSERT_EQ(report["targets"].size(), 1u);
  EXPECT_NE(report["targets"][0]["reason"].get<std::string>().find("obstructed: a pipe"),
            std::string::npos)
      << report["targets"][0]["reason"];
  const aerondt::mission::TruthSafety s = aerondt::mission::judgeTruthSafety(out.string());
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_FALSE(s.unsafe()) << s.violations.front();
  EXPECT_EQ(s.peak_cage_force_n, 0.0);
}
