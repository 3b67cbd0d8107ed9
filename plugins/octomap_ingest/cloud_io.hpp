// Reading point clouds (PCD in every encoding, PLY) through PCL into the SDK's
// PointCloud, with the sensor origins: per-point viewpoints (fields vp_x vp_y
// vp_z, pcl::PointWithViewpoint, as `aerondt sim scan` writes), else the
// file's VIEWPOINT, else the caller's origin. PCL stays inside cloud_io.cpp.
#pragma once

#include "aerondt/map/world_map.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace aerondt::octomap_ingest {

enum class OriginMode {
  Auto,   ///< vp_* fields, else a non-zero VIEWPOINT, else the given origin
  Given,  ///< always the given origin
};

struct CloudReadResult {
  bool ok = false;
  std::string reason;         ///< names the file and the cause when !ok
  PointCloud cloud;           ///< raw: may hold non-finite points
  std::string origin_source;  ///< "vp fields", "VIEWPOINT" or "given"
  std::size_t points_in = 0;  ///< points the file holds
};

/// Reads a .pcd or .ply file. Never throws; PCL's console output is silenced.
[[nodiscard]] CloudReadResult readCloud(const std::string& path, const Eigen::Vector3f& origin,
                                        OriginMode mode);

}  // namespace aerondt::octomap_ingest
