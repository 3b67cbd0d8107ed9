// Hot paths that must not allocate once warmed up (STYLE.md: control ticks,
// logging at full rate): FlightLog::row and Executor::step. Counted with a
// replaced global operator new, armed only inside the measured window.
#include "aerondt/log/flight_log.hpp"
#include "aerondt/runtime/executor.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return ::operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace aerondt {
namespace {

struct CountAllocations {
  CountAllocations() {
    g_allocations = 0;
    g_counting = true;
  }
  ~CountAllocations() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

TEST(NoAlloc, CounterSeesAllocations) {  // so the tests below can fail
  CountAllocations c;
  auto p = std::make_unique<std::vector<double>>(100);
  EXPECT_GE(c.count(), 2);
}

TEST(NoAlloc, FlightLogRowsIncludingChunkFlushes) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("aerondt_test_noalloc_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  {
    FlightLog log(path, {"x_m", "y_m", "z_m", "force_n", "state"});
    std::vector<double> v = {0.1, -2.0 / 3.0, 1e-9, 12345.678, 4};
    log.row(0.0, v);  // warm-up
    long n = 0;
    {
      CountAllocations c;
      // ~60 bytes per row: 20000 rows cross the 64 KiB flush size many times.
      for (int i = 1; i <= 20000; ++i) {
        v[0] = 0.001 * i;
        log.row(0.005 * i, v);
      }
      n = c.count();
    }
    EXPECT_EQ(n, 0);
    EXPECT_EQ(log.rows(), 20001u);
  }
  std::filesystem::remove(path);
}

TEST(NoAlloc, ExecutorSteps) {
  SimClock clock;
  Executor ex(1000.0, clock);
  double acc = 0.0;
  ex.add("a", 1000.0, [&](double t) { acc += t; });
  ex.add("b", 200.0, [&](double t) { acc -= 0.5 * t; });
  ex.step();
  long n = 0;
  {
    CountAllocations c;
    for (int i = 0; i < 5000; ++i) ex.step();
    n = c.count();
  }
  EXPECT_EQ(n, 0);
  EXPECT_NE(acc, 0.0);
}

}  // namespace
}  // namespace aerondt
