// Multi-rate executor on an integer tick grid. Time is always computed as
// t0 + tick / base_rate (never accumulated), so there is no drift and a run
// with a SimClock is bit-for-bit repeatable.
//
// Wall clock: each tick sleeps until its scheduled start; tasks get the
// scheduled time (not the measured one), so they see the same grid as in
// simulation. A late tick (jitter = start - scheduled) is not skipped: the
// executor catches up without sleeping, and a tick later than one period
// counts as an overrun.
#include "aerondt/runtime/executor.hpp"

#include "aerondt/core/error.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace aerondt {

namespace {
double checkedBaseRate(double hz) {
  AERONDT_THROW_UNLESS(std::isfinite(hz) && hz > 0.0, "executor base rate (Hz)", hz);
  return hz;
}
}  // namespace

Executor::Executor(double base_rate_hz, SimClock& clock)
    : base_rate_hz_(checkedBaseRate(base_rate_hz)), sim_(&clock), t0_s_(clock.now_s()) {}

Executor::Executor(double base_rate_hz, WallClock& clock)
    : base_rate_hz_(checkedBaseRate(base_rate_hz)), wall_(&clock), t0_s_(clock.now_s()) {}

void Executor::add(std::string name, double rate_hz, Task task) {
  AERONDT_THROW_UNLESS(std::isfinite(rate_hz) && rate_hz > 0.0, "executor module", name,
                       "rate (Hz)", rate_hz);
  AERONDT_THROW_UNLESS(static_cast<bool>(task), "executor module", name, "has an empty task");
  const double ratio = base_rate_hz_ / rate_hz;
  const double divider = std::round(ratio);
  // Relative tolerance: rates like 1000/3 Hz are not representable exactly,
  // but anything further than 1e-9 from an integer divider is a real mismatch.
  AERONDT_THROW_UNLESS(
      divider >= 1.0 && std::abs(ratio - divider) <= 1e-9 * ratio,
      fmt::format("executor module '{}': rate {} Hz does not divide the base rate {} Hz exactly "
                  "(base/rate = {}); use a rate of base/N, e.g. {} or {} Hz",
                  name, rate_hz, base_rate_hz_, ratio,
                  base_rate_hz_ / std::max(1.0, std::floor(ratio)),
                  base_rate_hz_ / std::max(1.0, std::ceil(ratio))));
  for (const auto& m : modules_) {
    AERONDT_THROW_UNLESS(m.name != name, "executor module", name, "added twice");
  }
  modules_.push_back({std::move(name), static_cast<std::uint64_t>(divider), std::move(task)});
}

double Executor::now_s() const {
  return t0_s_ + static_cast<double>(tick_) / base_rate_hz_;
}

void Executor::step() {
  const double t = now_s();
  if (sim_ != nullptr) {
    sim_->set(t);
  } else {
    // Sleep until the tick's start on the steady clock, then measure lateness.
    const double ahead_s = t - wall_->now_s();
    if (ahead_s > 0.0) {
      std::this_thread::sleep_until(std::chrono::steady_clock::now() +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(ahead_s)));
    }
    const double late_s = std::max(0.0, wall_->now_s() - t);
    if (late_s > period_s()) ++stats_.overruns;
    stats_.max_jitter_s = std::max(stats_.max_jitter_s, late_s);
    const double n = static_cast<double>(stats_.ticks + 1);
    stats_.mean_jitter_s += (late_s - stats_.mean_jitter_s) / n;
  }
  // Fixed order within a tick: insertion order (see executor.hpp).
  for (auto& m : modules_) {
    if (tick_ % m.divider == 0) m.task(t);
  }
  ++tick_;
  ++stats_.ticks;
  if (sim_ != nullptr) sim_->set(now_s());
}

bool Executor::runUntil(const std::function<bool()>& until, double t_end_s) {
  // Last tick to run: the one starting strictly before t_end_s (with a small
  // tolerance so 1.0 s at 200 Hz is exactly 200 ticks).
  const double ticks_f = (t_end_s - t0_s_) * base_rate_hz_;
  const auto end_tick =
      ticks_f <= 0.0
          ? std::uint64_t{0}
          : static_cast<std::uint64_t>(std::ceil(ticks_f - 1e-9 * std::max(1.0, ticks_f)));
  if (until && until()) return true;
  while (tick_ < end_tick) {
    step();
    if (until && until()) return true;
  }
  return false;
}

std::vector<std::string> Executor::order() const {
  std::vector<std::string> out;
  out.reserve(modules_.size());
  for (const auto& m : modules_) out.push_back(m.name);
  return out;
}

}  // namespace aerondt
