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

/// Which axis of the file points up (the map's z is up: the probe's
/// inclination limits are judged against it).
enum class UpAxis { PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ };

/// From the file's coordinates to the map frame, in this order:
///   p_map = transform * R_up * VP * (p_file - offset)
/// offset: subtracted first, in double (a UTM easting of 5e5 m leaves 3 cm of
/// float precision; the difference keeps the file's own); VP: the VIEWPOINT
/// orientation q, as a rotation about the VIEWPOINT position (the sensor's
/// axes in the file's frame, as PCL's viewer shows it; skipped with per-point
/// vp fields, whose clouds are already in the world frame); R_up: the rotation
/// taking `up` to +z; transform: a rigid 4x4 given by the user.
struct FrameOptions {
  bool offset_auto = false;  ///< offset: the bounding box's centre (rounded), if far from 0
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  bool viewpoint_orientation = true;
  UpAxis up = UpAxis::PlusZ;
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
};

/// Beyond this |coordinate| (file units) `offset_auto` moves the cloud: float
/// precision there is 1/16 of a unit or worse.
inline constexpr double kAutoOffsetBeyond = 1e5;

/// The rotation taking `up` to +z (a proper rotation; +z: identity).
[[nodiscard]] Eigen::Matrix3d upRotation(UpAxis up);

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
  /// What was applied: p_map = T_map_source * (p_file - offset).
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Matrix4d T_map_source = Eigen::Matrix4d::Identity();
};

/// Reads a .pcd or .ply file into the map frame of `frame`; the given
/// `origin` is in the map frame. Never throws; PCL's console output is silenced.
[[nodiscard]] CloudReadResult readCloud(const std::string& path, const Eigen::Vector3f& origin,
                                        OriginMode mode, const FrameOptions& frame = {});

}  // namespace aerondt::octomap_ingest
