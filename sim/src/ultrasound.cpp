#include "aerondt/sim/ultrasound.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
}  // namespace

Couplant::Couplant(const VehicleParams& p) : p_(p), reservoir_ml_(p.couplant_capacity_ml) {}

Status Couplant::dispense(double volume_ml) {
  if (!(volume_ml > 0.0) || volume_ml > 5.0) {
    return Status::invalidInput("volume " + std::to_string(volume_ml) +
                                " ml: must be in (0, 5] ml");
  }
  if (reservoir_ml_ <= 1e-9) return Status::unavailable("couplant reservoir empty");
  // The last of the reservoir still counts as dispensed (less than asked).
  const double v = std::min(volume_ml, reservoir_ml_);
  reservoir_ml_ -= v;
  film_ml_ += v;
  return {};
}

void Couplant::update(double dt, const CouplingInputs& in) {
  if (was_in_contact_ && !in.in_contact) film_ml_ *= p_.couplant_detach_keep;
  was_in_contact_ = in.in_contact;
  double rate = p_.couplant_loss_rate;
  if (in.in_contact) rate += p_.couplant_squeeze_rate * std::max(0.0, in.push_force_n - p_.couplant_squeeze_force_n);
  film_ml_ *= std::exp(-rate * dt);
}

double Couplant::factor() const {
  const double wet = 1.0 - std::exp(-film_ml_ / p_.couplant_reference_ml);
  return p_.couplant_dry_coupling + (1.0 - p_.couplant_dry_coupling) * wet;
}

double couplingFactor(const VehicleParams& p, const CouplingInputs& in, double couplant_factor) {
  if (!in.in_contact) return 0.0;
  const double pressure = smoothstep(p.ut_min_force_n, p.ut_full_force_n, in.normal_load_n);
  const double mis = std::max(0.0, in.misalignment_rad - p.probe_self_align_deg * kDeg);
  const double s = p.ut_misalign_scale_deg * kDeg;
  const double align = std::exp(-(mis / s) * (mis / s));
  return std::clamp(pressure * couplant_factor * align, 0.0, 1.0);
}

AScanGenerator::AScanGenerator(const VehicleParams& p, unsigned seed)
    : p_(p), n_(static_cast<int>(p.ut_samples)), rng_(seed) {
  const double fs = p_.ut_sample_rate_hz;
  const double f0 = p_.ut_frequency_hz;
  const double sigma = p_.ut_pulse_cycles / f0 / 2.0;
  burst_half_ = static_cast<int>(std::ceil(4 * sigma * fs));
  const int m = 2 * burst_half_ * kOversample + 1;
  burst_.resize(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) {
    const double t = (j - burst_half_ * kOversample) / (fs * kOversample);
    burst_[static_cast<std::size_t>(j)] =
        static_cast<float>(std::exp(-0.5 * t * t / (sigma * sigma)) * std::sin(2 * M_PI * f0 * t));
  }
  const int ring = std::min(n_, static_cast<int>(1.2e-6 * fs));
  ring_.resize(static_cast<std::size_t>(ring));
  for (int i = 0; i < ring; ++i) {
    const double t = i / fs;
    ring_[static_cast<std::size_t>(i)] =
        static_cast<float>(1.5 * std::exp(-t / 0.25e-6) * std::sin(2 * M_PI * f0 * t));
  }
  std::mt19937_64 table_rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> g(0.0, 1.0);
  noise_table_.resize(65536);
  for (auto& v : noise_table_) v = static_cast<float>(g(table_rng));
}

void AScanGenerator::addBurst(std::vector<float>& out, double t0, double amp) const {
  // Sample i sits at (i - t0 fs) samples from the burst centre.
  const double fs = p_.ut_sample_rate_hz;
  const double c = t0 * fs;
  const int i0 = std::max(0, static_cast<int>(std::ceil(c)) - burst_half_);
  const int i1 = std::min(n_ - 1, static_cast<int>(std::floor(c)) + burst_half_);
  const float a = static_cast<float>(amp);
  const int last = static_cast<int>(burst_.size()) - 1;
  for (int i = i0; i <= i1; ++i) {
    const int j = static_cast<int>(std::lround((i - c + burst_half_) * kOversample));
    if (j < 0 || j > last) continue;
    out[static_cast<std::size_t>(i)] += a * burst_[static_cast<std::size_t>(j)];
  }
}

void AScanGenerator::generate(const AScanInputs& in, std::vector<float>& out) {
  out.assign(static_cast<std::size_t>(n_), 0.0f);
  for (std::size_t i = 0; i < ring_.size(); ++i) out[i] += ring_[i];
  const double fs = p_.ut_sample_rate_hz;
  const double c = std::clamp(in.coupling, 0.0, 1.0);
  // Interface echo: most energy reflects back when coupling is poor.
  addBurst(out, p_.ut_delay_line_s, p_.ut_interface_amplitude * (1.0 - 0.7 * c));
  if (c > 0.0 && in.thickness_m > 0.0 && in.speed_of_sound_mps > 0.0) {
    const double dt_echo = 2.0 * in.thickness_m / in.speed_of_sound_mps;
    const double t_end = n_ / fs;
    const double att = std::exp(-2.0 * in.attenuation_np_per_m * in.thickness_m);
    double amp = p_.ut_echo_amplitude * c * att;
    for (int k = 1; k < 400; ++k) {
      const double t = p_.ut_delay_line_s + k * dt_echo;
      if (t > t_end || amp < 1e-4) break;
      // Back-wall echoes are phase-inverted (steel/air reflection).
      addBurst(out, t, -amp);
      amp *= p_.ut_roundtrip_loss * att;
    }
  }
  const std::size_t mask = noise_table_.size() - 1;
  std::size_t idx = static_cast<std::size_t>(rng_()) & mask;
  const std::size_t stride = (static_cast<std::size_t>(rng_()) & mask) | 1u;
  const float s = static_cast<float>(p_.ut_noise_std);
  for (auto& v : out) {
    v += s * noise_table_[idx];
    idx = (idx + stride) & mask;
  }
}

}  // namespace aerondt::sim
