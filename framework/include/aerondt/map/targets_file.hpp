// The targets file: what `aerondt targets` writes and a mission reads.
//
//   <targets version="1" source="maps/plant.pcd" frame="world"
//            source_offset="x y z" T_map_source="16 numbers, row-major">
//     <target id="T001" position="x y z" normal="nx ny nz" surface="cylinder"
//             radius_m="0.15" axis="ax ay az" source="extractor">
//       <meta key="curvature" value="0.0012"/>
//     </target>
//   </targets>
#pragma once

#include "aerondt/core/types.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace aerondt {

/// Reads a targets file; throws ConfigError naming file, line, attribute and value.
[[nodiscard]] std::vector<Target> readTargetsFile(const std::string& path);
/// Writes atomically (temp file + rename). Throws std::runtime_error on I/O failure.
void writeTargetsFile(const std::string& path, const std::vector<Target>& targets,
                      const std::string& source);
/// With the map's frame (WorldMap::source_offset, T_map_source), so targets can
/// be given back in the source file's frame: p_source = T^-1 p + offset. Both
/// attributes are written only when the map frame differs from the file's.
void writeTargetsFile(const std::string& path, const std::vector<Target>& targets,
                      const std::string& source, const Eigen::Vector3d& source_offset,
                      const Eigen::Matrix4d& T_map_source);

}  // namespace aerondt
