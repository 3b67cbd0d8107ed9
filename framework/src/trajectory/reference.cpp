#include "aerondt/trajectory/reference.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt {

ReferenceState SampledTrajectory::at(double t_s) const {
  if (samples.empty()) return {};
  if (t_s <= 0.0 || samples.size() == 1) return samples.front();
  const double k = t_s / dt_s;
  const auto i = static_cast<std::size_t>(std::floor(k));
  if (i + 1 >= samples.size()) return samples.back();
  const double a = k - static_cast<double>(i);
  const ReferenceState& s0 = samples[i];
  const ReferenceState& s1 = samples[i + 1];
  ReferenceState r;
  r.position = (1 - a) * s0.position + a * s1.position;
  r.velocity = (1 - a) * s0.velocity + a * s1.velocity;
  r.acceleration = (1 - a) * s0.acceleration + a * s1.acceleration;
  // Interpolate yaw along the short way round.
  const double dyaw = std::remainder(s1.yaw_rad - s0.yaw_rad, 2.0 * M_PI);
  r.yaw_rad = std::remainder(s0.yaw_rad + a * dyaw, 2.0 * M_PI);
  r.yaw_rate_radps = (1 - a) * s0.yaw_rate_radps + a * s1.yaw_rate_radps;
  return r;
}

}  // namespace aerondt
