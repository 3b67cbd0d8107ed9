// FlightLog::row (shortest round-trip text, buffered) vs the obvious
// baseline, fprintf("%.17g") per value into a stdio FILE; and the cost of one
// Executor tick with four modules at 1000/200/100/50 Hz.
//   bench_framework   (compare BM_FlightLogRow with BM_FprintfRowBaseline)
#include "aerondt/log/flight_log.hpp"
#include "aerondt/runtime/executor.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

constexpr int kColumns = 24;  // about a flight-log row of the survey runtime

std::string tmpPath(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

std::vector<double> rowValues(int i) {
  std::vector<double> v(kColumns);
  for (int c = 0; c < kColumns; ++c) v[c] = 0.001 * i * (c + 1) - 0.37 * c;
  return v;
}

void BM_FlightLogRow(benchmark::State& state) {
  const std::string path = tmpPath("aerondt_bench_flight.csv");
  std::vector<std::string> cols;
  for (int c = 0; c < kColumns; ++c) {
    std::string name = "c";  // (not "c" + to_string: GCC 12 -Wrestrict false positive)
    name += std::to_string(c);
    cols.push_back(name);
  }
  aerondt::FlightLog log(path, cols);
  std::vector<double> v = rowValues(1);
  int i = 0;
  for (auto _ : state) {
    v[0] = 0.005 * ++i;
    log.row(0.005 * i, v);
  }
  state.SetItemsProcessed(state.iterations());
  std::filesystem::remove(path);
}
BENCHMARK(BM_FlightLogRow);

void BM_FprintfRowBaseline(benchmark::State& state) {
  const std::string path = tmpPath("aerondt_bench_fprintf.csv");
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::vector<double> v = rowValues(1);
  int i = 0;
  for (auto _ : state) {
    v[0] = 0.005 * ++i;
    std::fprintf(f, "%.17g", 0.005 * i);
    for (double x : v) std::fprintf(f, ",%.17g", x);
    std::fputc('\n', f);
  }
  state.SetItemsProcessed(state.iterations());
  std::fclose(f);
  std::filesystem::remove(path);
}
BENCHMARK(BM_FprintfRowBaseline);

void BM_ExecutorTick(benchmark::State& state) {
  aerondt::SimClock clock;
  aerondt::Executor ex(1000.0, clock);
  double acc = 0.0;
  ex.add("sim", 1000.0, [&](double t) { acc += t; });
  ex.add("ctrl", 200.0, [&](double t) { acc -= t; });
  ex.add("ref", 100.0, [&](double t) { acc += 0.5 * t; });
  ex.add("mission", 50.0, [&](double t) { acc -= 0.5 * t; });
  for (auto _ : state) {
    ex.step();
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExecutorTick);

}  // namespace

BENCHMARK_MAIN();
