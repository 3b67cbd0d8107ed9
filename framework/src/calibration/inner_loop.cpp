#include "aerondt/calibration/inner_loop.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace aerondt::calibration {

namespace {

constexpr int kSubsteps = 2;  // per sample: wn * h <= 0.15 at 60 rad/s and 200 Hz

// Delayed input at sample k: u(t_k - tau), linear between samples, the first
// command before the recording began.
double delayedInput(std::span<const double> u, std::ptrdiff_t k, double shift) {
  const double s = static_cast<double>(k) - shift;
  if (s <= 0.0) return u.front();
  const auto i = static_cast<std::size_t>(std::floor(s));
  if (i + 1 >= u.size()) return u.back();
  const double f = s - static_cast<double>(i);
  return (1.0 - f) * u[i] + f * u[i + 1];
}

struct Recording {
  double dt_s = 0.0;
  std::array<std::vector<double>, 2> command;
  std::array<std::vector<double>, 2> measured;
  double sst = 0.0;  // sum of squares of the measured tilt about its mean, both axes
};

// Sum of squared output errors of `m` on both axes, the per-axis trim
// offset removed (its least-squares value: the mean residual).
double outputError(const Recording& r, const InnerLoopModel& m, std::vector<double>& sim) {
  double sse = 0.0;
  for (int a = 0; a < 2; ++a) {
    sim.resize(r.command[a].size());
    simulateInnerLoop(m, r.dt_s, r.command[a], sim);
    double mean = 0.0;
    for (std::size_t k = 0; k < sim.size(); ++k) mean += r.measured[a][k] - sim[k];
    mean /= static_cast<double>(sim.size());
    for (std::size_t k = 0; k < sim.size(); ++k) {
      const double e = r.measured[a][k] - sim[k] - mean;
      sse += e * e;
    }
  }
  return std::isfinite(sse) ? sse : std::numeric_limits<double>::infinity();
}

InnerLoopModel clampModel(InnerLoopModel m, const InnerLoopFitOptions& o) {
  m.bandwidth_radps = std::clamp(m.bandwidth_radps, o.min_bandwidth_radps, o.max_bandwidth_radps);
  m.damping = std::clamp(m.damping, o.min_damping, o.max_damping);
  m.delay_s = std::clamp(m.delay_s, 0.0, o.max_delay_s);
  return m;
}

}  // namespace

void simulateInnerLoop(const InnerLoopModel& model, double dt_s, std::span<const double> command,
                       std::span<double> out) {
  if (command.empty() || out.size() != command.size() || !(dt_s > 0.0)) return;
  const double wn = model.bandwidth_radps;
  const double z = model.damping;
  const double shift = model.delay_s / dt_s;
  const double h = dt_s / kSubsteps;
  double x = delayedInput(command, 0, shift);
  double v = 0.0;
  out[0] = x;
  for (std::size_t k = 1; k < command.size(); ++k) {
    const auto kk = static_cast<std::ptrdiff_t>(k);
    const double u0 = delayedInput(command, kk - 1, shift);
    const double u1 = delayedInput(command, kk, shift);
    for (int j = 1; j <= kSubsteps; ++j) {
      const double u = u0 + (u1 - u0) * static_cast<double>(j) / kSubsteps;
      v += h * (wn * wn * (u - x) - 2.0 * z * wn * v);  // semi-implicit Euler
      x += h * v;
    }
    out[k] = x;
  }
}

