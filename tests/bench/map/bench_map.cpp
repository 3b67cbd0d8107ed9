// OctoMap insertion figures (issue 6): our insertion against octomap's stock
// insertPointCloud and its best mode (discretize + lazy eval +
// updateInnerOccupancy), on the real room scan at 0.05 and 0.1 m and on a
// 1M-point multi-origin scan. Every case reports, besides its time,
//   speedup_vs_stock, speedup_vs_best   (same run, same machine)
// Environment: AERONDT_BENCH_SCAN=scan.pcd replaces the synthetic 1M-point
// survey (10 origins) by that scan, AERONDT_BENCH_SCAN_RES sets its resolution.
//   occupied_iou, free_iou              (voxel agreement with the stock map)
// Goal: >= 5x stock and >= 2x best at 0.05 m, occupied IoU >= 0.995, free >= 0.99;
// issue 14: fast >= 3x stock and fast_discrete >= 2x best on the room scan,
// the RGB-D frame and the terrain, in one run (the table printed at the end):
//   bench_map --benchmark_filter='room|rgbd|terrain'
#include "cloud_io.hpp"
#include "fast_insertion.hpp"
#include "map_compare.hpp"
#include "synthetic_scan.hpp"

#include "real_data.hpp"

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

namespace {

using aerondt::PointCloud;
namespace oi = aerondt::octomap_ingest;
using Clock = std::chrono::steady_clock;

enum class Mode { Stock, Best, Fast, FastOneThread, FastDiscrete };

const PointCloud* dataset(const std::string& name) {
  static std::map<std::string, std::unique_ptr<PointCloud>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second.get();
  std::unique_ptr<PointCloud> c;
  if (name == "room") {
    const std::string path = aerondt::test::realDataPath("room_scan1.pcd");
    if (std::filesystem::exists(path)) {
      auto r = oi::readCloud(path, Eigen::Vector3f::Zero(), oi::OriginMode::Auto);
      if (r.ok) {
        c = std::make_unique<PointCloud>();
        c->origins = r.cloud.origins;
        for (const auto& p : r.cloud.points) {
          if (p.allFinite()) c->points.push_back(p);
        }
      }
    }
  } else if (name == "rgbd" || name == "terrain") {
    // The RGB-D frame (NaN where no return, camera at 0) and the UTM terrain,
    // moved by its bounding-box centre first (at 5e5 / 5.4e6 m it is outside
    // any octree, as `--offset auto` does).
    const std::string path = aerondt::test::realDataPath(
        name == "rgbd" ? "kinect_capture0002.pcd" : "terrain_csite2_utm.pcd");
    if (std::filesystem::exists(path)) {
      auto r = oi::readCloud(path, Eigen::Vector3f::Zero(), oi::OriginMode::Auto);
      if (r.ok) {
        c = std::make_unique<PointCloud>();
        Eigen::AlignedBox3d box;
        for (const auto& p : r.cloud.points) {
          if (p.allFinite()) box.extend(p.cast<double>());
        }
        const Eigen::Vector3d shift =
            name == "terrain" ? Eigen::Vector3d(box.center().x(), box.center().y(), box.min().z())
                              : Eigen::Vector3d::Zero();
        for (const auto& p : r.cloud.points) {
          if (p.allFinite()) c->points.push_back((p.cast<double>() - shift).cast<float>());
        }
        // The airborne sensor: 100 m above the terrain's centre.
        c->origins = {name == "terrain" ? Eigen::Vector3f(0, 0, 100) : Eigen::Vector3f::Zero()};
      }
    }
  } else if (name == "scan1M") {
    const char* env = std::getenv("AERONDT_BENCH_SCAN");
    if (env != nullptr && *env != '\0') {
      auto r = oi::readCloud(env, Eigen::Vector3f::Zero(), oi::OriginMode::Auto);
      if (r.ok) {
        c = std::make_unique<PointCloud>();
        c->origins = r.cloud.origins;
        for (std::size_t i = 0; i < r.cloud.size(); ++i) {
          if (!r.cloud.points[i].allFinite()) continue;
          c->points.push_back(r.cloud.points[i]);
          if (!r.cloud.origin_index.empty()) c->origin_index.push_back(r.cloud.origin_index[i]);
        }
        std::cerr << "scan1M: " << env << ", " << c->size() << " points, " << c->origins.size()
                  << " origins\n";
      } else {
        std::cerr << "AERONDT_BENCH_SCAN: " << r.reason << "\n";
      }
    }
    if (!c) {  // deterministic synthetic survey: 1M points from 10 origins
      c = std::make_unique<PointCloud>(aerondt::test::syntheticRoomScan(1000000, 10, 42));
    }
  }
  return (cache[name] = std::move(c)).get();
}

std::size_t& last_threads() {
  static std::size_t n = 0;
  return n;
}

/// Ratios of each case, printed together at the end against the goals.
struct Ratios {
  double fast_vs_stock = 0, discrete_vs_best = 0;
  std::size_t fast_threads = 0;
};
std::map<std::string, Ratios>& ratios() {
  static std::map<std::string, Ratios> r;
  return r;
}

double insert(octomap::OcTree& t, const PointCloud& c, Mode m) {
  const auto t0 = Clock::now();
  switch (m) {
    case Mode::Stock: oi::insertCloudStock(t, c, -1.0, false, false); break;
    case Mode::Best: oi::insertCloudStock(t, c, -1.0, true, true); break;
    case Mode::Fast:
    case Mode::FastOneThread:
    case Mode::FastDiscrete: {
      oi::InsertionOptions o;
      o.threads = m == Mode::FastOneThread ? 1 : 2;
      o.mode = m == Mode::FastDiscrete ? oi::RayMode::Discrete : oi::RayMode::Exact;
      last_threads() = oi::insertCloud(t, c, o).threads;
      break;
    }
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Baselines of a case, measured in this run: mean seconds and the stock map.
struct Baseline {
  double stock_s = 0, best_s = 0;
  int stock_n = 0, best_n = 0;
  std::unique_ptr<octomap::OcTree> stock_map;
};
Baseline& baseline(const std::string& key) {
  static std::map<std::string, Baseline> b;
  return b[key];
}

void run(benchmark::State& state, const std::string& data, double res, Mode mode) {
  const PointCloud* c = dataset(data);
  if (c == nullptr || c->size() == 0) {
    state.SkipWithError((data + ": no data (room_scan1.pcd missing?)").c_str());
    return;
  }
  const std::string key = data + "@" + std::to_string(res);
  Baseline& b = baseline(key);
  std::unique_ptr<octomap::OcTree> last;
  double total_s = 0;
  int n = 0;
  for (auto _ : state) {
    auto t = std::make_unique<octomap::OcTree>(res);
    const double s = insert(*t, *c, mode);
    state.SetIterationTime(s);
    total_s += s;
    ++n;
    last = std::move(t);  // the previous tree is freed here, outside the timing
  }
  const double mean_s = total_s / n;
  state.counters["points"] = double(c->size());
  state.counters["nodes"] = double(last->size());
  if (mode == Mode::Stock) {
    b.stock_s = mean_s;
    b.stock_n = n;
    b.stock_map = std::move(last);
    return;
  }
  if (mode == Mode::Best) {
    b.best_s = mean_s;
    b.best_n = n;
  }
  if (!b.stock_map) {  // run alone (filtered): measure the baselines once now
    b.stock_map = std::make_unique<octomap::OcTree>(res);
    b.stock_s = insert(*b.stock_map, *c, Mode::Stock);
  }
  if (b.best_n == 0 && mode != Mode::Best) {
    octomap::OcTree t(res);
    b.best_s = insert(t, *c, Mode::Best);
    b.best_n = 1;
  }
  const oi::MapAgreement a = oi::compareMaps(*b.stock_map, *last);
  state.counters["speedup_vs_stock"] = b.stock_s / mean_s;
  if (mode != Mode::Best) state.counters["speedup_vs_best"] = b.best_s / mean_s;
  if (mode == Mode::Fast || mode == Mode::FastDiscrete || mode == Mode::FastOneThread) {
    state.counters["threads"] = double(last_threads());
  }
  if (mode == Mode::Fast) {
    ratios()[key].fast_vs_stock = b.stock_s / mean_s;
    ratios()[key].fast_threads = last_threads();
  }
  if (mode == Mode::FastDiscrete) ratios()[key].discrete_vs_best = b.best_s / mean_s;
  state.counters["occupied_iou"] = a.occupied_iou;
  state.counters["free_iou"] = a.free_iou;
}

void registerCase(const std::string& data, double res, int slow_iterations) {
  const std::string tag = data + "/" + std::to_string(res).substr(0, 4) + "m/";
  struct M {
    const char* name;
    Mode mode;
    bool slow;
  };
  for (const M m : {M{"stock", Mode::Stock, true}, M{"best_mode", Mode::Best, true},
                    M{"fast", Mode::Fast, false}, M{"fast_1thread", Mode::FastOneThread, false},
                    M{"fast_discrete", Mode::FastDiscrete, false}}) {
    auto* bm = benchmark::RegisterBenchmark(
        (tag + m.name).c_str(), [=](benchmark::State& s) { run(s, data, res, m.mode); });
    bm->UseManualTime()->Unit(benchmark::kMillisecond);
    bm->Iterations(m.slow ? slow_iterations : 3 * slow_iterations);
  }
}

}  // namespace

int main(int argc, char** argv) {
  registerCase("room", 0.1, 3);
  registerCase("room", 0.05, 3);
  registerCase("rgbd", 0.05, 3);
  registerCase("rgbd", 0.1, 3);
  // The terrain at the resolution a km-sized airborne scan is mapped at (the
  // README's 1 m; its 100 m rays make stock insertion take ~1 min at 0.5 m,
  // many at 0.1 m).
  registerCase("terrain", 1.0, 3);
  // AERONDT_BENCH_SCAN_RES: resolution of the 1M case (a large world at 0.05 m
  // has ~15M nodes; octomap's stock insertion then takes many minutes)
  const char* res = std::getenv("AERONDT_BENCH_SCAN_RES");
  registerCase("scan1M", res != nullptr ? std::atof(res) : 0.05, 1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  // Goals (issue 14): fast >= 3x stock, fast_discrete >= 2x discretize+lazy.
  std::cout << "\nratios (same run):  case  fast/stock (goal 3)  fast_discrete/best_mode (goal 2)  fast threads\n";
  for (const auto& [key, r] : ratios()) {
    std::printf("  %-16s %6.2f %-4s %6.2f %-4s %zu\n", key.substr(0, key.find('@') + 5).c_str(), r.fast_vs_stock,
                r.fast_vs_stock >= 3 ? "ok" : "MISS", r.discrete_vs_best, r.discrete_vs_best >= 2 ? "ok" : "MISS",
                r.fast_threads);
  }
  return 0;
}
