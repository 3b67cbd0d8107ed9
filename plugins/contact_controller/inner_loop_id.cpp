#include "inner_loop_id.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::contact_controller {

namespace {
// Tones (rad/s) and Schroeder-like phases; the tilt they ask for is a few
// degrees, the position excursion about a centimetre.
constexpr std::array<double, 5> kTones{2.5, 4.0, 6.5, 10.0, 15.0};
constexpr int kMaxDelay = 30;  // samples (150 ms at 200 Hz)
constexpr std::array<double, 12> kWn{5, 6.2, 7.5, 9, 10.5, 12, 14, 16.5, 19.5, 23, 30, 40};
constexpr std::array<double, 7> kZeta{0.4, 0.55, 0.7, 0.85, 1.0, 1.15, 1.3};
}  // namespace

void InnerLoopIdentifier::configure(const IdentifyConfig& cfg) {
  cfg_ = cfg;
  const int n = std::max(0, static_cast<int>((cfg.duration_s - cfg.settle_s) * cfg.rate_hz) + 2);
  u_.assign(static_cast<std::size_t>(2 * n), 0.0);
  y_.assign(static_cast<std::size_t>(2 * n), 0.0);
  sim_.assign(static_cast<std::size_t>(2 * n), 0.0);
  n_ = 0;
  t0_s_ = -1.0;
  fitting_ = done_ = false;
  stage_ = idx_ = 0;
  best_cost_ = 1e300;
  result_ = IdentifyResult{};
  if (!(cfg.duration_s > 0.0)) done_ = true;
}

std::array<double, 2> InnerLoopIdentifier::excitation(double t_s) {
  if (!(cfg_.duration_s > 0.0) || done_ || !std::isfinite(t_s)) return {0.0, 0.0};
  if (t0_s_ < 0.0) t0_s_ = t_s;
  const double t = t_s - t0_s_;
  if (t > cfg_.duration_s) return {0.0, 0.0};
  // Fade in and out over 0.3 s so the window has no steps.
  const double fade = std::clamp(std::min(t, cfg_.duration_s - t) / 0.3, 0.0, 1.0);
  const double a = fade * cfg_.amplitude_mps2 / static_cast<double>(kTones.size());
  double ax = 0.0, ay = 0.0;
  for (std::size_t i = 0; i < kTones.size(); ++i) {
    const double ph = M_PI * static_cast<double>(i * i) / static_cast<double>(kTones.size());
    ax += a * std::sin(kTones[i] * t + ph);
    ay += a * std::cos(kTones[i] * t + 2.0 * ph);
  }
  return {ax, ay};
}

bool InnerLoopIdentifier::recording(double t_s) const {
  if (t0_s_ < 0.0 || done_ || fitting_) return false;
  const double t = t_s - t0_s_;
  return t >= cfg_.settle_s && t <= cfg_.duration_s;
}

void InnerLoopIdentifier::record(double t_s, double ux, double uy, double yx, double yy) {
  if (!recording(t_s)) {
    if (t0_s_ >= 0.0 && !done_ && !fitting_ && t_s - t0_s_ > cfg_.duration_s) {
      fitting_ = true;
      // Remove the means (trim tilt, a steady wind).
      double m[4] = {0, 0, 0, 0};
      for (int k = 0; k < n_; ++k) {
        m[0] += u_[2 * k];
        m[1] += u_[2 * k + 1];
        m[2] += y_[2 * k];
        m[3] += y_[2 * k + 1];
      }
      y_energy_ = 0.0;
      for (int k = 0; k < n_; ++k) {
        u_[2 * k] -= m[0] / n_;
        u_[2 * k + 1] -= m[1] / n_;
        y_[2 * k] -= m[2] / n_;
        y_[2 * k + 1] -= m[3] / n_;
        if (k >= kMaxDelay) y_energy_ += y_[2 * k] * y_[2 * k] + y_[2 * k + 1] * y_[2 * k + 1];
      }
    }
    return;
  }
  if (2 * n_ + 1 >= static_cast<int>(u_.size())) return;
  if (!std::isfinite(ux) || !std::isfinite(uy) || !std::isfinite(yx) || !std::isfinite(yy)) return;
  u_[2 * n_] = ux;
  u_[2 * n_ + 1] = uy;
  y_[2 * n_] = yx;
  y_[2 * n_ + 1] = yy;
  ++n_;
}

double InnerLoopIdentifier::evaluate(double wn, double zeta, double* best_delay_s) const {
  const double dt = 1.0 / cfg_.rate_hz;
  constexpr int kSub = 4;
  const double h = dt / kSub;
  auto& sim = const_cast<std::vector<double>&>(sim_);
  for (int ax = 0; ax < 2; ++ax) {
    double x = 0.0, v = 0.0;
    for (int k = 0; k < n_; ++k) {
      sim[static_cast<std::size_t>(2 * k + ax)] = x;
      const double u = u_[static_cast<std::size_t>(2 * k + ax)];
      for (int s = 0; s < kSub; ++s) {
        v += h * (wn * wn * (u - x) - 2.0 * zeta * wn * v);
        x += h * v;
      }
    }
  }
  double best = 1e300;
  int best_d = 0;
  for (int d = 0; d <= kMaxDelay; ++d) {
    double c = 0.0;
    for (int k = kMaxDelay; k < n_; ++k) {
      const double ex = y_[static_cast<std::size_t>(2 * k)] - sim[static_cast<std::size_t>(2 * (k - d))];
      const double ey =
          y_[static_cast<std::size_t>(2 * k + 1)] - sim[static_cast<std::size_t>(2 * (k - d) + 1)];
      c += ex * ex + ey * ey;
    }
    if (c < best) {
      best = c;
      best_d = d;
    }
  }
  if (best_delay_s) *best_delay_s = best_d * dt;
  return best;
}

bool InnerLoopIdentifier::step() {
  if (done_) return true;
  if (!fitting_) return false;
  if (n_ < 4 * kMaxDelay) {  // too little data (the window was cut short)
    done_ = true;
    return true;
  }
  double wn = 0.0, z = 0.0;
  if (stage_ == 0) {
    wn = kWn[static_cast<std::size_t>(idx_ % static_cast<int>(kWn.size()))];
    z = kZeta[static_cast<std::size_t>(idx_ / static_cast<int>(kWn.size()))];
  } else {
    const int i = idx_ % 5 - 2, j = idx_ / 5 - 2;
    wn = best_wn_ * (1.0 + i * wn_step_);
    z = std::max(0.2, best_z_ + j * z_step_);
  }
  double T = 0.0;
  const double c = evaluate(wn, z, &T);
  if (c < best_cost_) {
    best_cost_ = c;
    best_wn_ = wn;
    best_z_ = z;
    best_T_ = T;
  }
  ++idx_;
  const int stage_size = stage_ == 0 ? static_cast<int>(kWn.size() * kZeta.size()) : 25;
  if (idx_ >= stage_size) {
    idx_ = 0;
    ++stage_;
    wn_step_ = stage_ == 1 ? 0.06 : 0.025;
    z_step_ = stage_ == 1 ? 0.06 : 0.025;
    if (stage_ > 2) {
      done_ = true;
      result_.model = InnerLoopModel{best_wn_, best_z_, best_T_};
      result_.samples = n_;
      result_.fit_r2 = y_energy_ > 0.0 ? 1.0 - best_cost_ / y_energy_ : 0.0;
      result_.valid = result_.fit_r2 > 0.5;
    }
  }
  return done_;
}

}  // namespace aerondt::contact_controller
