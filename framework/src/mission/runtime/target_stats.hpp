// Per-target figures gathered while the steps run (the report row): force
// along the normal and tangent-plane probe error during Measure, the share of
// good-and-stable readings, the truth thickness under the probe. Fed at the
// step rate; no allocation.
#pragma once

#include "aerondt/interfaces/ndt_sensor.hpp"
#include "aerondt/mission/vehicle_runtime.hpp"

#include <cmath>
#include <limits>

namespace aerondt::mission::detail {

class TargetStats {
 public:
  void reset(double t_s);
  /// One sample while a target is set. `measuring`: the Measure state.
  void sample(bool measuring, double force_normal_n, double force_norm_n, double tangent_error_m,
              const GroundTruth* truth);
  /// One processed NDT reading during Measure.
  void ndtReading(bool good_and_stable);
  void measurement(const NdtMeasurement& m);
  [[nodiscard]] TargetSummary summary(double t_end_s) const;

 private:
  double start_s_ = 0.0;
  long n_ = 0;
  double f_sum_ = 0.0, f_sq_ = 0.0, yz_sum_ = 0.0;
  double max_force_ = 0.0;
  long truth_n_ = 0;
  double truth_sum_ = 0.0;
  long readings_ = 0, good_ = 0;
  bool measured_ = false;
  double thickness_mm_ = 0.0, quality_ = 0.0;
};

}  // namespace aerondt::mission::detail
