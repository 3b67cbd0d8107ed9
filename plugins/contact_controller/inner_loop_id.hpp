// Identification of the inner loop's attitude response at mission start: a
// small multisine on the horizontal acceleration command (two axes, different
// phases) for `duration_s`, the commanded thrust direction (tan of the tilt,
// world x and y) and the measured one (odometry attitude) recorded at the PD
// rate, then a least-squares fit of
//   tilt(s) / tilt_cmd(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2) e^{-sT}
// over a grid of (wn, zeta) with every delay T of 0..150 ms, refined twice
// around the best. The fit runs a little per PD tick (one (wn, zeta) per call,
// ~30 us), so no tick takes long. Means are removed (trim tilt).
#pragma once

#include "gain_schedule.hpp"

#include <array>
#include <vector>

namespace aerondt::contact_controller {

struct IdentifyConfig {
  double duration_s = 4.0;       ///< excitation; 0 = no identification
  double settle_s = 0.5;         ///< recorded from this far into it
  double amplitude_mps2 = 0.5;   ///< sum of the tones' amplitudes per axis
  double rate_hz = 200.0;        ///< the PD rate (record() calls)
};

struct IdentifyResult {
  InnerLoopModel model;
  double fit_r2 = 0.0;  ///< share of the measured tilt's variance explained
  int samples = 0;
  bool valid = false;
};

class InnerLoopIdentifier {
 public:
  /// Allocates the record buffers (not a hot method).
  void configure(const IdentifyConfig& cfg);
  /// Excitation to add to the commanded acceleration at time t (world x, y);
  /// zero outside the window. Starts the window on its first call.
  [[nodiscard]] std::array<double, 2> excitation(double t_s);
  /// One PD tick's command and measurement (tan of tilt about world x, y).
  void record(double t_s, double ux, double uy, double yx, double yy);
  /// Advances the fit by one candidate; true once the result is final.
  bool step();
  [[nodiscard]] bool active() const { return cfg_.duration_s > 0.0 && !done_; }
  [[nodiscard]] bool recording(double t_s) const;
  [[nodiscard]] bool done() const { return done_; }
  [[nodiscard]] const IdentifyResult& result() const { return result_; }

  /// Cost of one (wn, zeta) with its best delay; exposed for tests.
  double evaluate(double wn, double zeta, double* best_delay_s) const;

 private:
  IdentifyConfig cfg_;
  std::vector<double> u_, y_;  // interleaved x, y per sample
  std::vector<double> sim_;    // scratch: undelayed model response
  int n_ = 0;
  double t0_s_ = -1.0;
  bool fitting_ = false, done_ = false;
  int stage_ = 0, idx_ = 0;
  double best_cost_ = 1e300, best_wn_ = 14.0, best_z_ = 0.8, best_T_ = 0.05;
  double wn_step_ = 0.0, z_step_ = 0.0;
  double y_energy_ = 0.0;
  IdentifyResult result_;
};

}  // namespace aerondt::contact_controller
