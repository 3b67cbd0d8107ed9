// EchoGapSensor: thickness from the time between the first two back-wall
// echoes of an A-scan (pulse-echo: d = c * dt / 2). A minimal NdtSensor to
// show a downstream plugin; real gating is in the in-tree UT plugin.
#pragma once

#include <aerondt/interfaces/ndt_sensor.hpp>

namespace downstream {

class EchoGapSensor final : public aerondt::NdtSensor {
 public:
  EchoGapSensor(double sound_speed_mps, double threshold, double dead_time_s);
  void reset() override {}
  [[nodiscard]] aerondt::NdtMeasurement process(const aerondt::RawNdtReading& raw) override;

 private:
  double c_mps_;
  double threshold_;
  double dead_time_s_;
};

}  // namespace downstream
