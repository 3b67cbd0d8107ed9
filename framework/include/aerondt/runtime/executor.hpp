// Multi-rate executor: runs modules at their own rates (the paper's 200 / 100
// / 50 Hz, the simulator's 1 kHz) on an integer tick grid of a base rate.
// Order within a tick is fixed: modules run in the order they were added
// (document it where you add them). With a SimClock it runs as fast as the CPU
// allows and is deterministic; with a WallClock it sleeps to pace hardware and
// records overruns and jitter.
#pragma once

#include "aerondt/core/clock.hpp"
#include "aerondt/core/deadline.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace aerondt {

struct ExecutorStats {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;     ///< ticks that started later than one base period
  double max_jitter_s = 0.0;      ///< wall clock only
  double mean_jitter_s = 0.0;
};

class Executor {
 public:
  using Task = std::function<void(double t_s)>;

  /// base_rate_hz: the grid; every module rate must divide it exactly.
  Executor(double base_rate_hz, SimClock& clock);
  Executor(double base_rate_hz, WallClock& clock);

  /// Adds a module; throws std::invalid_argument if rate_hz does not divide the base rate.
  void add(std::string name, double rate_hz, Task task);

  /// Runs one base tick at the current time, then advances the time.
  void step();
  /// Steps until `until()` returns true or time reaches t_end_s. Returns true
  /// if `until` was met.
  bool runUntil(const std::function<bool()>& until, double t_end_s);

  [[nodiscard]] double now_s() const;
  [[nodiscard]] std::uint64_t tick() const { return tick_; }
  [[nodiscard]] double period_s() const { return 1.0 / base_rate_hz_; }
  [[nodiscard]] const ExecutorStats& stats() const { return stats_; }
  [[nodiscard]] std::vector<std::string> order() const;

 private:
  struct Module {
    std::string name;
    std::uint64_t divider;
    Task task;
  };
  double base_rate_hz_;
  SimClock* sim_ = nullptr;
  WallClock* wall_ = nullptr;
  double t0_s_ = 0.0;
  std::uint64_t tick_ = 0;
  std::vector<Module> modules_;
  ExecutorStats stats_;
};

}  // namespace aerondt
