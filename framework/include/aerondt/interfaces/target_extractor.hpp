// TargetExtractor: map/cloud -> inspection targets with outward normals, and
// every rejected candidate with its reason.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/core/status.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/component.hpp"
#include "aerondt/map/world_map.hpp"

#include <map>
#include <string>
#include <vector>

namespace aerondt {

struct ExtractionResult {
  /// Not ok: InvalidInput (the map lacks what the configuration needs, bad
  /// side files such as images or a CML list), Unavailable, Timeout (the
  /// deadline expired), Internal.
  Status status = Status::internal("not extracted");
  /// When ok: a remark on the result, e.g. fewer feasible targets than the
  /// `count` asked for; may be empty.
  std::string note;
  std::vector<Target> targets;
  std::vector<RejectedCandidate> rejected;
  std::map<std::string, int> rejected_by_reason;
  [[nodiscard]] bool ok() const { return status.ok(); }
};

class TargetExtractor : public Component {
 public:
  [[nodiscard]] virtual ExtractionResult extract(const WorldMap& map, const Deadline& deadline,
                                                 const ProgressFn& progress) = 0;
};

}  // namespace aerondt
