// Cleaning a raw cloud at the boundary, once: non-finite points out (whatever
// the file's is_dense claims), optional crop box, absurd extents rejected,
// voxel downsampling (per sensor origin), statistical outlier removal. After
// this, inner code may rely on a finite, non-empty, bounded cloud.
#pragma once

#include "aerondt/map/world_map.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace aerondt::octomap_ingest {

struct CleaningOptions {
  bool crop = false;
  Eigen::Vector3f crop_min = Eigen::Vector3f::Zero();
  Eigen::Vector3f crop_max = Eigen::Vector3f::Zero();
  double voxel_m = 0.0;           ///< <= 0: no downsampling
  int outlier_k = 0;              ///< neighbours for outlier removal, 0: off
  double outlier_std = 1.0;       ///< threshold in standard deviations of the mean distance
  double max_extent_m = 10000.0;  ///< larger bounding box: rejected
  double max_abs_coord_m = 1e6;   ///< larger coordinate: rejected
};

struct CleaningStats {
  std::size_t in = 0;
  std::size_t dropped_nonfinite = 0;
  std::size_t dropped_crop = 0;
  std::size_t merged_voxel = 0;
  std::size_t dropped_outlier = 0;
  std::size_t kept = 0;
};

struct CleaningResult {
  bool ok = false;
  std::string reason;  ///< cause, names `source`
  CleaningStats stats;
};

/// Cleans `cloud` in place. `source` names the input in reasons.
[[nodiscard]] CleaningResult cleanCloud(PointCloud& cloud, const CleaningOptions& options,
                                        const std::string& source);

/// Indices of the points statistical outlier removal keeps (PCL, k neighbours).
[[nodiscard]] std::vector<std::uint32_t> statisticalInliers(
    const std::vector<Eigen::Vector3f>& points, int k, double std_mul);

}  // namespace aerondt::octomap_ingest
