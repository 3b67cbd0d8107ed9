// A soft probe mount (half the nominal 250 N/m) pressed at 4 N: the mount is
// compressed to its 3 cm stroke, and unloading at the start of Detach lets
// it extend again while the magnetic hood still holds the tip, which moves
// the odometry tip (the uncompressed one, 0.27 m ahead of the body) out by as
// much with no force left. Detach judges the release from where the tip
// touched and at twice the stroke (release_distance_m 0.06): the release it
// reports must be one in the ground truth, and the vehicle must end at the
// standoff with no cage contact. On this calm nominal flight the twist pries
// the hood off before either matters (the old 3 cm passes too); the false
// releases it guards against came with the odometry drift and turbulence of
// the envelope (plant campaign seeds 306 and 503), judged there.
#include "scenario.hpp"

#include "aerondt/sim/world.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace aerondt::test {
namespace {

TEST(ScenarioSoftMountDetach, AnExtendingMountIsNoRelease) {
  ScenarioOptions opt;
  opt.name = "soft_mount_detach";
  opt.edit_world = [](sim::World& w) { w.vehicle.probe_stiffness_npm = 125.0; };
  opt.step_params["MoveForward"]["force_n"] = 4.0;
  opt.step_params["MoveForward"]["mount_stiffness_npm"] = 125.0;
  const ScenarioResult r = runInspection(opt);
  std::printf("%s", describe(r).c_str());
  ASSERT_TRUE(r.allSucceeded()) << describe(r);
  // The hood held and was pried off: a pull above min_hold_pull_n (4 N)
  // before the release, not "no magnetic hold".
  EXPECT_FALSE(hasEvent(r, "no magnetic hold")) << describe(r);
  EXPECT_FALSE(r.cage_collision);
  EXPECT_FALSE(r.final_truth.magnet_attached);
  EXPECT_GT(r.final_tip_distance_m, 0.3);
  // When Detach said "released", truth.csv has the hood off the surface.
  double t_release = -1.0;
  std::ifstream ev(r.out_dir + "/events.jsonl");
  for (std::string line; std::getline(ev, line);) {
    const auto e = nlohmann::json::parse(line, nullptr, false);
    if (e.is_object() && e.value("kind", "") == "released") t_release = e.value("t_s", -1.0);
  }
  ASSERT_GT(t_release, 0.0);
  std::ifstream truth(r.out_dir + "/truth.csv");
  std::string header;
  ASSERT_TRUE(std::getline(truth, header));
  int col = 0, magnet = -1;
  std::stringstream hs(header);
  for (std::string name; std::getline(hs, name, ','); ++col) {
    if (name == "magnet_attached") magnet = col;
  }
  ASSERT_GE(magnet, 0);
  bool checked = false;
  for (std::string line; std::getline(truth, line);) {
    std::stringstream ls(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (static_cast<int>(cells.size()) <= magnet || std::stod(cells[0]) < t_release) continue;
    EXPECT_EQ(cells[static_cast<std::size_t>(magnet)], "0") << "hood still on at the release, t " << cells[0];
    checked = true;
    break;
  }
  EXPECT_TRUE(checked);
}

}  // namespace
}  // namespace aerondt::test
