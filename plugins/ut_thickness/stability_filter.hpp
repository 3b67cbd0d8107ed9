// "Good and stable" filter (the paper relied on the vendor's; this is ours):
// a reading is good when it is valid and its first back-wall echo is strong
// enough; the output is good and stable when the last `window` readings were
// all good and their thicknesses agree within `tolerance_mm`.
#pragma once

#include <array>
#include <string>

namespace aerondt::ut_thickness {

struct StabilityConfig {
  int window = 5;               ///< readings (at 20 Hz: 0.25 s)
  double tolerance_mm = 0.02;   ///< max - min over the window
};

struct StabilityVerdict {
  bool stable = false;
  double mean_mm = 0.0;   ///< over the window when stable
  std::string reason;     ///< why not stable
};

class StabilityFilter {
 public:
  static constexpr int kMaxWindow = 64;
  explicit StabilityFilter(StabilityConfig cfg = {});
  void reset();
  /// Adds one reading (good or not) and judges the window. No allocation
  /// except the reason text.
  StabilityVerdict add(bool good, double thickness_mm);

 private:
  StabilityConfig cfg_;
  std::array<double, kMaxWindow> values_{};
  int count_ = 0;  // consecutive good readings, capped at window
  int head_ = 0;
};

}  // namespace aerondt::ut_thickness
