// Condition-monitoring locations: the points an inspection database already
// tracks, as CSV `id,x,y,z[,nx,ny,nz]` (world frame, metres; approximate).
// A header line and `#` comments are allowed.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace aerondt::target_extractor {

struct CmlPoint {
  std::string id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> normal;  ///< unit, if given
  int line = 0;
};

/// Largest |coordinate| of a location: the scan is searched in float (FLANN),
/// so a location must stay far inside float range; no scan spans this much.
inline constexpr double kMaxCmlCoordM = 1e7;

/// Throws ConfigError naming file, line, column and value; also for a
/// directory, a missing file and a file without any location.
[[nodiscard]] std::vector<CmlPoint> readCmlCsv(const std::string& path);

}  // namespace aerondt::target_extractor
