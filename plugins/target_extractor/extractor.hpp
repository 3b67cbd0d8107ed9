// TargetExtractor "surface_targets": scan -> UT inspection targets on planes
// and pipes, spread at a spacing or a count, each checked for what a contact
// probe needs (flat footprint, pipe radius, reachable inclination, free
// standoff, clear approach corridor); plus targets from a condition-
// monitoring CSV and from ArUco markers, snapped to the scanned surface.
// Parameters and their meaning: README.md beside this file.
#pragma once

#include "aerondt/core/params.hpp"
#include "aerondt/interfaces/target_extractor.hpp"

#include <memory>
#include <vector>

namespace aerondt::target_extractor {

[[nodiscard]] std::vector<ParamDecl> surfaceTargetsParams();
/// Throws ConfigError (bad CML CSV) or std::invalid_argument (inconsistent params).
[[nodiscard]] std::unique_ptr<TargetExtractor> makeSurfaceTargets(const ParamSet& params);

}  // namespace aerondt::target_extractor
