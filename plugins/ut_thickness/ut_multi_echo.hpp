// NdtSensor "ut_multi_echo": A-scan -> thickness by multiple-echo timing
// (echo_analysis.hpp) -> good-and-stable verdict (stability_filter.hpp).
#pragma once

#include "echo_analysis.hpp"
#include "stability_filter.hpp"

#include "aerondt/core/params.hpp"
#include "aerondt/interfaces/ndt_sensor.hpp"

#include <vector>

namespace aerondt::ut_thickness {

struct SensorConfig {
  EchoConfig echo;
  StabilityConfig stability;
  double good_snr = 20.0;  ///< first back-wall echo / noise for a "good" reading
};

[[nodiscard]] std::vector<ParamDecl> declarations();
[[nodiscard]] SensorConfig fromParamSet(const ParamSet& p);

class UtMultiEcho final : public NdtSensor {
 public:
  explicit UtMultiEcho(const SensorConfig& cfg);
  void reset() override { stability_.reset(); }
  [[nodiscard]] NdtMeasurement process(const RawNdtReading& raw) override;
  [[nodiscard]] const EchoAnalysis& lastAnalysis() const { return last_; }

 private:
  SensorConfig cfg_;
  EchoAnalyzer analyzer_;
  StabilityFilter stability_;
  EchoAnalysis last_;
};

}  // namespace aerondt::ut_thickness
