// Fast OctoMap insertion that builds the same map as octomap's own
// OcTree::insertPointCloud(scan, origin, max_range, lazy, discretize=false),
// one scan per sensor origin, voxel for voxel and log-odds for log-odds:
//  - ray keys come from octomap's own DDA arithmetic, on several threads,
//    into sparse 16^3 bit blocks (each voxel once per scan); occupied
//    endpoints win over free cells, as in octomap's computeUpdate;
//  - several scans into an empty tree accumulate per-voxel log-odds scan by
//    scan (add, clamp, as updateNode does) and the tree is written once;
//  - node updates go in Morton order reusing the tree path, an aligned cube
//    of equal updates becomes one leaf (what octomap's pruning would leave),
//    and updateInnerOccupancy() runs once at the end.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/map/world_map.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aerondt::octomap_ingest {

enum class RayMode {
  Exact,     ///< one ray per point, as insertPointCloud(discretize=false)
  Discrete,  ///< one ray per distinct endpoint voxel, to its center (discretize=true)
};

struct InsertionOptions {
  double max_range_m = -1.0;  ///< < 0: unlimited (octomap's maxrange semantics)
  /// Most ray-casting and tree-building threads, >= 1; a scan gets fewer
  /// when they would not pay (at least 1M ray steps and 64 blocks each, see
  /// rayThreads in fast_insertion.cpp).
  unsigned threads = 2;
  RayMode mode = RayMode::Exact;
  bool update_inner = true;  ///< updateInnerOccupancy() once at the end
};

struct InsertionStats {
  std::size_t scans = 0;
  std::size_t rays = 0;              ///< rays cast
  std::size_t occupied_updates = 0;  ///< node (cube) updates to occupied
  std::size_t free_updates = 0;      ///< node (cube) updates to free
  std::size_t out_of_bounds = 0;     ///< endpoints outside the octree's key range
  std::size_t threads = 0;           ///< most ray-casting threads a scan got
  bool completed = true;             ///< false: the deadline expired, tree partially updated
};

/// Inserts every origin group of `cloud` as one scan, in origin order (octomap
/// users insert scan after scan), into `tree`. Points must be finite. Memory
/// running out on any thread is std::bad_alloc on the caller's (the tree is
/// then partially updated); no exception ends the process.
[[nodiscard]] InsertionStats insertCloud(octomap::OcTree& tree, const PointCloud& cloud,
                                         const InsertionOptions& options,
                                         const Deadline& deadline = {},
                                         const ProgressFn& progress = {});

/// The reference: octomap's stock insertPointCloud per origin group.
void insertCloudStock(octomap::OcTree& tree, const PointCloud& cloud, double max_range_m,
                      bool lazy_eval, bool discretize);

/// Indices of the points of each origin group, in origin order (a cloud
/// without origin_index is one group).
[[nodiscard]] std::vector<std::vector<std::uint32_t>> originGroups(const PointCloud& cloud);

}  // namespace aerondt::octomap_ingest
