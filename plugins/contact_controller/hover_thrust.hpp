// One-state Kalman filters that identify the thrust model in free flight, after
// PX4's hover thrust estimator (mc_hover_thrust_estimator): the state is a
// scale, the measurement a product z = x h + v.
//  - thrust scale s: (R a_imu).z = s * (commanded thrust acceleration).z; the
//    inner loop converts a thrust acceleration with its own mass and c_f, so a
//    payload or a rotor c_f off shows as s != 1. The PD divides its command by
//    s, so the position loop carries no thrust shortfall.
//  - observer mass kappa: f_rot.z (nominal c_f) = kappa * (R a_imu).z; the
//    force observer uses kappa as its mass, so in free flight it reads ~0 and
//    PrepareContact's bias is left with what is really external.
// Both only in free flight (admittance off, small force estimate); each input
// is low-passed first (1 Hz) so the command's latency does not bias the ratio.
#pragma once

#include <algorithm>
#include <cmath>

namespace aerondt::contact_controller {

class ScalarKalman {
 public:
  void configure(double x0, double p0, double q_per_s, double r, double lo, double hi) {
    x_ = x0;
    p_ = p0;
    q_ = q_per_s;
    r_ = r;
    lo_ = lo;
    hi_ = hi;
  }
  /// Predict over dt, then correct with z = x h + v (var r). No allocation.
  void update(double h, double z, double dt) {
    if (!std::isfinite(h) || !std::isfinite(z) || !(dt > 0.0)) return;
    p_ += q_ * dt;
    const double s = h * h * p_ + r_;
    const double k = p_ * h / s;
    const double innov = z - x_ * h;
    // Innovation gate (PX4 does the same): 3 sigma, a bump is not a model change.
    if (innov * innov > 9.0 * s) return;
    x_ = std::clamp(x_ + k * innov, lo_, hi_);
    p_ = (1.0 - k * h) * p_;
    ++n_;
  }
  [[nodiscard]] double value() const { return x_; }
  [[nodiscard]] double variance() const { return p_; }
  [[nodiscard]] long updates() const { return n_; }

 private:
  double x_ = 1.0, p_ = 0.01, q_ = 1e-5, r_ = 0.1, lo_ = 0.5, hi_ = 2.0;
  long n_ = 0;
};

/// First-order low-pass, exact discretization.
struct LowPass {
  double y = 0.0;
  bool init = false;
  double step(double u, double dt, double cutoff_hz) {
    if (!init) {
      y = u;
      init = true;
      return y;
    }
    const double a = std::exp(-2.0 * M_PI * cutoff_hz * dt);
    y = a * y + (1.0 - a) * u;
    return y;
  }
};

}  // namespace aerondt::contact_controller
