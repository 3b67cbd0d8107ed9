// Multiple-echo thickness from one raw A-scan: find the back-wall echo train
// above the noise floor, time every echo against the first back-wall echo by
// cross-correlation with parabolic sub-sample interpolation, and fit the
// echo times with least squares: thickness = v * spacing / 2. Independent of
// the probe's delay line and of the couplant layer, since only echo-to-echo
// spacing enters.
//
// Steps: noise sigma = lower quartile of 64-sample block RMS; envelope =
// quadrature demodulation at the centre frequency, averaged over one carrier
// period (one smooth hump per echo whatever its phase); echo candidates = local
// envelope maxima whose peak |x| exceeds echo_snr_min * sigma, after
// gate_start (excitation ring-down); train = the equally spaced sequence with
// the most consecutive members (spacing within the thickness range); a
// leading echo of opposite polarity is the delay-line/surface interface echo
// (positive reflection) and is dropped, since back-wall echoes (steel/air,
// R = -1) all share one polarity.
#pragma once

#include <string>
#include <vector>

namespace aerondt::ut_thickness {

struct EchoConfig {
  double speed_of_sound_mps = 5920.0;   ///< steel, longitudinal
  double center_frequency_hz = 5e6;
  double gate_start_s = 1.2e-6;         ///< ignore the excitation ring-down
  double min_thickness_mm = 1.0;
  double max_thickness_mm = 60.0;
  double echo_snr_min = 6.0;            ///< echo peak / noise sigma to count
  int min_echoes = 3;                   ///< back-wall echoes for a valid reading
  double max_residual_samples = 1.0;    ///< LS fit residual for "equally spaced"
  int max_echoes = 16;                  ///< echoes used in the fit
};

struct EchoAnalysis {
  bool valid = false;
  std::string reason;                   ///< why not valid
  double thickness_mm = 0.0;
  double spacing_s = 0.0;
  int echo_count = 0;                   ///< back-wall echoes in the fit
  double first_echo_snr = 0.0;          ///< first back-wall echo peak / noise sigma
  double noise_sigma = 0.0;
  double residual_rms_samples = 0.0;
  bool interface_echo_dropped = false;
};

/// Reusable work buffers: analysis allocates only on the first call or when
/// the A-scan grows.
class EchoAnalyzer {
 public:
  explicit EchoAnalyzer(EchoConfig cfg = {}) : cfg_(cfg) {}
  [[nodiscard]] const EchoConfig& config() const { return cfg_; }
  /// Never throws; bad input gives valid = false with a reason.
  [[nodiscard]] EchoAnalysis analyze(const std::vector<float>& samples, double sample_rate_hz);

 private:
  EchoConfig cfg_;
  std::vector<double> x_, prefix_, env_, blocks_;
  struct Candidate {
    int index;
    double amplitude;
  };
  std::vector<Candidate> cand_;
};

}  // namespace aerondt::ut_thickness
