// Test-only stand-in for the "ut_multi_echo" NdtSensor while that plugin is
// not built: thickness from the echo-to-echo spacing by autocorrelation of the
// A-scan after the delay-line echo, good and stable after 5 consistent
// readings. Used only when AERONDT_HAVE_UT_THICKNESS is not defined.
#pragma once

#include "aerondt/interfaces/ndt_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace aerondt::test {

class SimpleEchoSensor final : public NdtSensor {
 public:
  void reset() override { window_.clear(); }

  NdtMeasurement process(const RawNdtReading& raw) override {
    NdtMeasurement m;
    m.t_s = raw.t_s;
    const auto n = static_cast<int>(raw.samples.size());
    const int start = static_cast<int>(2.6e-6 * raw.sample_rate_hz);  // past the delay-line echo
    const int min_lag = static_cast<int>(2 * 0.5e-3 / v_ * raw.sample_rate_hz);
    const int max_lag = static_cast<int>(2 * 30e-3 / v_ * raw.sample_rate_hz);
    if (n < start + 2 * max_lag / 4) {
      m.reason = "short A-scan";
      return finish(m);
    }
    double peak = 0.0;
    for (int i = start; i < n; ++i) peak = std::max(peak, std::abs(double(raw.samples[i])));
    if (peak < 0.15) {
      m.reason = "no echoes";
      return finish(m);
    }
    auto ac = [&](int lag) {
      double s = 0.0;
      for (int i = start; i + lag < n; ++i) s += double(raw.samples[i]) * raw.samples[i + lag];
      return s;
    };
    int best = -1;
    double best_v = 0.0;
    for (int lag = min_lag; lag < std::min(max_lag, n - start - 1); ++lag) {
      const double v = ac(lag);
      if (v > best_v) {
        best_v = v;
        best = lag;
      }
    }
    if (best <= min_lag) {
      m.reason = "no echo train";
      return finish(m);
    }
    const double a = ac(best - 1), b = best_v, c = ac(best + 1);
    const double den = a - 2 * b + c;
    const double frac = std::abs(den) > 1e-12 ? 0.5 * (a - c) / den : 0.0;
    const double dt = (best + frac) / raw.sample_rate_hz;
    m.valid = true;
    m.thickness_mm = 0.5 * v_ * dt * 1e3;
    m.quality = std::min(1.0, peak);
    m.echo_count = 3;
    return finish(m);
  }

 private:
  NdtMeasurement finish(NdtMeasurement m) {
    if (!m.valid) {
      window_.clear();
      return m;
    }
    window_.push_back(m.thickness_mm);
    if (window_.size() > 5) window_.pop_front();
    const auto [lo, hi] = std::minmax_element(window_.begin(), window_.end());
    m.good_and_stable = window_.size() == 5 && *hi - *lo < 0.03;
    if (!m.good_and_stable) m.reason = "settling";
    return m;
  }
  double v_ = 5920.0;
  std::deque<double> window_;
};

}  // namespace aerondt::test
