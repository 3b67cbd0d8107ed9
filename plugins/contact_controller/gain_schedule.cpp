#include "gain_schedule.hpp"

#include <fmt/format.h>

#include <cmath>

namespace aerondt::contact_controller {

namespace {

Gains blend(const Gains& table, const Gains& robust, double share) {
  Gains g;
  g.kp = robust.kp + share * (table.kp - robust.kp);
  g.kv = robust.kv + share * (table.kv - robust.kv);
  g.ki = robust.ki;
  return g;
}

std::string describe(const Gains& g, double share, double scale) {
  const std::string which = scale < 1.0 ? fmt::format("robust x{:.2f} bandwidth", scale)
                                        : fmt::format("{:.2f} Table I", share);
  return fmt::format("{} (kp {:.3g} {:.3g} {:.3g}, kv {:.3g} {:.3g} {:.3g}, ki {:.3g} {:.3g} {:.3g})",
                     which, g.kp.x(), g.kp.y(), g.kp.z(), g.kv.x(), g.kv.y(), g.kv.z(), g.ki.x(),
                     g.ki.y(), g.ki.z());
}

}  // namespace

Gains softenedGains(const Gains& robust, double scale) {
  Gains g = robust;
  for (int i = 0; i < 2; ++i) {
    g.kp[i] *= scale * scale;
    g.kv[i] *= scale;
    g.ki[i] *= scale * scale * scale;
  }
  return g;
}

GainChoice scheduleGains(const calibration::InnerLoopFit& fit, const Gains& table,
                         const Gains& robust, const ScheduleConfig& cfg) {
  GainChoice c;
  c.gains = blend(table, robust, 0.0);
  if (!fit.ok() || !(fit.r2 >= cfg.min_r2)) {
    c.margins = {};
    c.label = describe(c.gains, 0.0, 1.0) + ", the fit not trusted";
    return c;
  }
  // Horizontal loop (x; y has the same gains in every shipped set): the one
  // through the inner loop.
  for (double share : {1.0, 0.75, 0.5, 0.25, 0.0}) {
    const Gains g = blend(table, robust, share);
    const calibration::LoopMargins m =
        calibration::positionLoopMargins(g.kp.x(), g.kv.x(), fit.model, cfg.feedback_delay_s);
    c.gains = g;
    c.share = share;
    c.margins = m;
    if (m.phase_margin_deg >= cfg.min_phase_margin_deg) break;
  }
  c.lag_deg = calibration::innerLoopLagDeg(fit.model, kPivotRockRadps);
  c.pivot = c.lag_deg <= cfg.pivot_max_lag_deg;
  const calibration::LoopMargins robust_m = calibration::positionLoopMargins(
      robust.kp.x(), robust.kv.x(), fit.model, cfg.feedback_delay_s);
  if (robust_m.phase_margin_deg < cfg.refuse_phase_margin_deg) {
    c.contact_allowed = false;
    c.pivot = false;
    c.refusal = fmt::format(
        "inner loop {:.1f} rad/s, damping {:.2f}, delay {:.0f} ms: even the robust gains keep only "
        "{:.1f} deg of phase margin (< {:.1f} deg)",
        fit.model.bandwidth_radps, fit.model.damping, 1e3 * fit.model.delay_s,
        robust_m.phase_margin_deg, cfg.refuse_phase_margin_deg);
    // No contact, but the flight home and the landing: on the robust gains
    // such a loop rings and grows (campaign seed 4179: +-29 deg beside the
    // duct), so they are softened (bandwidth steps of 0.15) until the margin
    // holds or down to kMinSoftScale. Free flight only: at a surface the
    // softer loop does worse (the same campaign flying them in contact: 1 ->
    // 8 unsafe).
    for (double scale = 0.85; scale > kMinSoftScale - 1e-9; scale -= 0.15) {
      const Gains g = softenedGains(robust, scale);
      c.gains = g;
      c.scale = scale;
      c.margins = calibration::positionLoopMargins(g.kp.x(), g.kv.x(), fit.model, cfg.feedback_delay_s);
      if (c.margins.phase_margin_deg >= cfg.min_phase_margin_deg) break;
    }
  }
  c.label = describe(c.gains, c.share, c.scale) + fmt::format("; lag {:.1f} deg at {:g} rad/s", c.lag_deg, kPivotRockRadps);
  return c;
}

}  // namespace aerondt::contact_controller
