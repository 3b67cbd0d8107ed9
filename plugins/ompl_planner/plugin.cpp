// Plugin entry: registers ApproachPlanner "ompl".
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"

#include "approach_planner.hpp"

namespace {

void registerAll(aerondt::plugin::Registry& r) {
  r.add<aerondt::ApproachPlanner>(
      "ompl",
      "OMPL approach planner (RRTConnect, InformedRRT* or BIT*) for the cage sphere plus a "
      "margin, checked with FCL against the OctoMap with unknown space blocked by default; "
      "time-bounded simplification, dense re-check, minimum-snap trajectory repaired where "
      "it cuts corners",
      aerondt::ompl_planner::plannerParams(),
      [](const aerondt::ParamSet& p) -> std::unique_ptr<aerondt::ApproachPlanner> {
        return std::make_unique<aerondt::ompl_planner::OmplApproachPlanner>(
            aerondt::ompl_planner::configFromParams(p));
      });
}

}  // namespace

AERONDT_PLUGIN(ompl_planner, "0.1.0", "ApproachPlanner", registerAll)
