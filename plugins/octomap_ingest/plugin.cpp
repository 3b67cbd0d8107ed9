// Plugin entry: registers MapSource "octomap_ingest".
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"

#include "octomap_ingest.hpp"

namespace {

void registerAll(aerondt::plugin::Registry& r) {
  r.add<aerondt::MapSource>(
      "octomap_ingest",
      "Reads .pcd/.ply scans (PCL) or .bt/.ot OctoMaps, cleans the cloud and builds an "
      "OctoMap with free space ray-cast from the sensor origins (fast parallel insertion "
      "equal to octomap's insertPointCloud)",
      aerondt::octomap_ingest::ingestParams(),
      [](const aerondt::ParamSet& p) -> std::unique_ptr<aerondt::MapSource> {
        return std::make_unique<aerondt::octomap_ingest::OctomapIngest>(p);
      });
}

}  // namespace

AERONDT_PLUGIN(octomap_ingest, "0.1.0", "MapSource", registerAll)
