// The UT payload: couplant film under the probe and the transducer's raw
// A-scan. The A-scan (t = 0 at excitation) holds the excitation ring-down,
// the delay-line/surface interface echo at ut_delay_line_s and the back-wall
// echo train at ut_delay_line_s + n * 2 d / v, each echo a gaussian-windowed
// tone burst at ut_frequency_hz, decaying by ut_roundtrip_loss and
// exp(-2 alpha d) per round trip, scaled by the coupling factor, plus white
// noise. Coupling (0..1) is the product of: contact (0 with an air gap),
// pressure (ramp from ut_min_force_n to ut_full_force_n of normal load,
// magnet clamp included), couplant film (dry value without gel) and alignment
// (gaussian in the misalignment beyond the probe's self-aligning range).
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/sim/vehicle_params.hpp"

#include <random>
#include <vector>

namespace aerondt::sim {

struct CouplingInputs {
  bool in_contact = false;
  double normal_load_n = 0.0;      ///< mount push + magnet clamp
  double push_force_n = 0.0;       ///< mount push only (squeezes the gel)
  double misalignment_rad = 0.0;
};

class Couplant {
 public:
  explicit Couplant(const VehicleParams& p);
  /// Dispenses from the reservoir (what is left of it, if less): InvalidInput
  /// for a volume outside (0, 5] ml, Unavailable once the reservoir is empty.
  Status dispense(double volume_ml);
  /// Film evolution over dt: squeezed out above the push threshold, slow
  /// loss, most of it left behind when the probe lifts off.
  void update(double dt, const CouplingInputs& in);
  [[nodiscard]] double film_ml() const { return film_ml_; }
  [[nodiscard]] double reservoir_ml() const { return reservoir_ml_; }
  /// Couplant factor of the coupling (dry value .. 1).
  [[nodiscard]] double factor() const;

 private:
  VehicleParams p_;
  double reservoir_ml_;
  double film_ml_ = 0.0;
  bool was_in_contact_ = false;
};

/// Total coupling 0..1 from the contact state and the couplant factor.
[[nodiscard]] double couplingFactor(const VehicleParams& p, const CouplingInputs& in,
                                    double couplant_factor);

struct AScanInputs {
  double thickness_m = 0.0;
  double speed_of_sound_mps = 5920.0;
  double attenuation_np_per_m = 1.5;
  double coupling = 0.0;           ///< 0..1
};

class AScanGenerator {
 public:
  AScanGenerator(const VehicleParams& p, unsigned seed);
  /// Fills `out` (resized once to ut_samples; no allocation afterwards).
  void generate(const AScanInputs& in, std::vector<float>& out);
  [[nodiscard]] int samples() const { return n_; }

 private:
  void addBurst(std::vector<float>& out, double t0_s, double amplitude) const;

  // The tone burst and the white noise are precomputed once: a burst
  // template at 1/kOversample of a sample, and a table of unit gaussians
  // read at a random offset and odd stride per A-scan (cheap and seeded).
  static constexpr int kOversample = 16;
  VehicleParams p_;
  int n_;
  std::mt19937_64 rng_;
  std::vector<float> burst_;   ///< template, kOversample points per sample
  int burst_half_ = 0;         ///< half width in samples
  std::vector<float> noise_table_;
  std::vector<float> ring_;    ///< excitation ring-down
};

}  // namespace aerondt::sim
