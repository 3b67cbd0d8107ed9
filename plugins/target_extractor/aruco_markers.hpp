// ArUco markers seen in camera images with known intrinsics and camera poses
// (an images dir with cameras.json: [{"image","width","height","fx","fy","cx",
// "cy","T_world_camera": 16 numbers row-major}], OpenCV camera convention z
// forward, x right, y down). OpenCV stays inside aruco_markers.cpp.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace aerondt::target_extractor {

/// One marker, fused over every image that saw it.
struct MarkerSighting {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< marker centre, world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< marker z axis (out of its face), world
  int views = 0;
  double spread_m = 0.0;  ///< largest distance of a single view's centre from the fused one
};

struct MarkerScan {
  std::vector<MarkerSighting> markers;  ///< sorted by id
  int images = 0;                       ///< images read
  std::vector<std::string> warnings;    ///< unreadable images etc.
};

/// Names accepted for `dictionary`, e.g. "DICT_4X4_50".
[[nodiscard]] std::vector<std::string> arucoDictionaryNames();

/// Throws ConfigError for a missing or malformed cameras.json (naming the
/// entry and field) or an unknown dictionary.
[[nodiscard]] MarkerScan detectMarkers(const std::string& images_dir, const std::string& dictionary,
                                       double marker_length_m);

}  // namespace aerondt::target_extractor
