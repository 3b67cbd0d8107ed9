// OMPL search, simplification and re-check: the plugin's only OMPL
// translation unit (OMPL headers are slow to compile; keep them here).
#include "search.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace aerondt::ompl_planner {
namespace {

Eigen::Vector3d toEigen(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1], v->values[2]};
}

void fromEigen(const Eigen::Vector3d& p, ob::State* s) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  v->values[0] = p.x();
  v->values[1] = p.y();
  v->values[2] = p.z();
}

/// A motion is the sphere swept along the segment: exact, no resolution.
class SweptSphereValidator final : public ob::MotionValidator {
 public:
  SweptSphereValidator(const ob::SpaceInformationPtr& si, const CollisionChecker& c, double r)
      : ob::MotionValidator(si), checker_(c), radius_(r) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    return checker_.capsuleFree(toEigen(s1), toEigen(s2), radius_);
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector3d a = toEigen(s1);
    const Eigen::Vector3d b = toEigen(s2);
    if (checker_.capsuleFree(a, b, radius_)) return true;
    // Largest fraction whose sub-segment is free (bisection, 1 mm).
    double lo = 0.0;
    double hi = 1.0;
    const double len = (b - a).norm();
    while ((hi - lo) * len > 1e-3) {
      const double mid = 0.5 * (lo + hi);
      if (checker_.capsuleFree(a, a + mid * (b - a), radius_)) lo = mid;
      else hi = mid;
    }
    if (last_valid.first != nullptr) fromEigen(a + lo * (b - a), last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const CollisionChecker& checker_;
  double radius_;
};

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<Eigen::Vector3d> toPolyline(const og::PathGeometric& path) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(toEigen(path.getState(i)));
  return out;
}

}  // namespace

void seedOmplOnce(unsigned seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed == 0 ? 1u : seed);
  });
}

double polylineLength(const std::vector<Eigen::Vector3d>& path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

bool polylineFree(const CollisionChecker& checker, const std::vector<Eigen::Vector3d>& path,
                  double radius_m, double step_m) {
  if (path.empty()) return false;
  for (const auto& p : path) {
    if (!checker.sphereFree(p, radius_m)) return false;
  }
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d& a = path[i - 1];
    const Eigen::Vector3d& b = path[i];
    if (!checker.capsuleFree(a, b, radius_m)) return false;
    const int n = static_cast<int>(std::ceil((b - a).norm() / step_m));
    for (int k = 1; k < n; ++k) {
      if (!checker.sphereFree(a + (b - a) * (double(k) / n), radius_m)) return false;
    }
  }
  return true;
}

