#include "target_stats.hpp"

#include <algorithm>

namespace aerondt::mission::detail {

void TargetStats::reset(double t_s) {
  *this = TargetStats{};
  start_s_ = t_s;
}

void TargetStats::sample(bool measuring, double force_normal_n, double force_norm_n,
                         double tangent_error_m, const GroundTruth* truth) {
  if (std::isfinite(force_norm_n)) max_force_ = std::max(max_force_, force_norm_n);
  if (!measuring) return;
  ++n_;
  f_sum_ += force_normal_n;
  f_sq_ += force_normal_n * force_normal_n;
  yz_sum_ += tangent_error_m;
  if (truth && truth->probe_in_contact && truth->thickness_truth_mm > 0.0) {
    ++truth_n_;
    truth_sum_ += truth->thickness_truth_mm;
  }
}

void TargetStats::ndtReading(bool good_and_stable) {
  ++readings_;
  if (good_and_stable) ++good_;
}

void TargetStats::measurement(const NdtMeasurement& m) {
  measured_ = true;
  thickness_mm_ = m.thickness_mm;
  quality_ = m.quality;
}

TargetSummary TargetStats::summary(double t_end_s) const {
  TargetSummary s;
  s.measured = measured_;
  s.thickness_mm = thickness_mm_;
  s.quality = quality_;
  if (n_ > 0) {
    const double mean = f_sum_ / static_cast<double>(n_);
    s.force_mean_n = mean;
    s.force_std_n = std::sqrt(std::max(0.0, f_sq_ / static_cast<double>(n_) - mean * mean));
    s.contact_yz_error_m = yz_sum_ / static_cast<double>(n_);
  }
  s.max_force_n = max_force_;
  s.good_stable_fraction =
      readings_ > 0 ? static_cast<double>(good_) / static_cast<double>(readings_) : 0.0;
  s.thickness_truth_mm = truth_n_ > 0 ? truth_sum_ / static_cast<double>(truth_n_)
                                      : std::numeric_limits<double>::quiet_NaN();
  s.start_s = start_s_;
  s.end_s = t_end_s;
  return s;
}

}  // namespace aerondt::mission::detail
