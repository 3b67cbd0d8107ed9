#include "echo_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace aerondt::ut_thickness {
namespace {

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

/// Cross-correlation of the window [c0 - w, c0 + w] with itself shifted by lag.
double corr(const std::vector<double>& x, int c0, int w, int lag) {
  double s = 0.0;
  const int n = static_cast<int>(x.size());
  for (int i = -w; i <= w; ++i) {
    const int a = c0 + i, b = c0 + i + lag;
    if (a < 0 || b < 0 || a >= n || b >= n) continue;
    s += x[static_cast<std::size_t>(a)] * x[static_cast<std::size_t>(b)];
  }
  return s;
}

struct LagPeak {
  double lag = 0.0;   // sub-sample
  double value = 0.0; // signed correlation at the peak
};

/// Extremum of corr (of |corr| unless same_polarity) over integer lags
/// [lo, hi], refined by a parabola. Echoes of one polarity are timed on the
/// positive peak: the opposite-sign lobes half a period away reach ~90% of
/// the peak for a 1.5-cycle burst, the same-sign ones a period away ~65%.
LagPeak bestLag(const std::vector<double>& x, int c0, int w, int lo, int hi,
                bool same_polarity) {
  int best = lo;
  double best_abs = -1e300;
  for (int L = lo; L <= hi; ++L) {
    const double c = corr(x, c0, w, L);
    const double v = same_polarity ? c : std::abs(c);
    if (v > best_abs) {
      best_abs = v;
      best = L;
    }
  }
  const double y0 = corr(x, c0, w, best);
  const double s = y0 < 0.0 ? -1.0 : 1.0;
  const double ym = s * corr(x, c0, w, best - 1), yp = s * corr(x, c0, w, best + 1);
  const double den = ym - 2.0 * s * y0 + yp;
  double delta = 0.0;
  if (den < 0.0) delta = std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5);
  return {best + delta, y0};
}

struct Fit {
  double a = 0.0, b = 0.0, rms = 0.0, worst = 0.0;
  int worst_i = -1;
};

/// Least squares t_k = a + b k over the kept echoes.
Fit fitLine(const std::vector<double>& k, const std::vector<double>& t,
            const std::vector<bool>& keep) {
  double n = 0, sk = 0, st = 0, skk = 0, skt = 0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (!keep[i]) continue;
    n += 1;
    sk += k[i];
    st += t[i];
    skk += k[i] * k[i];
    skt += k[i] * t[i];
  }
  Fit f;
  const double den = n * skk - sk * sk;
  if (n < 2 || den == 0.0) return f;
  f.b = (n * skt - sk * st) / den;
  f.a = (st - f.b * sk) / n;
  double ss = 0.0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (!keep[i]) continue;
    const double r = std::abs(t[i] - f.a - f.b * k[i]);
    ss += r * r;
    if (r > f.worst) {
      f.worst = r;
      f.worst_i = static_cast<int>(i);
    }
  }
  f.rms = std::sqrt(ss / n);
  return f;
}

}  // namespace

