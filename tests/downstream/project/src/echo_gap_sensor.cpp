#include "echo_gap_sensor.hpp"

#include <cmath>
#include <cstddef>

namespace downstream {

EchoGapSensor::EchoGapSensor(double sound_speed_mps, double threshold, double dead_time_s)
    : c_mps_(sound_speed_mps), threshold_(threshold), dead_time_s_(dead_time_s) {}

aerondt::NdtMeasurement EchoGapSensor::process(const aerondt::RawNdtReading& raw) {
  aerondt::NdtMeasurement m;
  m.t_s = raw.t_s;
  if (raw.sample_rate_hz <= 0.0 || raw.samples.empty()) {
    m.reason = "empty reading";
    return m;
  }
  // First sample over the threshold after the dead time, then the next one
  // after a further dead time (the echo ring-down).
  const auto dead = static_cast<std::size_t>(dead_time_s_ * raw.sample_rate_hz);
  std::size_t first = 0;
  std::size_t i = dead;
  for (; i < raw.samples.size(); ++i) {
    if (std::abs(raw.samples[i]) > threshold_) break;
  }
  first = i;
  for (i = first + dead; i < raw.samples.size(); ++i) {
    if (std::abs(raw.samples[i]) > threshold_) break;
  }
  if (first >= raw.samples.size() || i >= raw.samples.size()) {
    m.reason = "fewer than two echoes";
    return m;
  }
  const double dt_s = static_cast<double>(i - first) / raw.sample_rate_hz;
  m.valid = true;
  m.echo_count = 2;
  m.quality = 1.0;
  m.thickness_mm = 1e3 * c_mps_ * dt_s / 2.0;
  return m;
}

}  // namespace downstream
