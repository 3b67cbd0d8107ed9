// The plugin's entry point: one AERONDT_PLUGIN line and a register function
// that declares each component's parameters.
#include "echo_gap_sensor.hpp"

#include <aerondt/plugin/abi.hpp>
#include <aerondt/plugin/registry.hpp>

#include <memory>

namespace {
void registerAll(aerondt::plugin::Registry& r) {
  using aerondt::ParamDecl;
  r.add<aerondt::NdtSensor>(
      "EchoGapSensor", "Thickness from the gap between the first two echoes (d = c dt / 2)",
      {ParamDecl::real("sound_speed_mps", 5920.0, "m/s", "Longitudinal sound speed (steel)", 100.0,
                       20000.0),
       ParamDecl::real("threshold", 0.2, "", "Echo detection threshold (amplitude)", 0.0),
       ParamDecl::real("dead_time_s", 0.5e-6, "s", "Ignored time after a detection", 0.0)},
      [](const aerondt::ParamSet& p) {
        return std::make_unique<downstream::EchoGapSensor>(
            p.real("sound_speed_mps"), p.real("threshold"), p.real("dead_time_s"));
      });
}
}  // namespace

AERONDT_PLUGIN(downstream_example, "1.0.0", "NdtSensor", registerAll)
