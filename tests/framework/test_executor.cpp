// Executor: order within a tick, exact rates, divisibility, determinism.
#include "aerondt/runtime/executor.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace aerondt {
namespace {

TEST(Executor, RunsModulesInInsertionOrderWithinATick) {
  SimClock clock;
  Executor ex(200.0, clock);
  std::vector<std::string> trace;
  // Added deliberately in an order that is neither by rate nor by name.
  ex.add("ctrl", 100.0, [&](double) { trace.push_back("ctrl"); });
  ex.add("sim", 200.0, [&](double) { trace.push_back("sim"); });
  ex.add("ref", 50.0, [&](double) { trace.push_back("ref"); });
  ex.step();  // tick 0: every module
  EXPECT_EQ(trace, (std::vector<std::string>{"ctrl", "sim", "ref"}));
  trace.clear();
  ex.step();  // tick 1: 200 Hz only
  EXPECT_EQ(trace, std::vector<std::string>{"sim"});
  trace.clear();
  ex.step();  // tick 2: 200 and 100 Hz
  EXPECT_EQ(trace, (std::vector<std::string>{"ctrl", "sim"}));
  EXPECT_EQ(ex.order(), (std::vector<std::string>{"ctrl", "sim", "ref"}));
}

TEST(Executor, ExactRatesOverTenSeconds) {
  SimClock clock(3.0);  // non-zero start: times are offsets from it
  Executor ex(1000.0, clock);
  int n1000 = 0, n200 = 0, n100 = 0, n50 = 0;
  double last50 = -1.0;
  bool clock_matches = true;
  ex.add("sim", 1000.0, [&](double t) {
    ++n1000;
    clock_matches = clock_matches && clock.now_s() == t;
  });
  ex.add("fast", 200.0, [&](double) { ++n200; });
  ex.add("mid", 100.0, [&](double) { ++n100; });
  ex.add("slow", 50.0, [&](double t) {
    ++n50;
    last50 = t;
  });
  EXPECT_FALSE(ex.runUntil({}, 13.0));
  EXPECT_EQ(n1000, 10000);
  EXPECT_EQ(n200, 2000);
  EXPECT_EQ(n100, 1000);
  EXPECT_EQ(n50, 500);
  EXPECT_TRUE(clock_matches);
  EXPECT_EQ(ex.tick(), 10000u);
  // No drift: t = t0 + tick / rate, not a sum of 10000 periods.
  EXPECT_DOUBLE_EQ(ex.now_s(), 13.0);
  EXPECT_DOUBLE_EQ(clock.now_s(), 13.0);
  EXPECT_DOUBLE_EQ(last50, 3.0 + 499.0 / 50.0);
  EXPECT_EQ(ex.stats().ticks, 10000u);
  EXPECT_EQ(ex.stats().overruns, 0u);  // never with a SimClock
}

TEST(Executor, RateThatDoesNotDivideTheBaseRateIsRejected) {
  SimClock clock;
  Executor ex(200.0, clock);
  try {
    ex.add("odd", 30.0, [](double) {});
    FAIL() << "30 Hz accepted on a 200 Hz grid";
  } catch (const std::invalid_argument& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("'odd'"), std::string::npos) << s;
    EXPECT_NE(s.find("does not divide the base rate 200 Hz"), std::string::npos) << s;
  }
  EXPECT_THROW(ex.add("faster", 400.0, [](double) {}), std::invalid_argument);
  EXPECT_THROW(ex.add("zero", 0.0, [](double) {}), std::invalid_argument);
  EXPECT_THROW(ex.add("empty", 100.0, Executor::Task{}), std::invalid_argument);
  ex.add("ok", 40.0, [](double) {});
  EXPECT_THROW(ex.add("ok", 40.0, [](double) {}), std::invalid_argument);  // name twice
  EXPECT_THROW(Executor(-1.0, clock), std::invalid_argument);
}

TEST(Executor, RunUntilStopsWhenTheConditionHolds) {
  SimClock clock;
  Executor ex(100.0, clock);
  int calls = 0;
  ex.add("count", 100.0, [&](double) { ++calls; });
  EXPECT_TRUE(ex.runUntil([&] { return calls == 37; }, 10.0));
  EXPECT_EQ(calls, 37);
  EXPECT_DOUBLE_EQ(ex.now_s(), 0.37);
}

std::vector<double> runTrace() {
  SimClock clock;
  Executor ex(200.0, clock);
  std::vector<double> trace;
  double x = 1.0;
  ex.add("a", 200.0, [&](double t) { x = 0.5 * x + t; });
  ex.add("b", 50.0, [&](double t) { trace.push_back(x * t); });
  (void)ex.runUntil({}, 2.0);
  return trace;
}

TEST(Executor, SimulatedRunsAreBitForBitRepeatable) {
  const auto a = runTrace();
  const auto b = runTrace();
  ASSERT_EQ(a.size(), 100u);
  EXPECT_EQ(a, b);
}

TEST(Executor, WallClockPacesAndRecordsJitter) {
  WallClock clock;
  Executor ex(200.0, clock);
  int calls = 0;
  ex.add("hw", 200.0, [&](double) { ++calls; });
  (void)ex.runUntil({}, ex.now_s() + 0.05);  // 10 ticks, 50 ms
  EXPECT_EQ(calls, 10);
  // The 10th tick starts 45 ms after the first: the executor must have slept.
  EXPECT_GE(clock.now_s(), ex.now_s() - 0.005 - 1e-6);
  EXPECT_GE(ex.stats().max_jitter_s, 0.0);
  EXPECT_GE(ex.stats().max_jitter_s, ex.stats().mean_jitter_s);
}

TEST(Executor, WallClockCountsOverruns) {
  WallClock clock;
  Executor ex(1000.0, clock);
  int calls = 0;
  // Busy for 3 ms in a 1 ms period: the following ticks start late.
  ex.add("slow", 1000.0, [&](double) {
    ++calls;
    const double until = clock.now_s() + 0.003;
    while (clock.now_s() < until) {
    }
  });
  (void)ex.runUntil({}, ex.now_s() + 0.005);
  EXPECT_EQ(calls, 5);
  EXPECT_GE(ex.stats().overruns, 3u);
  EXPECT_GT(ex.stats().max_jitter_s, 0.002);
}

}  // namespace
}  // namespace aerondt
