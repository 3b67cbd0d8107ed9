// The plugin's entry point: one AERONDT_PLUGIN line and a register function
// that declares each component's parameters, each bound to the field it sets.
#include "echo_gap_sensor.hpp"

#include <aerondt/core/param_bindings.hpp>
#include <aerondt/plugin/abi.hpp>
#include <aerondt/plugin/registry.hpp>

#include <memory>

namespace {

struct EchoGapConfig {
  double sound_speed_mps, threshold, dead_time_s;
};

aerondt::ParamBindings<EchoGapConfig> echoGapParams() {
  using C = EchoGapConfig;
  aerondt::ParamBindings<C> b;
  b.real("sound_speed_mps", &C::sound_speed_mps, 5920.0, "m/s", "Longitudinal sound speed (steel)",
         100.0, 20000.0)
      .real("threshold", &C::threshold, 0.2, "", "Echo detection threshold (amplitude)", 0.0)
      .real("dead_time_s", &C::dead_time_s, 0.5e-6, "s", "Ignored time after a detection", 0.0);
  return b;
}

void registerAll(aerondt::plugin::Registry& r) {
  r.add<aerondt::NdtSensor>(
      "EchoGapSensor", "Thickness from the gap between the first two echoes (d = c dt / 2)",
      echoGapParams().declarations(), [](const aerondt::ParamSet& p) {
        const EchoGapConfig c = echoGapParams().read(p);
        return std::make_unique<downstream::EchoGapSensor>(c.sound_speed_mps, c.threshold,
                                                           c.dead_time_s);
      });
}

}  // namespace

AERONDT_PLUGIN(downstream_example, "1.0.0", "NdtSensor", registerAll)
