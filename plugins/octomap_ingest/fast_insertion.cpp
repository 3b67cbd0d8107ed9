#include "fast_insertion.hpp"

#include "parallel.hpp"
#include "ray_keys.hpp"
#include "tree_writer.hpp"
#include "voxel_blocks.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <thread>
#include <unordered_map>

namespace aerondt::octomap_ingest {
namespace {

using namespace detail;

struct ScanJob {
  const OcTree* tree;
  const PointCloud* cloud;
  const std::vector<std::uint32_t>* indices;
  point3d origin;
  double max_range_m;
  RayMode mode;
};

struct WorkerCounts {
  std::size_t rays = 0;
  std::size_t out_of_bounds = 0;
};

/// octomap's computeUpdate for one point (or discretized point) `p`.
void castPoint(const ScanJob& job, const point3d& p, BlockMap& map, WorkerCounts& counts) {
  const OcTree& t = *job.tree;
  auto mark_free = [&map](std::uint64_t k) { map.markFreePacked(k); };
  ++counts.rays;
  if (job.max_range_m < 0.0 || (p - job.origin).norm() <= job.max_range_m) {
    forEachRayKey(t, job.origin, p, mark_free);
    OcTreeKey key;
    if (t.coordToKeyChecked(p, key)) {
      map.markOccupied(key);
    } else {
      ++counts.out_of_bounds;
    }
  } else {
    const point3d direction = (p - job.origin).normalized();
    const point3d new_end = job.origin + direction * static_cast<float>(job.max_range_m);
    forEachRayKey(t, job.origin, new_end, mark_free);
  }
}

void castRange(const ScanJob& job, std::size_t begin, std::size_t end, BlockMap& map,
               WorkerCounts& counts) {
  const auto& pts = job.cloud->points;
  OcTreeKey last;
  bool have_last = false;
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector3f& q = pts[(*job.indices)[i]];
    const point3d p(q.x(), q.y(), q.z());
    if (job.mode == RayMode::Exact) {
      castPoint(job, p, map, counts);
      continue;
    }
    // computeDiscreteUpdate: one ray per distinct endpoint voxel, to its center
    OcTreeKey k;
    if (!job.tree->coordToKeyChecked(p, k)) {
      ++counts.out_of_bounds;
      continue;
    }
    // Neighbouring points of a scan (pixels of an RGB-D frame) mostly share
    // their voxel: the one just seen needs no look-up.
    if (have_last && k == last) continue;
    last = k;
    have_last = true;
    if (map.markSeen(k)) castPoint(job, job.tree->keyToCoord(k), map, counts);
  }
}

// How many threads a scan's ray casting gets. Threads are paid for in work,
// not in points: a second thread starts, fills its own block map and has it
// merged (about 0.1-0.3 ms on a dense map), so each thread must get at least
// kMinWorkPerThread units of work (a unit: one DDA step, about 4 ns; about
// 1.2 ms in all) and kChunk points. The work is every point's key look-up
// (kPointWork units: the whole cost of a dense frame in discrete mode) plus
// the DDA steps, estimated from every 16th point's distance to the origin in
// voxels (discrete mode: one ray per distinct endpoint voxel, estimated from
// the sample). A 250k-point RGB-D frame at 0.1 m (~10M steps) gets 2 threads
// in exact mode and, for its 250k key look-ups, in discrete mode too (~2000
// endpoint voxels); a 10k-point scan of a 3 m room at 0.1 m (~0.5M steps) one.
constexpr double kMinWorkPerThread = 300'000;
constexpr double kPointWork = 2.5;

unsigned rayThreads(const OcTree& tree, const PointCloud& cloud, const std::vector<std::uint32_t>& idx,
                    const point3d& origin, const InsertionOptions& options, unsigned n_threads,
                    std::size_t chunk) {
  if (n_threads <= 1 || idx.size() < 2 * chunk) return 1;
  const double inv_res = 1.0 / tree.getResolution();
  double steps = 0;
  std::size_t sampled = 0;
  std::unordered_map<std::uint64_t, char> voxels;  // discrete: distinct endpoint voxels of the sample
  for (std::size_t i = 0; i < idx.size(); i += 16, ++sampled) {
    const Eigen::Vector3f& q = cloud.points[idx[i]];
    if (options.mode == RayMode::Discrete && i % 64 == 0) {  // every 64th: the hash is the costly part
      OcTreeKey k;
      if (tree.coordToKeyChecked(point3d(q.x(), q.y(), q.z()), k)) {
        voxels.emplace((std::uint64_t(k[0]) << 32) | (std::uint64_t(k[1]) << 16) | k[2], 0);
      }
    }
    double d = std::sqrt(double(q.x() - origin.x()) * (q.x() - origin.x()) +
                         double(q.y() - origin.y()) * (q.y() - origin.y()) +
                         double(q.z() - origin.z()) * (q.z() - origin.z()));
    if (options.max_range_m >= 0) d = std::min(d, options.max_range_m);
    steps += d * inv_res * 1.7;  // a DDA step per voxel face crossed: |dx|+|dy|+|dz| ~ 1.7 |d| on average
  }
  steps *= static_cast<double>(idx.size()) / static_cast<double>(std::max<std::size_t>(1, sampled));
  if (options.mode == RayMode::Discrete && sampled > 0) {
    // One ray per distinct endpoint voxel: the sample's share of distinct
    // voxels, squared, scales the points to them (1 for a sparse scan, where
    // every point has its own voxel; ~0.1 for a dense frame, whose sample
    // already repeats its voxels).
    const double unique = static_cast<double>(voxels.size()) / static_cast<double>((sampled + 3) / 4);
    steps *= unique * unique;
  }
  const double work = steps + kPointWork * static_cast<double>(idx.size());
  const auto by_work = static_cast<unsigned>(std::min<double>(n_threads, work / kMinWorkPerThread));
  const auto by_points = static_cast<unsigned>(idx.size() / chunk);
  return std::max(1u, std::min({n_threads, by_work, by_points}));
}

/// Tree-building threads: one per kMinBlocksPerThread 16^3 blocks written.
unsigned treeThreads(std::size_t blocks, unsigned n_threads) {
  constexpr std::size_t kMinBlocksPerThread = 64;
  return static_cast<unsigned>(std::clamp<std::size_t>(blocks / kMinBlocksPerThread, 1, n_threads));
}

}  // namespace

