// TargetExtractor: map/cloud -> inspection targets with outward normals, and
// every rejected candidate with its reason.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/component.hpp"
#include "aerondt/map/world_map.hpp"

#include <map>
#include <string>
#include <vector>

namespace aerondt {

struct ExtractionResult {
  bool ok = false;
  std::string reason;
  std::vector<Target> targets;
  std::vector<RejectedCandidate> rejected;
  std::map<std::string, int> rejected_by_reason;
};

class TargetExtractor : public Component {
 public:
  [[nodiscard]] virtual ExtractionResult extract(const WorldMap& map, const Deadline& deadline,
                                                 const ProgressFn& progress) = 0;
};

}  // namespace aerondt