InnerLoopFit fitInnerLoop(std::span<const TiltSample> samples, const InnerLoopFitOptions& o) {
  InnerLoopFit fit;
  fit.samples = samples.size();
  if (samples.size() < 20) {
    fit.status = Status::invalidInput("inner-loop identification: " + std::to_string(samples.size()) +
                                      " samples (need at least 20)");
    return fit;
  }
  const double span_s = samples.back().t_s - samples.front().t_s;
  if (!std::isfinite(span_s) || span_s < o.min_duration_s) {
    fit.status = Status::invalidInput("inner-loop identification: the recording spans " +
                                      std::to_string(span_s) + " s (need " +
                                      std::to_string(o.min_duration_s) + " s)");
    return fit;
  }
  Recording r;
  r.dt_s = span_s / static_cast<double>(samples.size() - 1);
  double cmd_var = 0.0;
  for (int a = 0; a < 2; ++a) {
    r.command[a].reserve(samples.size());
    r.measured[a].reserve(samples.size());
    for (const TiltSample& s : samples) {
      if (!s.command.allFinite() || !s.measured.allFinite() || !std::isfinite(s.t_s)) {
        fit.status = Status::invalidInput("inner-loop identification: a non-finite sample at t = " +
                                          std::to_string(s.t_s) + " s");
        return fit;
      }
      r.command[a].push_back(s.command[a]);
      r.measured[a].push_back(s.measured[a]);
    }
    auto moments = [](const std::vector<double>& x) {
      double m = 0.0, q = 0.0;
      for (double v : x) m += v;
      m /= static_cast<double>(x.size());
      for (double v : x) q += (v - m) * (v - m);
      return q;
    };
    r.sst += moments(r.measured[a]);
    cmd_var += moments(r.command[a]);
  }
  // Evenly spaced: the fit works on sample indices.
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const double d = samples[k].t_s - samples[k - 1].t_s;
    if (!(d > 0.25 * r.dt_s) || d > 4.0 * r.dt_s) {
      fit.status = Status::invalidInput("inner-loop identification: samples unevenly spaced at t = " +
                                        std::to_string(samples[k].t_s) + " s");
      return fit;
    }
  }
  const double cmd_rms = std::sqrt(cmd_var / (2.0 * static_cast<double>(samples.size())));
  if (!(cmd_rms >= o.min_command_rms) || !(r.sst > 0.0)) {
    fit.status = Status::invalidInput("inner-loop identification: no excitation (command rms " +
                                      std::to_string(cmd_rms) + " rad)");
    return fit;
  }

  std::vector<double> sim;
  // Coarse grid: bandwidth log-spaced, damping and delay linear.
  InnerLoopModel best;
  double best_sse = std::numeric_limits<double>::infinity();
  constexpr int kWn = 14, kZeta = 7, kTau = 21;
  for (int i = 0; i < kWn; ++i) {
    const double wn = o.min_bandwidth_radps *
                      std::pow(o.max_bandwidth_radps / o.min_bandwidth_radps, i / double(kWn - 1));
    for (int j = 0; j < kZeta; ++j) {
      const double z = o.min_damping + (o.max_damping - o.min_damping) * j / double(kZeta - 1);
      for (int k = 0; k < kTau; ++k) {
        const InnerLoopModel m{wn, z, o.max_delay_s * k / double(kTau - 1)};
        const double e = outputError(r, m, sim);
        if (e < best_sse) {
          best_sse = e;
          best = m;
        }
      }
    }
  }
  // Local refinement: pattern search on (ln wn, zeta, tau), steps halving.
  std::array<double, 3> step = {std::log(o.max_bandwidth_radps / o.min_bandwidth_radps) / kWn,
                                (o.max_damping - o.min_damping) / kZeta, o.max_delay_s / kTau};
  for (int iter = 0; iter < 12; ++iter) {
    bool moved = false;
    for (int d = 0; d < 3; ++d) {
      for (double sign : {1.0, -1.0}) {
        InnerLoopModel m = best;
        if (d == 0) m.bandwidth_radps *= std::exp(sign * step[0]);
        if (d == 1) m.damping += sign * step[1];
        if (d == 2) m.delay_s += sign * step[2];
        m = clampModel(m, o);
        const double e = outputError(r, m, sim);
        if (e < best_sse) {
          best_sse = e;
          best = m;
          moved = true;
        }
      }
    }
    if (!moved) {
      for (double& s : step) s *= 0.5;
    }
  }
  fit.model = best;
  fit.r2 = 1.0 - best_sse / r.sst;
  fit.residual_rms_rad = std::sqrt(best_sse / (2.0 * static_cast<double>(samples.size())));
  fit.status = Status::success();
  return fit;
}

double innerLoopLagDeg(const InnerLoopModel& m, double w) {
  const double wn = m.bandwidth_radps;
  return (std::atan2(2.0 * m.damping * wn * w, wn * wn - w * w) + w * m.delay_s) * 180.0 / M_PI;
}

LoopMargins positionLoopMargins(double kp, double kv, const InnerLoopModel& inner,
                                double extra_delay_s, double lead_s) {
  LoopMargins out;
  out.gain_margin_db = std::numeric_limits<double>::infinity();
  const double wn = inner.bandwidth_radps;
  const double z = inner.damping;
  const double T = lead_s > 0.0 && std::isfinite(lead_s) ? lead_s : 0.0;
  // The PD's frequency response, real and imaginary parts.
  auto pdRe = [&](double w) { return kp * (1.0 - 0.5 * T * T * w * w) - kv * T * w * w; };
  auto pdIm = [&](double w) { return kp * T * w + kv * w; };
  auto magnitude = [&](double w) {
    const double pd = std::hypot(pdRe(w), pdIm(w)) / (w * w);
    const double il = wn * wn / std::hypot(wn * wn - w * w, 2.0 * z * wn * w);
    return pd * il;
  };
  auto phase = [&](double w) {  // unwrapped, rad
    return std::atan2(pdIm(w), pdRe(w)) - M_PI - innerLoopLagDeg(inner, w) * M_PI / 180.0 -
           w * extra_delay_s;
  };
  bool have_gc = false, have_pc = false;
  double w_prev = 1e-3;
  for (double w = 1e-3 * 1.01; w < 1e3 && !(have_gc && have_pc); w *= 1.01) {
    if (!have_gc && magnitude(w) < 1.0 && magnitude(w_prev) >= 1.0) {
      have_gc = true;
      out.crossover_radps = w;
      out.phase_margin_deg = 180.0 + phase(w) * 180.0 / M_PI;
    }
    if (!have_pc && phase(w) < -M_PI && phase(w_prev) >= -M_PI) {
      have_pc = true;
      out.phase_crossover_radps = w;
      out.gain_margin_db = -20.0 * std::log10(magnitude(w));
    }
    w_prev = w;
  }
  if (!have_gc) out.phase_margin_deg = 180.0;  // |L| < 1 everywhere scanned
  return out;
}

}  // namespace aerondt::calibration
