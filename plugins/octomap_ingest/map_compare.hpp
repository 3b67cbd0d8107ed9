// Voxel-level agreement of two OctoMaps: IoU of their occupied voxels and of
// their free voxels, at the finest depth (pruned leaves are expanded). Used by
// the equivalence tests and the insertion benchmark.
#pragma once

#include <cstddef>

namespace octomap {
class OcTree;
}

namespace aerondt::octomap_ingest {

struct MapAgreement {
  std::size_t occupied_a = 0, occupied_b = 0, occupied_both = 0;
  std::size_t free_a = 0, free_b = 0, free_both = 0;
  double occupied_iou = 0.0;  ///< |A∩B| / |A∪B| of occupied voxels (1 if both empty)
  double free_iou = 0.0;      ///< the same for free voxels
};

[[nodiscard]] MapAgreement compareMaps(const octomap::OcTree& a, const octomap::OcTree& b);

}  // namespace aerondt::octomap_ingest
