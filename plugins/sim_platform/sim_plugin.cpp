// Registers the simulated vehicle as Platform "sim". Parameters: see
// aerondt::sim::SimPlatform::platformParams() (world is required).
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "aerondt/sim/sim_platform.hpp"

namespace {
void registerSim(aerondt::plugin::Registry& r) {
  r.add<aerondt::Platform>(
      "sim",
      "Simulated Elios-3-class vehicle with UT payload in a world file: 1 kHz physics, "
      "inner-loop flight controller, SLAM/IMU/rotor sensors, cage/probe/magnet contact, A-scans",
      aerondt::sim::SimPlatform::platformParams(),
      [](const aerondt::ParamSet& p) -> std::unique_ptr<aerondt::Platform> {
        return aerondt::sim::SimPlatform::fromParams(p);
      });
}
}  // namespace

AERONDT_PLUGIN(sim, "0.1.0", "Platform", registerSim)
