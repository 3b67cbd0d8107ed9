// Planner and survey-ordering benchmarks (not run by CTest). Figures are
// ratios against baselines in the same run:
//   approach: 100 random queries on the plant map; the "ompl" planner
//   (RRTConnect, plan + simplify + trajectory) against stock OMPL
//   (RRTConnect, discrete motion checks at OMPL's default resolution,
//   PathSimplifier::simplifyMax) and InformedRRT* given 1 s (path length
//   reference); every trajectory checked against occupied and unknown space.
//   tour: 200 random targets against nearest neighbour, a long run of the
//   same search and the Held-Karp lower bound; 12-target sets against the
//   exact optimum.
// Run: bench_planner [--benchmark_filter=...]; AERONDT_BENCH_MAP=file.pcd|.bt
// picks another map.
#include "aerondt/map/collision_checker.hpp"
#include "aerondt/planning/tour.hpp"

#include "approach_planner.hpp"
#include "plant_map.hpp"

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <random>

#ifndef AERONDT_SOURCE_DIR
#define AERONDT_SOURCE_DIR "."
#endif

namespace aerondt::bench {
namespace {

using ompl_planner::OmplApproachPlanner;
using ompl_planner::PlannerConfig;

constexpr int kQueries = 100;
constexpr double kCage = 0.25, kMargin = 0.10, kTrajMargin = 0.05;

struct Query {
  Pose start, goal;
};

double threadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct QueryOutcome {
  double cpu_s = 0.0;     ///< thread CPU time (the machine may be shared)
  bool ok = false;
  StatusCode status = StatusCode::NoSolution;
  double time_s = 0.0;
  double length_m = 0.0;  ///< polyline
  bool unsafe = false;
};

struct World {
  BenchMap map;
  std::unique_ptr<CollisionChecker> truth;
  std::vector<Query> queries;
  std::vector<QueryOutcome> ours, stock, reference, retry;
};

World& world() {
  static World w = [] {
    World x;
    const auto t0 = std::chrono::steady_clock::now();
    x.map = loadPlantMap(AERONDT_SOURCE_DIR);
    x.truth = std::make_unique<CollisionChecker>(x.map.map->octree);
    std::mt19937 rng(42);
    const auto& b = x.map.map->bounds;
    std::uniform_real_distribution<double> ux(b.min().x(), b.max().x()),
        uy(b.min().y(), b.max().y()), uz(b.min().z(), b.max().z()), uyaw(-3.14, 3.14);
    auto sample = [&] {
      for (;;) {
        const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
        if (x.truth->sphereFree(p, kCage + kMargin)) return p;
      }
    };
    while (x.queries.size() < kQueries) {
      const Eigen::Vector3d s = sample(), g = sample();
      if ((s - g).norm() < 1.0) continue;
      x.queries.push_back({Pose::fromYaw(s, uyaw(rng)), Pose::fromYaw(g, uyaw(rng))});
    }
    std::printf("map: %s, bounds (%.1f %.1f %.1f)-(%.1f %.1f %.1f), prepared in %.2f s\n",
                x.map.description.c_str(), b.min().x(), b.min().y(), b.min().z(), b.max().x(),
                b.max().y(), b.max().z(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return x;
  }();
  return w;
}

PlannerConfig baseConfig() {
  PlannerConfig c;
  c.cage_radius_m = kCage;
  c.clearance_margin_m = kMargin;
  c.trajectory_margin_m = kTrajMargin;
  return c;
}

std::unique_ptr<OmplApproachPlanner> makePlanner(const PlannerConfig& c) {
  auto p = std::make_unique<OmplApproachPlanner>(c);
  const auto t0 = std::chrono::steady_clock::now();
  p->setMap(world().map.map);
  std::printf("planner setMap (collision checker + free-space components): %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return p;
}

bool trajectoryUnsafe(const PlanResult& r, const CollisionChecker& truth) {
  const double rad = kCage + kTrajMargin;
  const auto& s = r.trajectory.samples;
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (!truth.capsuleFree(s[k - 1].position, s[k].position, rad)) return true;
  }
  return !ompl_planner::polylineFree(truth, r.waypoints, kCage + kMargin - 1e-6, 0.02);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * double(v.size() - 1) + 0.5)];
}

void BM_ApproachOurs(benchmark::State& state) {
  World& w = world();
  auto planner = makePlanner(baseConfig());
  for (auto _ : state) {
    w.ours.clear();
    for (const Query& q : w.queries) {
      const double c0 = threadCpuS();
      const PlanResult r = planner->plan(q.start, q.goal, Deadline::in(5.0));
      QueryOutcome o;
      o.cpu_s = threadCpuS() - c0;
      o.ok = r.ok();
      o.status = r.status.code();
      o.time_s = r.planning_time_s;
      o.length_m = o.ok ? ompl_planner::polylineLength(r.waypoints) : 0.0;
      o.unsafe = o.ok && trajectoryUnsafe(r, *w.truth);
      w.ours.push_back(o);
    }
  }
  // Failures retried with a 10x budget decide what is feasible.
  PlannerConfig slow = baseConfig();
  slow.search.time_budget_s = 10.0;
  auto retry = makePlanner(slow);
  int solved = 0, unsafe = 0, infeasible = 0, feasible_failed = 0;
  std::vector<double> t_ms, cpu_ms;
  for (std::size_t i = 0; i < w.queries.size(); ++i) {
    const QueryOutcome& o = w.ours[i];
    t_ms.push_back(o.time_s * 1e3);
    cpu_ms.push_back(o.cpu_s * 1e3);
    if (o.ok) {
      ++solved;
      unsafe += o.unsafe ? 1 : 0;
      continue;
    }
    const PlanResult r = retry->plan(w.queries[i].start, w.queries[i].goal, Deadline::in(20.0));
    if (r.ok()) {
      ++feasible_failed;
      std::printf("  query %zu: failed (%s) but solvable with 10 s\n", i, toString(o.status));
    } else {
      ++infeasible;
      std::printf("  query %zu: infeasible: %s\n", i, r.status.toString().c_str());
    }
  }
  const int feasible = solved + feasible_failed;
  int straight = 0;
  for (const Query& q : w.queries) {
    straight += w.truth->capsuleFree(q.start.position, q.goal.position, kCage + kMargin) ? 1 : 0;
  }
  state.counters["straight_line_free"] = straight;
  std::printf("%d of %zu queries have a free straight line (no search needed)\n", straight,
              w.queries.size());
  state.counters["queries"] = double(w.queries.size());
  state.counters["feasible"] = feasible;
  state.counters["solved_pct_of_feasible"] = feasible ? 100.0 * solved / feasible : 0.0;
  state.counters["unsafe"] = unsafe;
  state.counters["median_ms"] = quantile(t_ms, 0.5);
  state.counters["p90_ms"] = quantile(t_ms, 0.9);
  state.counters["max_ms"] = quantile(t_ms, 1.0);
  state.counters["median_cpu_ms"] = quantile(cpu_ms, 0.5);
  state.counters["p90_cpu_ms"] = quantile(cpu_ms, 0.9);
  std::printf("ours (RRTConnect + time-bounded simplify + min-snap + checks): %d/%d feasible "
              "solved, %d infeasible, %d unsafe; wall time median %.2f ms, p90 %.2f ms, max %.2f "
              "ms; CPU time median %.2f ms, p90 %.2f ms\n",
              solved, feasible, infeasible, unsafe, quantile(t_ms, 0.5), quantile(t_ms, 0.9),
              quantile(t_ms, 1.0), quantile(cpu_ms, 0.5), quantile(cpu_ms, 0.9));
}
BENCHMARK(BM_ApproachOurs)->Iterations(1)->Unit(benchmark::kMillisecond);

/// Search only (no smoothing), for the stock baseline and the reference.
std::vector<QueryOutcome> runSearch(const ompl_planner::SearchOptions& so, bool check_raw) {
  World& w = world();
  std::vector<QueryOutcome> out;
  for (const Query& q : w.queries) {
    const auto r = ompl_planner::search(*w.truth, q.start.position, q.goal.position, so,
                                        Deadline::in(10.0));
    QueryOutcome o;
    o.ok = r.status.ok();
    o.status = r.status.code();
    o.time_s = r.solve_time_s + r.simplify_time_s;
    o.length_m = o.ok ? r.length_m : 0.0;
    if (o.ok && check_raw) {
      o.unsafe = !ompl_planner::polylineFree(*w.truth, r.path, so.radius_m - 1e-6, 0.01);
    }
    out.push_back(o);
  }
  return out;
}

ompl_planner::SearchOptions searchOptions() {
  ompl_planner::SearchOptions so;
  so.radius_m = kCage + kMargin;
  so.bounds = world().map.map->bounds;
  return so;
}

void BM_ApproachStockRRTConnectSimplifyMax(benchmark::State& state) {
  World& w = world();
  ompl_planner::SearchOptions so = searchOptions();
  so.continuous_motion = false;
  so.motion_resolution_m = 0.01 * so.bounds.sizes().norm();  // OMPL's default: 1 % of extent
  so.simplify = ompl_planner::Simplify::Max;
  so.recheck = false;
  so.attempts = 1;
  so.time_budget_s = 1.0;
  for (auto _ : state) w.stock = runSearch(so, true);
  int solved = 0, invalid = 0;
  std::vector<double> t_ms, ratio;
  for (std::size_t i = 0; i < w.stock.size(); ++i) {
    const auto& o = w.stock[i];
    t_ms.push_back(o.time_s * 1e3);
    if (!o.ok) continue;
    ++solved;
    invalid += o.unsafe ? 1 : 0;
    if (i < w.ours.size() && w.ours[i].ok) ratio.push_back(w.ours[i].length_m / o.length_m);
  }
  state.counters["solved"] = solved;
  state.counters["invalid_paths"] = invalid;
  state.counters["median_ms"] = quantile(t_ms, 0.5);
  state.counters["ours_len_ratio_median"] = quantile(ratio, 0.5);
  std::printf("stock (RRTConnect, discrete checks every %.2f m, simplifyMax, no re-check): %d "
              "solved, %d paths through blocked space at the dense re-check; search+simplify "
              "median %.2f ms; ours/stock length median %.3f\n",
              so.motion_resolution_m, solved, invalid, quantile(t_ms, 0.5), quantile(ratio, 0.5));
}
BENCHMARK(BM_ApproachStockRRTConnectSimplifyMax)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_ApproachReferenceInformedRRTstar1s(benchmark::State& state) {
  World& w = world();
  ompl_planner::SearchOptions so = searchOptions();
  so.planner = "informed_rrtstar";
  so.time_budget_s = 1.0;
  for (auto _ : state) w.reference = runSearch(so, false);
  std::vector<double> ratio;
  int solved = 0, ours_missing = 0;
  for (std::size_t i = 0; i < w.reference.size(); ++i) {
    if (!w.reference[i].ok) continue;
    ++solved;
    if (i < w.ours.size() && w.ours[i].ok) {
      ratio.push_back(w.ours[i].length_m / w.reference[i].length_m);
    } else {
      ++ours_missing;
    }
  }
  // Diagnose the worst queries: the lattice search alone without a deadline.
  {
    const double rad = kCage + kMargin;
    ompl_planner::LatticeSearch lattice(*w.truth, w.map.map->bounds, rad,
                                        std::max(2.0 * w.map.map->resolution_m, 0.2));
    for (std::size_t i = 0; i < w.reference.size(); ++i) {
      if (!w.reference[i].ok || i >= w.ours.size() || !w.ours[i].ok) continue;
      const double q = w.ours[i].length_m / w.reference[i].length_m;
      if (q <= 1.10) continue;
      const auto t0 = std::chrono::steady_clock::now();
      auto lp = lattice.plan(*w.truth, w.queries[i].start.position, w.queries[i].goal.position,
                             Deadline::never());
      const double t_ms =
          1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!lp.empty()) lp = ompl_planner::shortenPolyline(*w.truth, lp, rad);
      std::printf("  query %zu: ours %.2f m, reference %.2f m (%.3f), straight %.2f m, lattice "
                  "alone %.2f m in %.1f ms\n",
                  i, w.ours[i].length_m, w.reference[i].length_m, q,
                  (w.queries[i].goal.position - w.queries[i].start.position).norm(),
                  lp.empty() ? 0.0 : ompl_planner::polylineLength(lp), t_ms);
    }
  }
  double mean = 0;
  for (double r : ratio) mean += r / double(std::max<std::size_t>(1, ratio.size()));
  const double within10 =
      100.0 * double(std::count_if(ratio.begin(), ratio.end(), [](double r) { return r <= 1.10; })) /
      double(std::max<std::size_t>(1, ratio.size()));
  state.counters["solved"] = solved;
  state.counters["ours_len_ratio_median"] = quantile(ratio, 0.5);
  state.counters["ours_len_ratio_mean"] = mean;
  state.counters["ours_len_ratio_p90"] = quantile(ratio, 0.9);
  state.counters["ours_len_ratio_max"] = quantile(ratio, 1.0);
  state.counters["pct_within_10pct"] = within10;
  std::printf("reference InformedRRT* 1 s: %d solved (%d not solved by ours); ours/reference "
              "length: median %.3f, mean %.3f, p90 %.3f, max %.3f; %.0f%% of queries within "
              "10%%\n",
              solved, ours_missing, quantile(ratio, 0.5), mean, quantile(ratio, 0.9),
              quantile(ratio, 1.0), within10);
}
BENCHMARK(BM_ApproachReferenceInformedRRTstar1s)->Iterations(1)->Unit(benchmark::kMillisecond);

/// Plain per-query timing of the full pipeline, cycling through the queries.
void BM_ApproachPlanPerQuery(benchmark::State& state) {
  World& w = world();
  static auto planner = makePlanner(baseConfig());
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = w.queries[i++ % w.queries.size()];
    benchmark::DoNotOptimize(planner->plan(q.start, q.goal, Deadline::in(5.0)));
  }
}
BENCHMARK(BM_ApproachPlanPerQuery)->Iterations(200)->Unit(benchmark::kMillisecond);

