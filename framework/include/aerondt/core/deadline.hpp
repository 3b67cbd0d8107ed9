// Every long operation takes a Deadline (compute time, steady clock) and may
// report progress, so no call can hang and long ones show where they are.
#pragma once

#include <chrono>
#include <functional>
#include <limits>
#include <string>

namespace aerondt {

class Deadline {
 public:
  using clock = std::chrono::steady_clock;
  /// No limit.
  Deadline() : end_(clock::time_point::max()) {}
  static Deadline in(double seconds) {
    Deadline d;
    d.end_ = clock::now() + std::chrono::duration_cast<clock::duration>(
                                std::chrono::duration<double>(seconds));
    return d;
  }
  static Deadline never() { return Deadline(); }
  [[nodiscard]] bool expired() const { return clock::now() >= end_; }
  [[nodiscard]] double remaining_s() const {
    if (end_ == clock::time_point::max()) return std::numeric_limits<double>::infinity();
    return std::chrono::duration<double>(end_ - clock::now()).count();
  }

 private:
  clock::time_point end_;
};

/// Progress report: fraction in [0, 1] and a short phase name. Must be cheap.
using ProgressFn = std::function<void(double fraction, const std::string& phase)>;

}  // namespace aerondt
