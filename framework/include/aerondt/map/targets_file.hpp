// The targets file: what `aerondt targets` writes and a mission reads.
//
//   <targets version="1" source="maps/plant.pcd" frame="world">
//     <target id="T001" position="x y z" normal="nx ny nz" surface="cylinder"
//             radius_m="0.15" axis="ax ay az" source="extractor">
//       <meta key="curvature" value="0.0012"/>
//     </target>
//   </targets>
#pragma once

#include "aerondt/core/types.hpp"

#include <string>
#include <vector>

namespace aerondt {

/// Reads a targets file; throws ConfigError naming file, line, attribute and value.
[[nodiscard]] std::vector<Target> readTargetsFile(const std::string& path);
/// Writes atomically (temp file + rename). Throws std::runtime_error on I/O failure.
void writeTargetsFile(const std::string& path, const std::vector<Target>& targets,
                      const std::string& source);

}  // namespace aerondt
