// Plugin entry: ultrasonic thickness by multiple-echo timing.
#include "ut_multi_echo.hpp"

#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"

#include <memory>

namespace {

void registerAll(aerondt::plugin::Registry& r) {
  r.add<aerondt::NdtSensor>(
      "ut_multi_echo",
      "Wall thickness from raw A-scans by multiple back-wall echo timing (cross-correlation, "
      "sub-sample interpolation, least squares), with a good-and-stable filter.",
      aerondt::ut_thickness::declarations(),
      [](const aerondt::ParamSet& p) -> std::unique_ptr<aerondt::NdtSensor> {
        return std::make_unique<aerondt::ut_thickness::UtMultiEcho>(
            aerondt::ut_thickness::fromParamSet(p));
      });
}

}  // namespace

AERONDT_PLUGIN(ut_thickness, "0.1.0", "NdtSensor", registerAll)
