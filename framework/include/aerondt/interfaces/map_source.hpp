// MapSource: a point cloud or map file -> cleaned cloud + OctoMap.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/core/status.hpp"
#include "aerondt/interfaces/component.hpp"
#include "aerondt/map/world_map.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace aerondt {

struct MapLoadResult {
  /// IoError (missing/unreadable file), InvalidInput (bad content, unknown
  /// extension, nothing left after cleaning), Timeout; the reason names the
  /// file and the cause.
  Status status = Status::internal("not loaded");
  std::shared_ptr<WorldMap> map;    ///< set when ok
  /// Named figures of the load, in order (points_in, dropped_nonfinite,
  /// occupied_voxels, ...), for summaries; may be empty. Filled also on failure.
  std::vector<std::pair<std::string, double>> stats;
  [[nodiscard]] bool ok() const { return status.ok(); }
};

class MapSource : public Component {
 public:
  /// Reads `path` (format from its extension), cleans, builds the OctoMap.
  /// Bad input is a non-ok status with a reason, never a crash. May take seconds.
  [[nodiscard]] virtual MapLoadResult load(const std::string& path, const Deadline& deadline,
                                           const ProgressFn& progress) = 0;
};

}  // namespace aerondt