void BM_Clearance(benchmark::State& state) {
  World& w = world();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = w.queries[i++ % w.queries.size()];
    benchmark::DoNotOptimize(w.truth->clearance(q.start.position, 1.0));
  }
}
BENCHMARK(BM_Clearance)->Unit(benchmark::kMicrosecond);

void BM_SphereFree(benchmark::State& state) {
  World& w = world();
  std::mt19937 rng(3);
  const auto& b = w.map.map->bounds;
  std::uniform_real_distribution<double> ux(b.min().x(), b.max().x()),
      uy(b.min().y(), b.max().y()), uz(b.min().z(), b.max().z());
  std::vector<Eigen::Vector3d> pts(4096);
  for (auto& p : pts) p = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(w.truth->sphereFree(pts[i++ & 4095], 0.35));
}
BENCHMARK(BM_SphereFree)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------
// Survey ordering.

std::vector<Eigen::Vector3d> randomTargets(std::size_t n, unsigned seed) {
  // Targets on plant-like surfaces would cluster; uniform in the hall is
  // the harder case for a heuristic.
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-2, 20), uy(-7, 7), uz(0, 8);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& x : p) x = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
  return p;
}

/// Targets on the plant's surfaces, as a survey would have them: the -x side
/// of the five rack pipes, the tank wall facing the rack, the column and
/// the crates (clustered: the case where nearest neighbour strands points).
std::vector<Eigen::Vector3d> surfaceTargets(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  const double pipe_z[5] = {1.2, 2.2, 3.4, 4.8, 6.0};
  const double pipe_r[5] = {0.10, 0.20, 0.30, 0.40, 0.125};
  std::vector<Eigen::Vector3d> p;
  while (p.size() < n) {
    const double pick = u01(rng);
    if (pick < 0.5) {
      const int k = static_cast<int>(u01(rng) * 5) % 5;
      p.emplace_back(4.0 - pipe_r[k], -5 + 10 * u01(rng), pipe_z[k]);
    } else if (pick < 0.85) {
      const double a = (u01(rng) - 0.5) * 1.6;  // +-46 deg of the tank facing the rack
      p.emplace_back(14 - 4 * std::cos(a), 4 * std::sin(a), 0.5 + 6 * u01(rng));
    } else if (pick < 0.95) {
      p.emplace_back(7.3, -3.5 + 0.4 * (u01(rng) - 0.5), 0.5 + 7 * u01(rng));
    } else {
      p.emplace_back(0.9, 4.5 + 1.2 * (u01(rng) - 0.5), 1.2 * u01(rng));
    }
  }
  return p;
}

