// <Targets><Extract>: the targets a TargetExtractor found on the mission's
// scan, selected by region (boxes), by structure (plane or cylinder, radius
// range, facing direction), thinned to a count or a spacing per region, and
// tagged with the region's material hints. Run by flyMission after the
// extractor; pure geometry, no map, so it is unit-tested on its own.
//
// Per <Region>, in the order written: the candidates inside its box, of its
// structure, not inside any <Exclude> and not taken by an earlier region;
// with seat_facing each is moved round its cylinder to where its normal is
// nearest the region's facing; with feasible_only, only those that pass the pre-flight check (the
// runner's: geofence, inclination, cage clearance on the map); then
// with count > 0 the farthest-point selection of that many (from the one
// nearest their centroid), with spacing_m > 0 a greedy thinning (in the
// order along the region's longest extent) so no two are closer. The kept
// surface targets are renamed NAME_01, NAME_02, ... along that extent (CML
// locations and markers keep their ids) and get metadata
// region, material, nominal_thickness_mm and ferromagnetic="false" (not
// flown: checkInspectable) as the region says. Without <Region>s every
// candidate outside the <Exclude>s is kept, with the extractor's ids.
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/mission/mission.hpp"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace aerondt::mission {

struct ExtractOutcome {
  std::vector<Target> targets;
  int candidates = 0;  ///< what the extractor returned
  int excluded = 0;    ///< in an <Exclude>
  /// Per <Region> (not <Exclude>): name, candidates that matched it, kept.
  struct RegionCount {
    std::string name;
    int matched = 0;
    int infeasible = 0;  ///< matched, but refused by the pre-flight check
    int kept = 0;
  };
  std::vector<RegionCount> regions;
  /// One line for the terminal, e.g. "15 target(s) of 2209 candidate(s); p200: 7 of 41;
  /// tank: 8 of 120 (2 refused before flight)".
  [[nodiscard]] std::string summary() const;
};

/// Does `t` match the region's box and structure (not its count/spacing)?
[[nodiscard]] bool matchesRegion(const ExtractRegion& r, const Target& t);

/// Pre-flight check of a candidate (ok: it can be flown); see feasible_only.
using CandidateCheck = std::function<Status(const Target&)>;

/// `check` (may be empty) is asked only about candidates a <Region> matched,
/// before its count/spacing thinning, when sel.feasible_only.
[[nodiscard]] ExtractOutcome selectExtracted(const ExtractSelection& sel,
                                             std::vector<Target> candidates,
                                             const CandidateCheck& check = {});

}  // namespace aerondt::mission
