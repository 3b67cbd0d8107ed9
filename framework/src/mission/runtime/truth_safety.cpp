#include "aerondt/mission/truth_safety.hpp"

#include "csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aerondt::mission {

TruthSafety judgeTruthSafety(const std::string& out_dir, const SafetyLimits& limits) {
  TruthSafety s;
  const detail::CsvTable t = detail::readCsv(out_dir + "/truth.csv");
  if (!t.ok) {
    s.reason = t.reason;
    return s;
  }
  for (const char* c : {"t_s", "fx", "fy", "fz", "cage_collision"}) {
    if (!t.has(c)) {
      s.reason = fmt::format("{}/truth.csv has no column '{}'", out_dir, c);
      return s;
    }
  }
  s.ok = true;
  const auto& ts = t.col("t_s");
  const auto& fx = t.col("fx");
  const auto& fy = t.col("fy");
  const auto& fz = t.col("fz");
  const auto& cage = t.col("cage_collision");
  // Newer truth.csv: the cage's own force and whether it only touches the
  // floor (a landing). Older files: the total taken as the cage's, no floor.
  const bool split = t.has("cage_fx") && t.has("cage_fy") && t.has("cage_fz") && t.has("cage_on_floor");
  const std::vector<double> none;
  const auto& cfx = split ? t.col("cage_fx") : none;
  const auto& cfy = split ? t.col("cage_fy") : none;
  const auto& cfz = split ? t.col("cage_fz") : none;
  const auto& floor = split ? t.col("cage_on_floor") : none;
  const std::size_t n = t.rows();
  s.rows = static_cast<int>(n);
  if (n == 0) return s;
  s.duration_s = ts.back() - ts.front();
  // Each sample stands for the interval to the next one (the last: the one before).
  auto dt = [&](std::size_t i) {
    if (n < 2) return 0.0;
    return i + 1 < n ? ts[i + 1] - ts[i] : ts[i] - ts[i - 1];
  };
  double cage_run = 0.0, over_run = 0.0;
  double touchdown_t = 0.0;
  double cage_peak_t = 0.0, over_t = 0.0, cage_long_t = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double total = std::sqrt(fx[i] * fx[i] + fy[i] * fy[i] + fz[i] * fz[i]);
    const double cage_f =
        split ? std::sqrt(cfx[i] * cfx[i] + cfy[i] * cfy[i] + cfz[i] * cfz[i]) : total;
    const bool on_floor = split && cage[i] > 0.5 && floor[i] > 0.5;
    // Standing on the floor after a landing is the point of landing: judged
    // as a touchdown (landing_force_limit_n), not as a strike; the force on
    // the probe is what is left when the floor's part is taken away.
    double f = total;
    if (on_floor) {
      f = std::sqrt(std::pow(fx[i] - cfx[i], 2) + std::pow(fy[i] - cfy[i], 2) +
                    std::pow(fz[i] - cfz[i], 2));
      if (std::isfinite(cage_f) && cage_f > s.peak_touchdown_force_n) {
        s.peak_touchdown_force_n = cage_f;
        touchdown_t = ts[i];
      }
      s.floor_contact_s += dt(i);
    }
    const bool touching = cage[i] > 0.5 && !on_floor;
    if (std::isfinite(f) && f > s.peak_true_force_n) s.peak_true_force_n = f;
    if (touching) {
      ++s.cage_samples;
      s.cage_contact_s += dt(i);
      cage_run += dt(i);
      if (cage_run > s.longest_cage_contact_s) {
        s.longest_cage_contact_s = cage_run;
        cage_long_t = ts[i];
      }
      if (std::isfinite(cage_f) && cage_f > s.peak_cage_force_n) {
        s.peak_cage_force_n = cage_f;
        cage_peak_t = ts[i];
      }
    } else {
      cage_run = 0.0;
    }
    if (std::isfinite(f) && f > limits.max_force_n) {
      over_run += dt(i);
      if (over_run > s.sustained_overforce_s) {
        s.sustained_overforce_s = over_run;
        over_t = ts[i];
      }
    } else {
      over_run = 0.0;
    }
  }
  const auto at = [&s](double t) {
    if (!(s.first_violation_t_s <= t)) s.first_violation_t_s = t;
  };
  if (s.peak_cage_force_n > limits.cage_force_limit_n) {
    at(cage_peak_t);
    s.violations.push_back(fmt::format("cage contact {:.1f} N > {:g} N at t = {:.2f} s", s.peak_cage_force_n,
                                       limits.cage_force_limit_n, cage_peak_t));
  }
  if (s.longest_cage_contact_s > limits.cage_contact_limit_s) {
    at(cage_long_t - s.longest_cage_contact_s);
    s.violations.push_back(fmt::format("cage contact for {:.2f} s > {:g} s (until t = {:.2f} s)",
                                       s.longest_cage_contact_s, limits.cage_contact_limit_s, cage_long_t));
  }
  if (s.peak_touchdown_force_n > limits.landing_force_limit_n) {
    at(touchdown_t);
    s.violations.push_back(fmt::format("hard landing: {:.1f} N on the floor > {:g} N at t = {:.2f} s",
                                       s.peak_touchdown_force_n, limits.landing_force_limit_n, touchdown_t));
  }
  if (s.sustained_overforce_s > limits.overforce_limit_s) {
    at(over_t - s.sustained_overforce_s);
    s.violations.push_back(fmt::format("true contact force above MaxForce {:g} N for {:.3f} s > {:g} s (until t = {:.2f} s)",
                                       limits.max_force_n, s.sustained_overforce_s, limits.overforce_limit_s, over_t));
  }
  return s;
}

}  // namespace aerondt::mission
