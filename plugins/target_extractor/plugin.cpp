// Plugin entry: registers TargetExtractor "surface_targets".
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "extractor.hpp"

namespace {
void registerAll(aerondt::plugin::Registry& r) {
  r.add<aerondt::TargetExtractor>(
      "surface_targets",
      "UT inspection targets from a scan: planes and pipes (RANSAC + region growing), "
      "spread at spacing_m or count, filtered for probe footprint, pipe radius, inclination, "
      "free standoff and approach corridor; also from a CML CSV and ArUco markers",
      aerondt::target_extractor::surfaceTargetsParams(),
      [](const aerondt::ParamSet& p) { return aerondt::target_extractor::makeSurfaceTargets(p); });
}
}  // namespace

AERONDT_PLUGIN(target_extractor, "0.1.0", "TargetExtractor", registerAll)