planning::TourOptions tourOptions() {
  planning::TourOptions o;
  o.start = Eigen::Vector3d(1.0, 0, 1.5);  // the plant world's start and home
  o.end = Eigen::Vector3d(1.0, 0, 1.5);
  return o;
}

void BM_Tour200(benchmark::State& state) {
  const auto pts = randomTargets(200, 7);
  const auto o = tourOptions();
  planning::TourResult r;
  for (auto _ : state) r = planning::orderTour(pts, o, Deadline::in(0.1));
  state.counters["kicks"] = r.kicks;
  state.counters["shorter_than_nn_pct"] = 100.0 * (1.0 - r.length_m / r.nearest_neighbour_length_m);
}
BENCHMARK(BM_Tour200)->Unit(benchmark::kMillisecond);

/// Held-Karp lower bound on the closed tour through `home` and the points
/// (home is start and end): the best 1-tree bound over node penalties found
/// by subgradient ascent (Held & Karp 1971, step rule of Volgenant &
/// Jonker). Every tour is at least this long, so tour / bound - 1 bounds the
/// distance to the true optimum from above.
double heldKarpBound(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& home) {
  std::vector<Eigen::Vector3d> v{home};
  v.insert(v.end(), pts.begin(), pts.end());
  const std::size_t n = v.size();
  std::vector<double> d(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) d[i * n + j] = (v[i] - v[j]).norm();
  std::vector<double> pi(n, 0.0), key(n), last_deg(n, 0.0);
  std::vector<int> deg(n), parent(n);
  std::vector<char> in(n);
  double best = 0.0, step = 0.0;
  const int iterations = 20000;
  for (int it = 0; it < iterations; ++it) {
    // Minimum spanning tree on nodes 1..n-1 (Prim, O(n^2)) with w_ij + pi_i + pi_j.
    std::fill(in.begin(), in.end(), 0);
    std::fill(deg.begin(), deg.end(), 0);
    std::fill(key.begin(), key.end(), 1e300);
    key[1] = 0.0;
    parent[1] = -1;
    double w = 0.0;
    for (std::size_t k = 1; k < n; ++k) {
      std::size_t u = 0;
      double bk = 1e301;
      for (std::size_t i = 1; i < n; ++i)
        if (!in[i] && key[i] < bk) bk = key[i], u = i;
      in[u] = 1;
      w += key[u];
      if (parent[u] >= 0) ++deg[u], ++deg[static_cast<std::size_t>(parent[u])];
      for (std::size_t i = 1; i < n; ++i) {
        const double c = d[u * n + i] + pi[u] + pi[i];
        if (!in[i] && c < key[i]) key[i] = c, parent[i] = static_cast<int>(u);
      }
    }
    // Node 0 (home) joins with its two cheapest edges.
    std::size_t a = 1, b = 2;
    auto c0 = [&](std::size_t i) { return d[i] + pi[0] + pi[i]; };
    if (c0(b) < c0(a)) std::swap(a, b);
    for (std::size_t i = 3; i < n; ++i) {
      if (c0(i) < c0(a)) b = a, a = i;
      else if (c0(i) < c0(b)) b = i;
    }
    w += c0(a) + c0(b);
    deg[0] = 2, ++deg[a], ++deg[b];
    double sum_pi = 0.0, norm2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      sum_pi += pi[i];
      norm2 += (deg[i] - 2.0) * (deg[i] - 2.0);
    }
    const double bound = w - 2.0 * sum_pi;
    best = std::max(best, bound);
    if (norm2 == 0.0) break;  // the 1-tree is a tour: optimal
    if (it == 0) step = 0.01 * bound / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double g = deg[i] - 2.0;
      pi[i] += step * (0.7 * g + 0.3 * last_deg[i]);
      last_deg[i] = g;
    }
    if (it % 200 == 199) step *= 0.85;
  }
  return best;
}

