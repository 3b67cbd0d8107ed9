// The plant world's map for the planner benchmark: maps/plant.pcd through
// the MapSource "octomap_ingest" when that plugin and file are available,
// else a procedural OctoMap of the same hall (sim/worlds/plant.xml's boxes
// and cylinders) with the unobservable parts (tank interior, behind the tank,
// inside solids) left unknown.
#pragma once

#include "aerondt/map/world_map.hpp"

#include <memory>
#include <string>

namespace aerondt::bench {

struct BenchMap {
  std::shared_ptr<const WorldMap> map;
  std::string description;
};

[[nodiscard]] BenchMap loadPlantMap(const std::string& source_dir);

}  // namespace aerondt::bench