std::vector<std::vector<std::uint32_t>> originGroups(const PointCloud& cloud) {
  const std::size_t n_origins = std::max<std::size_t>(1, cloud.origins.size());
  std::vector<std::vector<std::uint32_t>> groups(cloud.origin_index.empty() ? 1 : n_origins);
  if (cloud.origin_index.empty()) {
    groups[0].resize(cloud.points.size());
    for (std::uint32_t i = 0; i < groups[0].size(); ++i) groups[0][i] = i;
    return groups;
  }
  for (std::uint32_t i = 0; i < cloud.origin_index.size(); ++i) {
    const std::uint32_t o =
        std::min<std::uint32_t>(cloud.origin_index[i], static_cast<std::uint32_t>(n_origins - 1));
    groups[o].push_back(i);
  }
  return groups;
}

InsertionStats insertCloud(octomap::OcTree& tree, const PointCloud& cloud,
                           const InsertionOptions& options, const Deadline& deadline,
                           const ProgressFn& progress) {
  InsertionStats stats;
  const auto groups = originGroups(cloud);
  const std::size_t total = std::max<std::size_t>(1, cloud.points.size());
  std::size_t done_before = 0;
  const float hit = tree.getProbHitLog();
  const float miss = tree.getProbMissLog();
  const unsigned n_threads = std::max(1u, options.threads);
  constexpr std::size_t kChunk = 2048;
  std::size_t non_empty = 0;
  for (const auto& g : groups) non_empty += g.empty() ? 0 : 1;
  // several scans into an empty tree: accumulate log-odds per voxel, write once
  std::unique_ptr<ValueGrid> grid;
  if (tree.getRoot() == nullptr && non_empty > 1) {
    grid = std::make_unique<ValueGrid>(hit, miss, tree.getClampingThresMinLog(),
                                       tree.getClampingThresMaxLog());
  }

  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& idx = groups[g];
    if (idx.empty()) continue;
    const Eigen::Vector3f o = cloud.origins.empty()
                                  ? Eigen::Vector3f::Zero()
                                  : cloud.origins[std::min(g, cloud.origins.size() - 1)];
    const ScanJob job{&tree,       &cloud, &idx, point3d(o.x(), o.y(), o.z()), options.max_range_m,
                      options.mode};
    const bool discrete = options.mode == RayMode::Discrete;
    const unsigned workers = rayThreads(tree, cloud, idx, job.origin, options, n_threads, kChunk);
    stats.threads = std::max<std::size_t>(stats.threads, workers);
    // One cache line (at least) per worker: counters and the block map's
    // last-block cache are written per ray, and sharing a line between the
    // two cores made 2 threads slower than one.
    struct alignas(64) Worker {
      explicit Worker(bool d) : map(d) {}
      BlockMap map;
      WorkerCounts counts;
    };
    std::vector<std::unique_ptr<Worker>> ws;
    ws.reserve(workers);
    for (unsigned w = 0; w < workers; ++w) ws.push_back(std::make_unique<Worker>(discrete));
    std::atomic<std::size_t> next{0};
    std::atomic<bool> abort{false};
    std::atomic<std::size_t> processed{0};

    auto work = [&](unsigned w) {
      while (!abort.load(std::memory_order_relaxed)) {
        const std::size_t b = next.fetch_add(kChunk, std::memory_order_relaxed);
        if (b >= idx.size()) break;
        const std::size_t e = std::min(idx.size(), b + kChunk);
        castRange(job, b, e, ws[w]->map, ws[w]->counts);
        processed.fetch_add(e - b, std::memory_order_relaxed);
        if (w == 0) {  // only the calling thread touches the deadline and progress
          if (deadline.expired()) abort.store(true);
          if (progress) {
            progress(0.9 * double(done_before + processed.load()) / double(total), "ray casting");
          }
        }
      }
    };
    runWorkers(workers, abort, work);  // rethrows a worker's std::bad_alloc here
    if (abort.load()) {
      stats.completed = false;
      return stats;
    }
    for (unsigned w = 1; w < workers; ++w) ws[0]->map.merge(ws[w]->map);
    for (const auto& w : ws) {
      stats.rays += w->counts.rays;
      stats.out_of_bounds += w->counts.out_of_bounds;
    }
    BlockMap& merged = ws[0]->map;

    if (grid) {
      grid->apply(merged);
    } else if (tree.getRoot() == nullptr) {
      // the first scan into an empty tree: new nodes only, built in parallel;
      // a new node's log-odds is 0 + update, clamped (updateNodeLogOdds)
      const float cmin = tree.getClampingThresMinLog(), cmax = tree.getClampingThresMaxLog();
      const float v_hit = std::clamp(hit, cmin, cmax), v_miss = std::clamp(miss, cmin, cmax);
      buildEmptyTree(
          tree, merged, [&](bool occupied) { return occupied ? v_hit : v_miss; },
          treeThreads(merged.blocks(), n_threads), stats);
    } else {
      MortonUpdater updater(tree);
      merged.forEachCube([&](const OcTreeKey& k, unsigned depth, bool occupied) {
        updater.update(k, depth, occupied ? hit : miss);
        ++(occupied ? stats.occupied_updates : stats.free_updates);
      });
    }
    ++stats.scans;
    done_before += idx.size();
    if (progress) progress(0.9 * double(done_before) / double(total), "updating nodes");
    if (deadline.expired()) {
      stats.completed = g + 1 == groups.size();
      if (!stats.completed) return stats;
    }
  }
  if (grid) {
    if (progress) progress(0.92, "updating nodes");
    buildEmptyTree(
        tree, *grid, [](float log_odds) { return log_odds; }, treeThreads(grid->blockKeys().size(), n_threads),
        stats);
  }
  if (options.update_inner) tree.updateInnerOccupancy();
  if (progress) progress(1.0, "octree done");
  return stats;
}

void insertCloudStock(octomap::OcTree& tree, const PointCloud& cloud, double max_range_m,
                      bool lazy_eval, bool discretize) {
  const auto groups = originGroups(cloud);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty()) continue;
    octomap::Pointcloud pc;
    pc.reserve(groups[g].size());
    for (std::uint32_t i : groups[g]) {
      const auto& p = cloud.points[i];
      pc.push_back(p.x(), p.y(), p.z());
    }
    const Eigen::Vector3f o = cloud.origins.empty()
                                  ? Eigen::Vector3f::Zero()
                                  : cloud.origins[std::min(g, cloud.origins.size() - 1)];
    tree.insertPointCloud(pc, point3d(o.x(), o.y(), o.z()), max_range_m, lazy_eval, discretize);
  }
  if (lazy_eval) tree.updateInnerOccupancy();
}

}  // namespace aerondt::octomap_ingest