/// Ten instances: the 100 ms tour against nearest neighbour and against a
/// long run (100000 kicks, no deadline) of the same search.
/// Each is also set against the Held-Karp lower bound (heldKarpBound): how
/// far the tour, and nearest neighbour, can be from the true optimum.
void BM_Tour200Quality(benchmark::State& state) {
  double vs_nn = 0, vs_long = 0, worst_long = 0, min_vs_nn = 1e9, t_max_ms = 0;
  double vs_hk = 0, worst_hk = 0, nn_vs_hk = 0, nn_vs_hk_min = 1e9;
  const int sets = 10;
  const bool surfaces = state.range(0) == 1;
  for (auto _ : state) {
    for (int s = 0; s < sets; ++s) {
      const auto pts = surfaces ? surfaceTargets(200, 1000 + s) : randomTargets(200, 1000 + s);
      const auto o = tourOptions();
      const auto t0 = std::chrono::steady_clock::now();
      const planning::TourResult r = planning::orderTour(pts, o, Deadline::in(0.1));
      t_max_ms = std::max(t_max_ms, 1e3 * std::chrono::duration<double>(
                                              std::chrono::steady_clock::now() - t0).count());
      planning::TourOptions lo = o;
      lo.max_kicks = 100000;
      const planning::TourResult longrun = planning::orderTour(pts, lo);
      const double a = 100.0 * (1.0 - r.length_m / r.nearest_neighbour_length_m);
      const double b = 100.0 * (r.length_m / longrun.length_m - 1.0);
      const double hk = heldKarpBound(pts, *o.start);
      const double c = 100.0 * (r.length_m / hk - 1.0);
      // The most any tour can be shorter than NN: 1 - bound / NN.
      const double nn_room = 100.0 * (1.0 - hk / r.nearest_neighbour_length_m);
      std::printf("  tour 200 #%d: %.1f m, NN %.1f m (%.1f%% shorter), long run %.1f m "
                  "(%.2f%% above), Held-Karp bound %.1f m (%.2f%% above; no tour can be more "
                  "than %.1f%% shorter than NN), %d kicks\n",
                  s, r.length_m, r.nearest_neighbour_length_m, a, longrun.length_m, b, hk, c,
                  nn_room, r.kicks);
      vs_hk += c / sets;
      worst_hk = std::max(worst_hk, c);
      nn_vs_hk += nn_room / sets;
      nn_vs_hk_min = std::min(nn_vs_hk_min, nn_room);
      vs_nn += a / sets;
      vs_long += b / sets;
      min_vs_nn = std::min(min_vs_nn, a);
      worst_long = std::max(worst_long, b);
    }
  }
  state.counters["shorter_than_nn_pct_mean"] = vs_nn;
  state.counters["shorter_than_nn_pct_min"] = min_vs_nn;
  state.counters["above_longrun_pct_mean"] = vs_long;
  state.counters["above_longrun_pct_max"] = worst_long;
  state.counters["time_max_ms"] = t_max_ms;
  state.counters["above_held_karp_pct_mean"] = vs_hk;
  state.counters["above_held_karp_pct_max"] = worst_hk;
  std::printf("tour 200 %s: %.2f%% above the Held-Karp lower bound on average (max %.2f%%); "
              "the bound allows at most %.1f%% shorter than nearest neighbour on average (min %.1f%%)\n",
              surfaces ? "on plant surfaces" : "uniform in the hall", vs_hk, worst_hk, nn_vs_hk,
              nn_vs_hk_min);
  std::printf("tour 200 %s (10 sets, 100 ms deadline): %.1f%% shorter than nearest neighbour on "
              "average (min %.1f%%), %.2f%% above the long run on average (max %.2f%%), "
              "slowest %.0f ms wall\n",
              surfaces ? "on plant surfaces" : "uniform in the hall", vs_nn, min_vs_nn, vs_long, worst_long, t_max_ms);
}
BENCHMARK(BM_Tour200Quality)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_TourNearestNeighbour200(benchmark::State& state) {
  const auto pts = randomTargets(200, 7);
  const auto o = tourOptions();
  for (auto _ : state) benchmark::DoNotOptimize(planning::nearestNeighbourTour(pts, o));
}
BENCHMARK(BM_TourNearestNeighbour200)->Unit(benchmark::kMicrosecond);

