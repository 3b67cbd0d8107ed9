// Helpers shared by the simulator tests: a world with just a floor and an
// optional wall, and a simple test-only position hold (PD + integral) that
// plays the outer controller through the Setpoint interface.
#pragma once

#include "aerondt/sim/simulator.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <string>

namespace aerondt::sim::test {

inline World wallWorld(bool ferromagnetic = true, double thickness_mm = 6.0, double v = 5920.0,
                       bool disturb = false, const std::string& extra = "") {
  std::string xml = R"(<world name="test">
  <materials>
    <material name="steel" wall_thickness_mm=")" + std::to_string(thickness_mm) +
                    R"(" speed_of_sound_mps=")" + std::to_string(v) + R"(" ferromagnetic=")" +
                    (ferromagnetic ? "true" : "false") + R"(" friction="0.4"/>
    <material name="floor" wall_thickness_mm="200" speed_of_sound_mps="4000" ferromagnetic="false"/>
  </materials>
  <plane name="floor" point="0 0 0" normal="0 0 1" material="floor"/>
  <plane name="wall" point="2 0 0" normal="-1 0 0" material="steel"/>
)" + extra;
  if (disturb) {
    xml += R"(<disturbance><gusts speed_std_mps="0.2" time_constant_s="1"/>
      <turbulence force_std_n="0.3" decay_length_m="0.4"/></disturbance>)";
  }
  xml += "</world>";
  return loadWorldFromString(xml, "test_world.xml");
}

/// Test-only outer loop: PD + integral on position from ground truth, plus a
/// feed-forward force, expressed as the Eq. (5) thrust acceleration.
struct PositionHold {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_ff_n = Eigen::Vector3d::Zero();  ///< extra force to apply
  double yaw_rate = 0.0;
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  Eigen::Vector3d kp = Eigen::Vector3d::Constant(6.0);
  Eigen::Vector3d kd = Eigen::Vector3d::Constant(4.0);
  Eigen::Vector3d ki = Eigen::Vector3d::Constant(2.0);
  bool integrate = true;
  /// Leaves axis i to the feed-forward force only (no position feedback).
  void freeAxis(int i) { kp(i) = 0; ki(i) = 0; kd(i) = 2.0; }

  Setpoint compute(const Simulator& sim, double dt) {
    const GroundTruth g = sim.groundTruth();
    const Eigen::Vector3d e = target - g.pose.position;
    if (integrate) integral += e * dt;
    const double m = sim.params().mass_kg;
    Setpoint sp;
    sp.t_s = sim.time();
    sp.thrust_acceleration_world = kp.cwiseProduct(e) - kd.cwiseProduct(g.twist.linear_world) +
                                   ki.cwiseProduct(integral) +
                                   Eigen::Vector3d(0, 0, kGravity) + force_ff_n / m;
    sp.yaw_rate_radps = yaw_rate;
    return sp;
  }
};

/// Runs `sim` for duration_s with the controller commanding at 200 Hz.
template <class Ctrl>
void fly(Simulator& sim, Ctrl& ctrl, double duration_s) {
  const double t_end = sim.time() + duration_s;
  while (sim.time() < t_end - 1e-9) {
    sim.command(ctrl.compute(sim, 0.005));
    sim.advanceTo(sim.time() + 0.005);
  }
}

}  // namespace aerondt::sim::test
