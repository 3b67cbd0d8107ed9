#include "gain_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace aerondt::contact_controller {

namespace {
constexpr double kRad2Deg = 180.0 / M_PI;

// Unwrapped phase (rad) and magnitude of L(jw).
void evalLoop(double w, double kp, double kv, double ki, const InnerLoopModel& m, bool att,
              double& mag, double& phase) {
  const std::complex<double> num(ki - kv * w * w, kp * w);
  mag = std::abs(num) / (w * w * w);
  phase = std::atan2(num.imag(), num.real()) - 1.5 * M_PI - w * m.delay_s;
  if (att) {
    const double wn = m.bandwidth_radps;
    const std::complex<double> den(wn * wn - w * w, 2.0 * m.damping * wn * w);
    mag *= wn * wn / std::abs(den);
    phase -= std::atan2(den.imag(), den.real());
  }
}
}  // namespace

LoopMargins loopMargins(double kp, double kv, double ki, const InnerLoopModel& m, bool att) {
  LoopMargins out;
  out.gain_margin_db = 99.0;
  bool have_pm = false, have_gm = false;
  double prev_mag = 0.0, prev_ph = 0.0, prev_w = 0.0;
  for (int i = 0; i < 480; ++i) {
    const double w = 0.05 * std::pow(10.0, i / 120.0);  // 0.05 .. 500 rad/s
    double mag, ph;
    evalLoop(w, kp, kv, ki, m, att, mag, ph);
    if (i > 0) {
      if (!have_pm && prev_mag >= 1.0 && mag < 1.0) {
        const double f = std::log(prev_mag) / (std::log(prev_mag) - std::log(mag));
        out.crossover_radps = prev_w + f * (w - prev_w);
        out.phase_margin_deg = (prev_ph + f * (ph - prev_ph)) * kRad2Deg + 180.0;
        have_pm = true;
      }
      // Phase crossing -180 deg downward (the PD's lead lifts it above first).
      if (!have_gm && prev_ph >= -M_PI && ph < -M_PI && w > 0.2) {
        const double f = (prev_ph + M_PI) / (prev_ph - ph);
        const double mg = std::exp(std::log(prev_mag) + f * (std::log(mag) - std::log(prev_mag)));
        out.gain_margin_db = -20.0 * std::log10(mg);
        have_gm = true;
      }
    }
    prev_mag = mag;
    prev_ph = ph;
    prev_w = w;
  }
  if (!have_pm) out.phase_margin_deg = -180.0;
  return out;
}

ScheduledGains scheduleGains(const ScheduleConfig& cfg, const InnerLoopModel& m, bool integral) {
  ScheduledGains g;
  auto axis = [&](double kp0, double kv0, bool att, double target, double& kp, double& kv,
                  double& ki, double& scale, LoopMargins& lm) {
    for (double a = 1.0; a >= cfg.min_scale - 1e-9; a -= 0.02) {
      kp = kp0 * a * a;
      kv = kv0 * std::sqrt(a);
      LoopMargins pd = loopMargins(kp, kv, 0.0, m, att);
      ki = integral ? cfg.integral_fraction * kp * pd.crossover_radps : 0.0;
      lm = loopMargins(kp, kv, ki, m, att);
      scale = a;
      const double need = (a == 1.0 && att) ? std::min(target, cfg.keep_table_margin_deg) : target;
      if (lm.phase_margin_deg >= need && lm.gain_margin_db >= 1.5) return;
    }
  };
  double kp = 0.0, kv = 0.0, ki = 0.0;
  axis(cfg.kp_max.x(), cfg.kv_max.x(), true, cfg.target_margin_deg, kp, kv, ki, g.scale_xy, g.xy);
  g.kp.x() = g.kp.y() = kp;
  g.kv.x() = g.kv.y() = kv;
  g.ki.x() = g.ki.y() = ki;
  axis(cfg.kp_max.z(), cfg.kv_max.z(), false, cfg.target_margin_z_deg, kp, kv, ki, g.scale_z, g.z);
  g.kp.z() = kp;
  g.kv.z() = kv;
  g.ki.z() = ki;
  return g;
}

}  // namespace aerondt::contact_controller
