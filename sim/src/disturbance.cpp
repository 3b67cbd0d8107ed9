#include "aerondt/sim/disturbance.hpp"

#include <cmath>

namespace aerondt::sim {

DisturbanceModel::DisturbanceModel(const Disturbance& d, unsigned seed) : d_(d), rng_(seed) {}

void DisturbanceModel::update(double dt, double clearance_m) {
  // Exact OU discretisation: x' = a x + sigma sqrt(1 - a^2) n keeps the std.
  if (d_.gust_speed_std_mps > 0) {
    const double a = std::exp(-dt / d_.gust_time_constant_s);
    const double s = d_.gust_speed_std_mps * std::sqrt(1 - a * a);
    for (int i = 0; i < 3; ++i) gust_(i) = a * gust_(i) + s * n_(rng_);
  }
  if (d_.turbulence_force_std_n > 0) {
    const double a = std::exp(-dt / d_.turbulence_time_constant_s);
    const double s = std::sqrt(1 - a * a);
    for (int i = 0; i < 3; ++i) unit_force_(i) = a * unit_force_(i) + s * n_(rng_);
    const double scale =
        d_.turbulence_force_std_n * std::exp(-std::max(0.0, clearance_m) / d_.turbulence_decay_length_m);
    force_ = scale * unit_force_;
  } else {
    force_.setZero();
  }
}

}  // namespace aerondt::sim
