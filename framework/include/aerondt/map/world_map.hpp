// The map shared by targeting, planning and guards: the cleaned point cloud
// with its sensor origins, and the OctoMap built from it (occupied, free and
// unknown space). Read-only once built, so it is shared by pointer.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}

namespace aerondt {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  /// Sensor origins the points were seen from; origin_index[i] indexes it
  /// (empty origin_index: every point was seen from origins[0]).
  std::vector<Eigen::Vector3f> origins;
  std::vector<std::uint32_t> origin_index;

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] Eigen::Vector3f originOf(std::size_t i) const {
    if (origins.empty()) return Eigen::Vector3f::Zero();
    return origin_index.empty() ? origins.front() : origins[origin_index[i]];
  }
};

struct WorldMap {
  std::string source;                               ///< file it came from
  double resolution_m = 0.05;
  PointCloud cloud;                                 ///< cleaned cloud
  std::shared_ptr<const octomap::OcTree> octree;    ///< may be null (cloud only)
  Eigen::AlignedBox3d bounds;                       ///< of known space
  /// The frame the map is in, from the source file's coordinates:
  /// p_map = T_map_source * (p_source - source_offset), the offset taken off
  /// first, in double (georeferenced clouds); identity and zero when the file's
  /// frame is the map's. A point goes back with sourceFromMap().
  Eigen::Vector3d source_offset = Eigen::Vector3d::Zero();
  Eigen::Matrix4d T_map_source = Eigen::Matrix4d::Identity();

  [[nodiscard]] Eigen::Vector3d sourceFromMap(const Eigen::Vector3d& p_map) const {
    const Eigen::Vector4d q = T_map_source.inverse() * p_map.homogeneous();
    return q.head<3>() / q.w() + source_offset;
  }
};

}  // namespace aerondt
