// Injected clocks: control and simulation code never reads the wall clock.
// SimClock is advanced by the executor as fast as the CPU allows and is
// deterministic; WallClock paces real hardware.
#pragma once

namespace aerondt {

class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual double now_s() const = 0;
  /// True when time only moves when advance() is called.
  [[nodiscard]] virtual bool simulated() const = 0;
};

class SimClock final : public Clock {
 public:
  explicit SimClock(double start_s = 0.0) : t_(start_s) {}
  [[nodiscard]] double now_s() const override { return t_; }
  [[nodiscard]] bool simulated() const override { return true; }
  void set(double t_s) { t_ = t_s; }

 private:
  double t_;
};

class WallClock final : public Clock {
 public:
  WallClock();
  [[nodiscard]] double now_s() const override;  ///< seconds since construction
  [[nodiscard]] bool simulated() const override { return false; }

 private:
  long long start_ns_;
};

}  // namespace aerondt
