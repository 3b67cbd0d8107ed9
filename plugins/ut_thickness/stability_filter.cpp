#include "stability_filter.hpp"

#include <algorithm>
#include <cstdio>

namespace aerondt::ut_thickness {

StabilityFilter::StabilityFilter(StabilityConfig cfg) : cfg_(cfg) {
  cfg_.window = std::clamp(cfg_.window, 1, kMaxWindow);
}

void StabilityFilter::reset() {
  count_ = 0;
  head_ = 0;
}

StabilityVerdict StabilityFilter::add(bool good, double thickness_mm) {
  StabilityVerdict v;
  if (!good) {
    reset();
    v.reason = "reading not good";
    return v;
  }
  values_[static_cast<std::size_t>(head_)] = thickness_mm;
  head_ = (head_ + 1) % cfg_.window;
  count_ = std::min(count_ + 1, cfg_.window);
  if (count_ < cfg_.window) {
    v.reason = "filling window " + std::to_string(count_) + "/" + std::to_string(cfg_.window);
    return v;
  }
  double lo = values_[0], hi = values_[0], sum = 0.0;
  for (int i = 0; i < cfg_.window; ++i) {
    const double x = values_[static_cast<std::size_t>(i)];
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
  }
  v.mean_mm = sum / cfg_.window;
  if (hi - lo > cfg_.tolerance_mm) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "unstable: spread %.3f mm over %d readings > %.3f mm",
                  hi - lo, cfg_.window, cfg_.tolerance_mm);
    v.reason = buf;
    return v;
  }
  v.stable = true;
  return v;
}

}  // namespace aerondt::ut_thickness
