// Names of the approach planner's statuses (interfaces/approach_planner.hpp).
#include "aerondt/interfaces/approach_planner.hpp"

namespace aerondt {

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Success: return "success";
    case PlanStatus::InvalidStart: return "invalid_start";
    case PlanStatus::InvalidGoal: return "invalid_goal";
    case PlanStatus::GoalOutsideMap: return "goal_outside_map";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::NoSolution: return "no_solution";
    case PlanStatus::NoMap: return "no_map";
  }
  return "unknown";
}

}  // namespace aerondt