SearchResult search(const CollisionChecker& checker, const Eigen::Vector3d& start,
                    const Eigen::Vector3d& goal, const SearchOptions& o,
                    const Deadline& deadline) {
  SearchResult r;
  const auto t0 = std::chrono::steady_clock::now();

  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, o.bounds.min()[i]);
    bounds.setHigh(i, std::max(o.bounds.max()[i], o.bounds.min()[i] + 1e-6));
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const double radius = o.radius_m;
  si->setStateValidityChecker([&checker, radius, si_raw = si.get()](const ob::State* s) {
    return si_raw->satisfiesBounds(s) && checker.sphereFree(toEigen(s), radius);
  });
  if (o.continuous_motion) {
    si->setMotionValidator(std::make_shared<SweptSphereValidator>(si, checker, radius));
  } else {
    const double extent = std::max(space->getMaximumExtent(), 1e-6);
    si->setStateValidityCheckingResolution(std::clamp(o.motion_resolution_m / extent, 1e-6, 1.0));
  }
  si->setup();

  ob::ScopedState<> s(space), g(space);
  fromEigen(start, s.get());
  fromEigen(goal, g.get());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner;
  if (o.planner == "informed_rrtstar") {
    auto p = std::make_shared<og::InformedRRTstar>(si);
    if (o.range_m > 0) p->setRange(o.range_m);
    planner = p;
  } else if (o.planner == "bitstar") {
    planner = std::make_shared<og::BITstar>(si);
  } else {
    auto p = std::make_shared<og::RRTConnect>(si);
    if (o.range_m > 0) p->setRange(o.range_m);
    planner = p;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();

  const double budget = std::min(o.time_budget_s, std::max(0.0, deadline.remaining_s()));
  const ob::PlannerStatus st = planner->solve(ob::timedPlannerTerminationCondition(budget));
  r.solve_time_s = seconds(t0);

  if (st != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    if (st == ob::PlannerStatus::APPROXIMATE_SOLUTION || pdef->hasApproximateSolution()) {
      r.status = Status::noSolution(
          "only an approximate solution (" + std::to_string(pdef->getSolutionDifference()) +
          " m short of the goal) within " + std::to_string(budget) + " s");
    } else if (st == ob::PlannerStatus::TIMEOUT) {
      r.status = Status::timeout("no path found within " + std::to_string(budget) + " s (" +
                                 o.planner + ")");
    } else {
      r.status = Status::noSolution(std::string("planner: ") + st.asString());
    }
    return r;
  }

  og::PathSimplifier ps(si);
  // Simplifies the planner's current solution and re-checks it at fine
  // resolution; the raw path is the fallback if simplification produced
  // something the dense check rejects. Empty if neither passes.
  auto finishPath = [&]() -> std::vector<Eigen::Vector3d> {
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    const std::vector<Eigen::Vector3d> raw = toPolyline(*path);
    const auto t1 = std::chrono::steady_clock::now();
    if (o.simplify == Simplify::Max) {
      ps.simplifyMax(*path);
    } else if (o.simplify == Simplify::TimeBounded) {
      // Shortcut and vertex reduction until nothing improves or time is up
      // (no B-spline smoothing: the min-snap stage smooths, and every vertex
      // it would add becomes a trajectory waypoint).
      const double t_simp = std::min(o.simplify_time_s, std::max(0.0, deadline.remaining_s()));
      const ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(t_simp);
      bool changed = true;
      for (int round = 0; changed && round < 20 && !ptc(); ++round) {
        changed = ps.reduceVertices(*path);
        changed = ps.shortcutPath(*path) || changed;
        changed = ps.collapseCloseVertices(*path) || changed;
      }
    }
    r.simplify_time_s += seconds(t1);
    std::vector<Eigen::Vector3d> poly = toPolyline(*path);
    poly.front() = start;
    poly.back() = goal;
    if (!o.recheck) return poly;
    if (polylineFree(checker, poly, radius, o.recheck_step_m)) return poly;
    poly = raw;
    poly.front() = start;
    poly.back() = goal;
    if (polylineFree(checker, poly, radius, o.recheck_step_m)) return poly;
    return {};
  };

  std::vector<Eigen::Vector3d> best = finishPath();
  double best_len = best.empty() ? 1e300 : polylineLength(best);
  // RRTConnect returns its first solution; further short runs find other
  // routes (homotopy classes) that shortcutting alone cannot reach, and the
  // shortest simplified one is kept.
  if (o.planner == "rrtconnect" && o.attempts > 1) {
    const auto t2 = std::chrono::steady_clock::now();
    for (int a = 1; a < o.attempts; ++a) {
      const double left = std::min(o.improve_time_s - seconds(t2), deadline.remaining_s());
      if (left <= 0) break;
      planner->clear();
      pdef->clearSolutionPaths();
      const ob::PlannerStatus sa = planner->solve(ob::timedPlannerTerminationCondition(left));
      if (sa != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) continue;
      std::vector<Eigen::Vector3d> cand = finishPath();
      const double len = cand.empty() ? 1e300 : polylineLength(cand);
      if (len < best_len) {
        best_len = len;
        best = std::move(cand);
      }
    }
  }
  r.solve_time_s = seconds(t0) - r.simplify_time_s;
  if (best.empty()) {
    r.status = Status::noSolution("planned path failed the dense re-check");
    return r;
  }
  r.path = std::move(best);
  r.length_m = best_len;
  r.status = Status::success();
  return r;
}

}  // namespace aerondt::ompl_planner
