// Small OctoMaps built in code for the planning tests: a known box of free
// space with occupied walls and optionally unobserved (unknown) regions.
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Geometry>

#include <functional>
#include <memory>
#include <vector>

namespace aerondt::test {

enum class Cell { Free, Occupied, Unknown };

/// Every voxel centre in `bounds` gets the class `classify` returns.
inline std::shared_ptr<octomap::OcTree> buildMap(const Eigen::AlignedBox3d& bounds,
                                                 double res,
                                                 const std::function<Cell(const Eigen::Vector3d&)>& classify) {
  auto tree = std::make_shared<octomap::OcTree>(res);
  const Eigen::Vector3d ext = bounds.sizes() / res;
  const int nx = static_cast<int>(ext.x() + 0.5);
  const int ny = static_cast<int>(ext.y() + 0.5);
  const int nz = static_cast<int>(ext.z() + 0.5);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const Eigen::Vector3d c = bounds.min() + res * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        const Cell cl = classify(c);
        if (cl == Cell::Unknown) continue;
        tree->updateNode(octomap::point3d(float(c.x()), float(c.y()), float(c.z())),
                         cl == Cell::Occupied, true);
      }
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

inline bool inBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

/// 6 x 4 x 2.5 m room (0.1 m voxels) with a wall across x = 2.9..3.1 that
/// leaves a 1.2 m wide passage at y in [2.8, 4.0]; a second wall at x = 4.4..4.6
/// with its passage at y in [0, 1.2]: the straight line from (1, 1, 1.2) to
/// (5.5, 3, 1.2) is blocked and the path must zig-zag.
inline std::shared_ptr<octomap::OcTree> mazeMap() {
  const Eigen::AlignedBox3d b(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(6.0, 4.0, 2.5));
  return buildMap(b, 0.1, [](const Eigen::Vector3d& p) {
    if (p.z() < 0.1 || p.z() > 2.4) return Cell::Occupied;  // floor and ceiling
    if (p.x() > 2.9 && p.x() < 3.1 && p.y() < 2.8) return Cell::Occupied;
    if (p.x() > 4.4 && p.x() < 4.6 && p.y() > 1.2) return Cell::Occupied;
    return Cell::Free;
  });
}

/// 6 x 4 x 2.5 m room divided at x = 2.9..3.1 by a wall with an opening,
/// y in [1.4, 2.6], z in [0.6, 1.8], that was never observed (unknown). With
/// `known_detour` the wall stops at y = 3.1, leaving an observed free channel
/// 0.9 m wide along the far side of the room.
inline std::shared_ptr<octomap::OcTree> gapMap(bool known_detour) {
  const Eigen::AlignedBox3d b(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(6.0, 4.0, 2.5));
  return buildMap(b, 0.1, [known_detour](const Eigen::Vector3d& p) {
    if (p.z() < 0.1 || p.z() > 2.4) return Cell::Occupied;
    if (p.x() > 2.9 && p.x() < 3.1) {
      if (p.y() > 1.4 && p.y() < 2.6 && p.z() > 0.6 && p.z() < 1.8) return Cell::Unknown;
      if (known_detour && p.y() > 3.1) return Cell::Free;
      return Cell::Occupied;
    }
    return Cell::Free;
  });
}

}  // namespace aerondt::test
