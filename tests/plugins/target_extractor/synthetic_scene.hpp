// Analytic test scenes with known ground truth: an axis-aligned room seen
// from inside plus pipes (infinite cylinders clipped by the room), scanned by
// ray casting from sensor origins with range noise, and the OctoMap built
// from those rays with octomap's own insertPointCloud.
#pragma once

#include "aerondt/map/world_map.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace aerondt::test {

struct Pipe {
  Eigen::Vector3d point;  ///< on the axis
  Eigen::Vector3d axis;   ///< unit
  double radius_m;
};

struct Scene {
  Eigen::Vector3d room_min{-3, -2.5, 0};
  Eigen::Vector3d room_max{3, 2.5, 3};
  std::vector<Pipe> pipes;

  /// Distance from p (inside the room, outside the pipes) to the nearest surface,
  /// and that surface's outward (into free space) normal.
  [[nodiscard]] double distance(const Eigen::Vector3d& p, Eigen::Vector3d* normal = nullptr,
                                int* which = nullptr) const;
  /// First hit along the ray, or a negative value.
  [[nodiscard]] double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;
};

/// The default test scene: room 6 x 5 x 3 m, a vertical pipe r = 0.15 m, a
/// horizontal pipe r = 0.10 m along x, a thin vertical pipe r = 0.03 m.
[[nodiscard]] Scene defaultScene();

/// Rays on a Fibonacci sphere from each origin, range noise sigma (seeded).
[[nodiscard]] std::shared_ptr<WorldMap> scan(const Scene& s, const std::vector<Eigen::Vector3d>& origins,
                                             int rays_per_origin, double noise_sigma_m,
                                             double octree_resolution_m, unsigned seed);

/// defaultScene() scanned once per test process from (0,0,1.5) and (-1,-0.6,1):
/// 40k rays each, 2 mm range noise, OctoMap at 10 cm (at 5 cm the rays, 4-5 cm
/// apart on the far walls, leave unknown holes in free space).
[[nodiscard]] std::shared_ptr<const WorldMap> sharedDefaultScan();

/// OctoMap from an existing cloud (origin per point), octomap's stock insertion.
void buildOctree(WorldMap& map, double resolution_m);

}  // namespace aerondt::test
