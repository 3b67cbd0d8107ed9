// Collision and clearance queries of the vehicle's cage against the OctoMap,
// with FCL. Unknown space counts as occupied unless configured otherwise (FCL
// alone treats it as free, and a planner relying on that routes through
// unmapped space). FCL types stay inside the implementation.
#pragma once

#include <Eigen/Core>

#include <memory>

namespace octomap {
class OcTree;
}

namespace aerondt {

struct CollisionOptions {
  bool unknown_is_occupied = true;
  double occupancy_threshold = 0.5;
  /// Decide queries near obstacles with FCL (sphere/capsule collide against
  /// fcl::OcTree) instead of the voxel grid: same answers, ~4x slower. The
  /// grid is always used for unknown space, and FCL whenever the grid had to
  /// be coarser than the octree to fit in memory.
  bool fcl_exact = false;
};

class CollisionChecker {
 public:
  CollisionChecker(std::shared_ptr<const octomap::OcTree> tree, CollisionOptions options = {});
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// Sphere of radius r at p free of occupied (and unknown) voxels.
  [[nodiscard]] bool sphereFree(const Eigen::Vector3d& p, double radius_m) const;
  /// Capsule from a to b (swept sphere) free.
  [[nodiscard]] bool capsuleFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 double radius_m) const;
  /// Distance from p to the nearest occupied (or unknown) voxel, capped at max_m.
  [[nodiscard]] double clearance(const Eigen::Vector3d& p, double max_m) const;
  [[nodiscard]] const CollisionOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerondt
