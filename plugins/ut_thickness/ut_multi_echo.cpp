#include "ut_multi_echo.hpp"

#include <algorithm>
#include <cstdio>

namespace aerondt::ut_thickness {

std::vector<ParamDecl> declarations() {
  return {
      ParamDecl::real("speed_of_sound_mps", 5920.0, "m/s",
                      "longitudinal speed of sound of the wall (steel 5920)", 100.0, 20000.0),
      ParamDecl::real("center_frequency_hz", 5e6, "Hz", "transducer centre frequency", 1e5,
                      1e8),
      ParamDecl::real("gate_start_s", 1.2e-6, "s",
                      "ignore samples before this (excitation ring-down)", 0.0, 1e-3),
      ParamDecl::real("min_thickness_mm", 1.0, "mm", "thinnest wall to look for", 0.05, 1000.0),
      ParamDecl::real("max_thickness_mm", 60.0, "mm", "thickest wall to look for", 0.1, 1000.0),
      ParamDecl::real("echo_snr_min", 6.0, "", "echo peak / noise sigma for an echo to count",
                      1.0, 1e4),
      ParamDecl::integer("min_echoes", 3, "back-wall echoes needed for a valid reading", 2, 64),
      ParamDecl::real("max_residual_samples", 1.0, "samples",
                      "largest deviation of an echo time from equal spacing", 0.01, 100.0),
      ParamDecl::real("good_snr", 20.0, "",
                      "first back-wall echo / noise sigma for a good reading", 1.0, 1e5),
      ParamDecl::integer("stability_window", 5, "readings that must agree for good-and-stable",
                         1, StabilityFilter::kMaxWindow),
      ParamDecl::real("stability_tolerance_mm", 0.02, "mm",
                      "max spread of thickness over the window", 0.0, 10.0),
  };
}

SensorConfig fromParamSet(const ParamSet& p) {
  SensorConfig c;
  c.echo.speed_of_sound_mps = p.real("speed_of_sound_mps");
  c.echo.center_frequency_hz = p.real("center_frequency_hz");
  c.echo.gate_start_s = p.real("gate_start_s");
  c.echo.min_thickness_mm = p.real("min_thickness_mm");
  c.echo.max_thickness_mm = p.real("max_thickness_mm");
  c.echo.echo_snr_min = p.real("echo_snr_min");
  c.echo.min_echoes = static_cast<int>(p.integer("min_echoes"));
  c.echo.max_residual_samples = p.real("max_residual_samples");
  c.good_snr = p.real("good_snr");
  c.stability.window = static_cast<int>(p.integer("stability_window"));
  c.stability.tolerance_mm = p.real("stability_tolerance_mm");
  return c;
}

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