EchoAnalysis EchoAnalyzer::analyze(const std::vector<float>& samples, double fs) {
  EchoAnalysis out;
  try {
    const int n = static_cast<int>(samples.size());
    if (!(fs > 0.0) || !std::isfinite(fs)) {
      out.reason = "invalid sample rate";
      return out;
    }
    if (n < 256) {
      out.reason = "A-scan too short";
      return out;
    }
    x_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double v = samples[static_cast<std::size_t>(i)];
      if (!std::isfinite(v)) {
        out.reason = "A-scan has non-finite samples";
        return out;
      }
      x_[static_cast<std::size_t>(i)] = v;
    }
    const double period = fs / cfg_.center_frequency_hz;  // samples
    const int half = std::max(1, static_cast<int>(std::lround(period / 2)));

    // Noise: lower quartile of block RMS (most blocks past the train are noise).
    constexpr int kBlock = 64;
    blocks_.clear();
    for (int b = 0; b + kBlock <= n; b += kBlock) {
      double s = 0.0;
      for (int i = b; i < b + kBlock; ++i) s += x_[i] * x_[i];
      blocks_.push_back(std::sqrt(s / kBlock));
    }
    std::nth_element(blocks_.begin(), blocks_.begin() + static_cast<long>(blocks_.size() / 4),
                     blocks_.end());
    const double sigma = std::max(blocks_[blocks_.size() / 4], 1e-12);
    out.noise_sigma = sigma;

    // Envelope: quadrature demodulation at the centre frequency, averaged over
    // exactly one carrier period (which cancels the 2 f0 term): one smooth
    // hump per echo whatever the carrier phase, unlike a moving RMS.
    const int win = std::max(2, static_cast<int>(std::lround(period)));
    prefix_.assign(2 * (static_cast<std::size_t>(n) + 1), 0.0);
    double* pc = prefix_.data();
    double* ps = prefix_.data() + n + 1;
    const double w0 = 2.0 * M_PI * cfg_.center_frequency_hz / fs;
    for (int i = 0; i < n; ++i) {
      pc[i + 1] = pc[i] + x_[i] * std::cos(w0 * i);
      ps[i + 1] = ps[i] + x_[i] * std::sin(w0 * i);
    }
    env_.assign(static_cast<std::size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) {
      const int a = std::clamp(i - win / 2, 0, n - win), b = a + win;
      const double c = (pc[b] - pc[a]) / win, sn = (ps[b] - ps[a]) / win;
      env_[i] = 2.0 * std::sqrt(c * c + sn * sn);
    }

    // Candidates: local envelope maxima above the threshold, after the gate.
    const double v = cfg_.speed_of_sound_mps;
    const double min_sp = 2.0 * cfg_.min_thickness_mm * 1e-3 / v * fs;  // samples
    const double max_sp = 2.0 * cfg_.max_thickness_mm * 1e-3 / v * fs;
    const int gate = std::max(1, static_cast<int>(cfg_.gate_start_s * fs));
    cand_.clear();
    // Non-maximum suppression radius: one period, or half the thinnest spacing.
    const int nms = std::max(win, static_cast<int>(0.5 * min_sp));
    for (int i = std::max(gate, 1); i + 1 < n; ++i) {
      if (env_[i] < env_[i - 1] || env_[i] < env_[i + 1]) continue;
      bool is_max = true;
      for (int j = std::max(0, i - nms); j <= std::min(n - 1, i + nms) && is_max; ++j) {
        if (env_[j] > env_[i] || (env_[j] == env_[i] && j < i)) is_max = false;
      }
      if (!is_max) continue;
      double amp = 0.0;
      for (int j = std::max(0, i - half); j <= std::min(n - 1, i + half); ++j) {
        amp = std::max(amp, std::abs(x_[j]));
      }
      if (amp < cfg_.echo_snr_min * sigma) continue;
      cand_.push_back({i, amp});
    }
    if (cand_.empty()) {
      out.reason = "no echoes above noise";
      return out;
    }

    // Train: start s, spacing from a later candidate j. A hypothesis must be
    // a real periodicity of the waveform (normalized correlation of three
    // spacings of signal with itself one spacing later >= 0.6; this rejects
    // the half spacing that overlapping echo tails suggest), then the one
    // with the most consecutive equally spaced candidates wins, ties to the
    // smaller spacing (its double has fewer members).
    // Best normalized correlation over lags L0 +- 3 of three spacings of
    // signal from `start` with itself one spacing later; the lag in `lag`.
    auto periodicity = [&](int start, int L0, int& lag) {
      double best = -1.0;
      for (int L = std::max(1, L0 - 3); L <= L0 + 3; ++L) {
        const int a = std::max(0, start - half);
        const int b = std::min(n - L, start + 3 * L + half);
        double sxy = 0.0, sxx = 0.0, syy = 0.0;
        for (int i = a; i < b; ++i) {
          sxy += x_[i] * x_[i + L];
          sxx += x_[i] * x_[i];
          syy += x_[i + L] * x_[i + L];
        }
        const double rho = sxy / std::sqrt(std::max(1e-300, sxx * syy));
        if (rho > best) {
          best = rho;
          lag = L;
        }
      }
      return best;
    };
    const int nc = static_cast<int>(cand_.size());
    int best_start = -1, best_count = 0;
    double best_sp = 0.0;
    for (int s = 0; s < std::min(nc, 6); ++s) {
      for (int j = s + 1; j < std::min(nc, s + 7); ++j) {
        const int sp0 = cand_[j].index - cand_[s].index;
        if (sp0 < min_sp * 0.9 || sp0 > max_sp * 1.1) continue;
        int sp = sp0;
        const double best_rho = periodicity(cand_[s].index, sp0, sp);
        if (best_rho < 0.6) continue;
        const double tol = std::max(3.0, 0.04 * sp);
        int count = 1, m = s;
        double last = cand_[s].index;
        for (;;) {
          const double want = last + sp;
          int hit = -1;
          double hit_err = tol + 1.0;
          for (int q = m + 1; q < nc && cand_[q].index <= want + tol; ++q) {
            const double err = std::abs(cand_[q].index - want);
            if (err <= tol && err < hit_err) {
              hit = q;
              hit_err = err;
            }
          }
          if (hit < 0) break;
          ++count;
          m = hit;
          last = cand_[hit].index;
        }
        if (count > best_count || (count == best_count && sp < best_sp)) {
          best_count = count;
          best_start = s;
          best_sp = sp;
        }
      }
    }
    // Echoes that overlap (thin walls, long pulses) may leave envelope peaks
    // at only every second or third echo: if the waveform is as periodic at
    // a submultiple of the spacing, that is the true spacing.
    if (best_start >= 0) {
      // From the train's first member and from its second (the first may be
      // the opposite-polarity interface echo).
      const int s0 = cand_[best_start].index;
      const int s1 = s0 + static_cast<int>(best_sp);
      int base_lag = 0;
      const double rho_sp = std::max(periodicity(s0, static_cast<int>(best_sp), base_lag),
                                     periodicity(s1, static_cast<int>(best_sp), base_lag));
      for (int m = 3; m >= 2; --m) {
        const int L0 = static_cast<int>(std::lround(best_sp / m));
        if (L0 < min_sp * 0.9) continue;
        int lag = L0, lag1 = L0;
        const double r0 = periodicity(s0, L0, lag);
        const double r1 = periodicity(s1, L0, lag1);
        if (r1 > r0) lag = lag1;
        const double rho = std::max(r0, r1);
        if (rho >= 0.6 && rho >= rho_sp - 0.05) {
          best_sp = lag;
          const int room = (n - 1 - cand_[best_start].index) / std::max(1, lag);
          best_count = std::min(best_count * m, room + 1);
          break;
        }
      }
    }
    if (best_start < 0 || best_count < 2) {
      out.echo_count = best_start < 0 ? 1 : best_count;
      out.reason = "too few echoes: " + std::to_string(out.echo_count) + " < " +
                   std::to_string(cfg_.min_echoes);
      out.first_echo_snr = cand_.front().amplitude / sigma;
      return out;
    }

    // Precise timing against a template echo: every later echo's lag by
    // cross-correlation (positive peak, parabolic refinement), then a least-
    // squares line through the echo times, dropping outliers while more than
    // min_echoes remain.
    const int w = std::max(half, static_cast<int>(std::min(0.45 * best_sp, 2.0 * period)));
    struct Timing {
      Fit fit;
      int kept = 0;
      int c0 = 0;
    };
    std::vector<double> ks, ts;
    std::vector<bool> keep;
    ks.reserve(static_cast<std::size_t>(cfg_.max_echoes));
    ts.reserve(static_cast<std::size_t>(cfg_.max_echoes));
    auto timeTrain = [&](int c0, int count) {
      Timing tm;
      tm.c0 = c0;
      const int used = std::min(count, cfg_.max_echoes);
      ks.assign(1, 0.0);
      ts.assign(1, 0.0);
      double sp_est = best_sp;
      for (int k = 1; k < used; ++k) {
        const int centre = static_cast<int>(std::lround(ts.back() + sp_est));
        if (c0 + centre + w >= n) break;
        const LagPeak p = bestLag(x_, c0, w, centre - half, centre + half, true);
        ks.push_back(k);
        ts.push_back(p.lag);
        sp_est = p.lag / k;
      }
      keep.assign(ks.size(), true);
      tm.kept = static_cast<int>(ks.size());
      tm.fit = fitLine(ks, ts, keep);
      while (tm.kept > cfg_.min_echoes && tm.fit.worst > cfg_.max_residual_samples &&
             tm.fit.worst_i > 0) {
        keep[static_cast<std::size_t>(tm.fit.worst_i)] = false;
        --tm.kept;
        tm.fit = fitLine(ks, ts, keep);
      }
      return tm;
    };
    // Template: the train's first echo, unless it has the opposite polarity
    // of the next one (the interface echo) -- then the second. When the
    // first overlaps the interface echo (thin wall, long pulse) its shape is
    // distorted; the second is tried too and the better-fitting kept.
    const int c_first = cand_[best_start].index;
    const int lag1 = static_cast<int>(std::lround(best_sp));
    const LagPeak p1 = bestLag(x_, c_first, w, lag1 - half, lag1 + half, false);
    const int c_second = c_first + static_cast<int>(std::lround(p1.lag));
    Timing tm;
    if (p1.value < 0.0) {
      out.interface_echo_dropped = true;
      tm = timeTrain(c_second, best_count - 1);
    } else {
      tm = timeTrain(c_first, best_count);
      if (tm.fit.worst > cfg_.max_residual_samples && best_count - 1 >= cfg_.min_echoes) {
        const Timing alt = timeTrain(c_second, best_count - 1);
        if (alt.fit.worst < tm.fit.worst) tm = alt;
      }
    }
    const Fit& f = tm.fit;
    const int kept = tm.kept;
    const int c0 = tm.c0;
    out.echo_count = kept;
    double amp0 = 0.0;
    for (int j = std::max(0, c0 - half); j <= std::min(n - 1, c0 + half); ++j) {
      amp0 = std::max(amp0, std::abs(x_[j]));
    }
    out.first_echo_snr = amp0 / sigma;
    out.residual_rms_samples = f.rms;
    if (kept < cfg_.min_echoes) {
      out.reason = "too few echoes: " + std::to_string(kept) + " < " +
                   std::to_string(cfg_.min_echoes);
      return out;
    }
    if (f.worst > cfg_.max_residual_samples || !(f.b > 0.0)) {
      out.reason = fmt("echoes not equally spaced (residual %.2f samples > %.2f)", f.worst,
                       cfg_.max_residual_samples);
      return out;
    }
    out.spacing_s = f.b / fs;
    out.thickness_mm = 0.5 * v * out.spacing_s * 1e3;
    if (out.thickness_mm < cfg_.min_thickness_mm || out.thickness_mm > cfg_.max_thickness_mm) {
      out.reason = fmt("thickness %.3f mm outside [%.3f, ", out.thickness_mm,
                       cfg_.min_thickness_mm) +
                   fmt("%.3f] mm", cfg_.max_thickness_mm);
      return out;
    }
    out.valid = true;
    return out;
  } catch (const std::exception& e) {
    out.valid = false;
    out.reason = std::string("internal error: ") + e.what();
    return out;
  }
}

}  // namespace aerondt::ut_thickness
