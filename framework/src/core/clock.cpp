#include "aerondt/core/clock.hpp"

#include <chrono>

namespace aerondt {

namespace {
long long steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

WallClock::WallClock() : start_ns_(steadyNs()) {}

double WallClock::now_s() const { return static_cast<double>(steadyNs() - start_ns_) * 1e-9; }

}  // namespace aerondt
