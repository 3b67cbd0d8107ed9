#include "ut_multi_echo.hpp"

#include "aerondt/core/param_bindings.hpp"

#include <algorithm>
#include <cstdio>

namespace aerondt::ut_thickness {

namespace {

using C = SensorConfig;

/// Each parameter once: declaration and the field it sets.
ParamBindings<C> bindings() {
  ParamBindings<C> b;
  b.real("speed_of_sound_mps", [](C& c) -> auto& { return c.echo.speed_of_sound_mps; }, 5920.0,
         "m/s", "longitudinal speed of sound of the wall (steel 5920)", 100.0, 20000.0)
      .real("center_frequency_hz", [](C& c) -> auto& { return c.echo.center_frequency_hz; }, 5e6,
            "Hz", "transducer centre frequency", 1e5, 1e8)
      .real("gate_start_s", [](C& c) -> auto& { return c.echo.gate_start_s; }, 1.2e-6, "s",
            "ignore samples before this (excitation ring-down)", 0.0, 1e-3)
      .real("min_thickness_mm", [](C& c) -> auto& { return c.echo.min_thickness_mm; }, 1.0, "mm",
            "thinnest wall to look for", 0.05, 1000.0)
      .real("max_thickness_mm", [](C& c) -> auto& { return c.echo.max_thickness_mm; }, 60.0, "mm",
            "thickest wall to look for", 0.1, 1000.0)
      .real("echo_snr_min", [](C& c) -> auto& { return c.echo.echo_snr_min; }, 6.0, "",
            "echo peak / noise sigma for an echo to count", 1.0, 1e4)
      .integer("min_echoes", [](C& c) -> auto& { return c.echo.min_echoes; }, 3,
               "back-wall echoes needed for a valid reading", 2, 64)
      .real("max_residual_samples", [](C& c) -> auto& { return c.echo.max_residual_samples; },
            1.0, "samples", "largest deviation of an echo time from equal spacing", 0.01, 100.0)
      .real("good_snr", &C::good_snr, 20.0, "",
            "first back-wall echo / noise sigma for a good reading", 1.0, 1e5)
      .integer("stability_window", [](C& c) -> auto& { return c.stability.window; }, 5,
               "readings that must agree for good-and-stable", 1, StabilityFilter::kMaxWindow)
      .real("stability_tolerance_mm", [](C& c) -> auto& { return c.stability.tolerance_mm; },
            0.02, "mm", "max spread of thickness over the window", 0.0, 10.0);
  return b;
}

}  // namespace

std::vector<ParamDecl> declarations() { return bindings().declarations(); }

SensorConfig fromParamSet(const ParamSet& p) { return bindings().read(p); }

UtMultiEcho::UtMultiEcho(const SensorConfig& cfg)
    : cfg_(cfg), analyzer_(cfg.echo), stability_(cfg.stability) {}

NdtMeasurement UtMultiEcho::process(const RawNdtReading& raw) {
  NdtMeasurement m;
  m.t_s = raw.t_s;
  if (raw.kind != "a-scan") {
    m.reason = "unsupported reading kind '" + raw.kind + "'";
    stability_.add(false, 0.0);
    return m;
  }
  last_ = analyzer_.analyze(raw.samples, raw.sample_rate_hz);
  m.valid = last_.valid;
  m.echo_count = last_.echo_count;
  m.thickness_mm = last_.thickness_mm;
  // Quality: echo strength against the good threshold, times echo count
  // against twice the minimum, times spacing regularity.
  const double q_snr = std::clamp(last_.first_echo_snr / cfg_.good_snr, 0.0, 1.0);
  const double q_n =
      std::clamp(static_cast<double>(last_.echo_count) / (2.0 * cfg_.echo.min_echoes), 0.0, 1.0);
  const double q_fit = std::clamp(1.0 - last_.residual_rms_samples /
                                            std::max(1e-9, cfg_.echo.max_residual_samples),
                                  0.0, 1.0);
  m.quality = last_.valid ? q_snr * q_n * q_fit : 0.0;
  if (!last_.valid) {
    m.reason = last_.reason;
    stability_.add(false, 0.0);
    return m;
  }
  const bool good = last_.first_echo_snr >= cfg_.good_snr;
  const StabilityVerdict v = stability_.add(good, last_.thickness_mm);
  if (!good) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "weak echoes: SNR %.1f < %.1f", last_.first_echo_snr,
                  cfg_.good_snr);
    m.reason = buf;
    return m;
  }
  m.good_and_stable = v.stable;
  if (v.stable) {
    m.thickness_mm = v.mean_mm;  // the window mean: same wall, less noise
  } else {
    m.reason = v.reason;
  }
  return m;
}

}  // namespace aerondt::ut_thickness