void BM_TourSmallVsExact(benchmark::State& state) {
  double worst = 0.0, mean = 0.0;
  const int sets = 30;
  for (auto _ : state) {
    worst = mean = 0.0;
    for (int s = 0; s < sets; ++s) {
      const auto pts = randomTargets(12, 100 + s);
      auto o = tourOptions();
      o.exact_max_n = 0;
      const double h = planning::orderTour(pts, o, Deadline::in(0.1)).length_m;
      const double e = planning::exactTour(pts, o).length_m;
      worst = std::max(worst, h / e - 1.0);
      mean += (h / e - 1.0) / sets;
    }
  }
  state.counters["worst_above_exact_pct"] = 100.0 * worst;
  state.counters["mean_above_exact_pct"] = 100.0 * mean;
  std::printf("tour 12 (30 sets, heuristic forced): worst %.3f%%, mean %.4f%% above Held-Karp\n",
              100.0 * worst, 100.0 * mean);
}
BENCHMARK(BM_TourSmallVsExact)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_TourExact12(benchmark::State& state) {
  const auto pts = randomTargets(12, 5);
  const auto o = tourOptions();
  for (auto _ : state) benchmark::DoNotOptimize(planning::exactTour(pts, o));
}
BENCHMARK(BM_TourExact12)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerondt::bench

BENCHMARK_MAIN();
