// ApproachPlanner "ompl" on small maps built in code: a maze where the
// straight line is blocked, a wall whose only opening was never observed,
// and the failure statuses. Every trajectory sample is checked with an
// independent CollisionChecker on the same map.
#include "aerondt/map/collision_checker.hpp"
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/loader.hpp"
#include "aerondt/plugin/registry.hpp"

#include "../../planning/test_maps.hpp"
#include "approach_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_ompl_planner();

namespace aerondt {
namespace {

std::shared_ptr<WorldMap> worldOf(std::shared_ptr<octomap::OcTree> tree) {
  auto m = std::make_shared<WorldMap>();
  m->resolution_m = tree->getResolution();
  double x0, y0, z0, x1, y1, z1;
  tree->getMetricMin(x0, y0, z0);
  tree->getMetricMax(x1, y1, z1);
  m->bounds = Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1));
  m->octree = std::move(tree);
  return m;
}

std::unique_ptr<ApproachPlanner> makePlanner(const std::map<std::string, std::string>& given = {}) {
  static plugin::Registry reg = [] {
    plugin::Registry r;
    aerondt_plugin_descriptor_ompl_planner()->register_components(&r);
    return r;
  }();
  const plugin::ComponentInfo* info = reg.find<ApproachPlanner>("ompl");
  EXPECT_NE(info, nullptr);
  ParamSet p;
  for (const auto& [k, v] : given) p.setFromText(info->params, k, v);
  return reg.create<ApproachPlanner>("ompl", p);
}

/// The trajectory keeps cage + trajectory margin (0.25 + 0.05 m by default)
/// from every occupied and unknown voxel, sample to sample.
void expectTrajectoryClear(const PlanResult& r, const CollisionChecker& truth, double radius_m) {
  ASSERT_FALSE(r.trajectory.samples.empty());
  double min_clearance = 1e9;
  for (std::size_t k = 0; k < r.trajectory.samples.size(); ++k) {
    const Eigen::Vector3d& p = r.trajectory.samples[k].position;
    min_clearance = std::min(min_clearance, truth.clearance(p, 2.0));
    if (k > 0) {
      ASSERT_TRUE(truth.capsuleFree(r.trajectory.samples[k - 1].position, p, radius_m))
          << "sample " << k << " at " << p.transpose();
    }
  }
  // FCL distance accuracy is far below a millimetre.
  EXPECT_GE(min_clearance, radius_m - 1e-3);
}

TEST(OmplPlanner, MazePathGoesAroundWithClearance) {
  auto tree = test::mazeMap();
  auto planner = makePlanner();
  planner->setMap(worldOf(tree));
  const CollisionChecker truth(tree);
  const Pose start = Pose::fromYaw(Eigen::Vector3d(1.0, 1.0, 1.2), 0.0);
  const Pose goal = Pose::fromYaw(Eigen::Vector3d(5.5, 3.0, 1.2), 1.5);
  ASSERT_FALSE(truth.capsuleFree(start.position, goal.position, 0.35));  // straight line blocked

  const PlanResult r = planner->plan(start, goal, Deadline::in(5.0));
  ASSERT_TRUE(r.ok()) << r.status;
  EXPECT_TRUE(r.note.empty()) << r.note;
  // Path: every waypoint and segment at cage + clearance margin (0.35 m).
  ASSERT_GE(r.waypoints.size(), 3u);
  EXPECT_TRUE(r.waypoints.front().isApprox(start.position));
  EXPECT_TRUE(r.waypoints.back().isApprox(goal.position));
  for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
    EXPECT_TRUE(truth.capsuleFree(r.waypoints[i - 1], r.waypoints[i], 0.35 - 1e-6));
  }
  expectTrajectoryClear(r, truth, 0.30);
  // It goes through both passages: y > 2.8 at x = 3, y < 1.2 at x = 4.5.
  bool through_first = false;
  bool through_second = false;
  for (const auto& s : r.trajectory.samples) {
    if (std::abs(s.position.x() - 3.0) < 0.05) through_first |= s.position.y() > 2.8;
    if (std::abs(s.position.x() - 4.5) < 0.05) through_second |= s.position.y() < 1.2;
  }
  EXPECT_TRUE(through_first);
  EXPECT_TRUE(through_second);
  // Ends at the goal, at rest, with the goal's yaw.
  const ReferenceState& end = r.trajectory.samples.back();
  EXPECT_LT((end.position - goal.position).norm(), 1e-3);
  EXPECT_LT(end.velocity.norm(), 1e-3);
  EXPECT_NEAR(std::remainder(end.yaw_rad - 1.5, 2 * std::numbers::pi), 0.0, 1e-3);
  EXPECT_GT(r.length_m, (goal.position - start.position).norm());
  EXPECT_GT(r.planning_time_s, 0.0);
}

TEST(OmplPlanner, DoesNotFlyThroughUnobservedGap) {
  auto tree = test::gapMap(false);
  const Pose start = Pose::fromYaw(Eigen::Vector3d(1.5, 2.0, 1.2), 0.0);
  const Pose goal = Pose::fromYaw(Eigen::Vector3d(4.5, 2.0, 1.2), 0.0);
  {
    auto planner = makePlanner();
    planner->setMap(worldOf(tree));
    const PlanResult r = planner->plan(start, goal, Deadline::in(5.0));
    EXPECT_EQ(r.status.code(), StatusCode::NoSolution) << r.status;
    EXPECT_NE(r.status.reason().find("unreachable"), std::string::npos) << r.status;
  }
  {
    // Without the components short-cut the search itself must fail.
    auto planner = makePlanner({{"reachability_check", "false"}, {"time_budget_s", "0.2"}});
    planner->setMap(worldOf(tree));
    const PlanResult r = planner->plan(start, goal, Deadline::in(5.0));
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(r.status.code() == StatusCode::Timeout || r.status.code() == StatusCode::NoSolution)
        << r.status;
  }
  {
    // Configured to trust unknown space, it flies through the gap.
    auto planner = makePlanner({{"unknown_is_occupied", "false"}});
    planner->setMap(worldOf(tree));
    const PlanResult r = planner->plan(start, goal, Deadline::in(5.0));
    ASSERT_TRUE(r.ok()) << r.status;
    CollisionOptions lax;
    lax.unknown_is_occupied = false;
    expectTrajectoryClear(r, CollisionChecker(tree, lax), 0.30);
  }
}

TEST(OmplPlanner, TakesTheObservedDetourInsteadOfTheGap) {
  auto tree = test::gapMap(true);
  auto planner = makePlanner();
  planner->setMap(worldOf(tree));
  const Pose start = Pose::fromYaw(Eigen::Vector3d(1.5, 2.0, 1.2), 0.0);
  const Pose goal = Pose::fromYaw(Eigen::Vector3d(4.5, 2.0, 1.2), 0.0);
  const PlanResult r = planner->plan(start, goal, Deadline::in(5.0));
  ASSERT_TRUE(r.ok()) << r.status;
  expectTrajectoryClear(r, CollisionChecker(tree), 0.30);
  for (const auto& s : r.trajectory.samples) {
    if (std::abs(s.position.x() - 3.0) < 0.15) {
      EXPECT_GT(s.position.y(), 3.1) << "crossed the wall outside the observed channel";
    }
  }
}

TEST(OmplPlanner, FailureStatuses) {
  // A closed box (walls 0.2 m thick) around x, y in [4, 5.6] x [2.2, 3.8]
  // in the maze's far room: a free pocket nothing can reach.
  auto tree = test::buildMap(
      Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(6.0, 4.0, 2.5)), 0.1,
      [](const Eigen::Vector3d& p) {
        if (p.z() < 0.1 || p.z() > 2.4) return test::Cell::Occupied;
        if (p.x() > 2.9 && p.x() < 3.1 && p.y() < 2.8) return test::Cell::Occupied;
        const bool in_outer = test::inBox(p, {3.8, 1.0, 0.0}, {5.8, 4.0, 2.5});
        const bool in_inner = test::inBox(p, {4.0, 1.2, 0.0}, {5.6, 3.8, 2.5});
        if (in_outer && !in_inner) return test::Cell::Occupied;
        return test::Cell::Free;
      });
  auto planner = makePlanner();
  const Pose start = Pose::fromYaw(Eigen::Vector3d(1.0, 1.0, 1.2), 0.0);
  EXPECT_EQ(planner->plan(start, start, Deadline::in(1.0)).status.code(),
            StatusCode::Unavailable);  // no map yet
  planner->setMap(worldOf(tree));

  auto expectStatus = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& g, StatusCode want,
                          const char* word, Deadline d = Deadline::in(2.0)) {
    const PlanResult r = planner->plan(Pose::fromYaw(s, 0), Pose::fromYaw(g, 0), d);
    EXPECT_EQ(r.status.code(), want) << r.status;
    EXPECT_NE(r.status.reason().find(word), std::string::npos) << r.status;
    EXPECT_TRUE(r.trajectory.empty());
  };
  const Eigen::Vector3d free_goal(2.0, 3.4, 1.2);
  expectStatus({3.0, 1.0, 1.2}, free_goal, StatusCode::InvalidStart,
               "no straight move");  // in the wall
  expectStatus({1.0, 1.0, 0.2}, free_goal, StatusCode::InvalidStart,
               "collision");  // 0.1 m off the floor
  expectStatus(start.position, {3.0, 2.0, 1.2}, StatusCode::InvalidGoal, "collision");
  expectStatus(start.position, {8.0, 2.0, 1.2}, StatusCode::InvalidGoal, "outside the map");
  expectStatus(start.position, {4.8, 2.5, 1.2}, StatusCode::NoSolution, "unreachable");
  // A deadline that has already passed leaves no time to search.
  expectStatus(start.position, {3.4, 3.4, 1.2}, StatusCode::Timeout, "within", Deadline::in(0.0));
  const double nan = std::nan("");
  expectStatus({nan, 1, 1}, free_goal, StatusCode::InvalidStart, "finite");
  expectStatus(start.position, {1, nan, 1}, StatusCode::InvalidGoal, "finite");
}

TEST(OmplPlanner, EscapesAStartInsideTheMargin) {
  // 0.2 m from the maze wall (face at x = 2.9): inside cage + margin (0.35 m)
  // but within the map's 0.1 m of the cage itself, as a cut-short back-off
  // leaves the vehicle. The plan first moves straight away (never closer to
  // anything than the start), then flies the checked trajectory.
  auto tree = test::mazeMap();
  const CollisionChecker truth(tree);
  auto planner = makePlanner();
  planner->setMap(worldOf(tree));
  const Eigen::Vector3d start(2.7, 1.0, 1.2), goal(2.0, 3.4, 1.2);
  const PlanResult r = planner->plan(Pose::fromYaw(start, 0), Pose::fromYaw(goal, 0), Deadline::in(2.0));
  ASSERT_TRUE(r.ok()) << r.status;
  EXPECT_NE(r.note.find("escaped"), std::string::npos) << r.note;
  ASSERT_GE(r.waypoints.size(), 3u);
  EXPECT_EQ(r.waypoints.front(), start);
  const double c0 = truth.clearance(start, 1.0);
  const double rad = 0.35;
  EXPECT_GE(truth.clearance(r.waypoints[1], 1.0), rad);
  bool escaped = false;
  for (const auto& smp : r.trajectory.samples) {
    const double c = truth.clearance(smp.position, 1.0);
    EXPECT_GE(c, c0 - 1e-3) << smp.position.transpose();
    if (c >= rad) escaped = true;
    // Once out, the rest keeps the smoother's swept sphere free.
    if (escaped) {
      EXPECT_GE(c, 0.3 - 1e-3) << smp.position.transpose();
    }
  }
  EXPECT_LT((r.trajectory.samples.back().position - goal).norm(), 1e-6);
}

TEST(OmplPlanner, ClearanceQueryMatchesTheChecker) {
  auto tree = test::mazeMap();
  auto planner = makePlanner();
  const CollisionChecker truth(tree);
  EXPECT_EQ(planner->clearance({1, 1, 1}, 1.0), 0.0);  // no map: nothing is known
  planner->setMap(worldOf(tree));
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1, 1, 1.2), Eigen::Vector3d(2.7, 1, 1.2),
                                  Eigen::Vector3d(3.0, 3.4, 1.0)}) {
    EXPECT_DOUBLE_EQ(planner->clearance(p, 1.0), truth.clearance(p, 1.0));
  }
  EXPECT_NEAR(planner->clearance({2.7, 1, 1.2}, 1.0), 0.2, 1e-3);  // wall face at x = 2.9
}

TEST(OmplPlanner, OptimizingPlannersSolveTheMaze) {
  auto tree = test::mazeMap();
  const CollisionChecker truth(tree);
  for (const char* name : {"informed_rrtstar", "bitstar"}) {
    auto planner = makePlanner({{"planner", name}, {"time_budget_s", "0.3"}});
    planner->setMap(worldOf(tree));
    const PlanResult r = planner->plan(Pose::fromYaw({1.0, 1.0, 1.2}, 0),
                                       Pose::fromYaw({5.5, 3.0, 1.2}, 0), Deadline::in(5.0));
    ASSERT_TRUE(r.ok()) << name << ": " << r.status;
    expectTrajectoryClear(r, truth, 0.30);
  }
}

TEST(OmplPlanner, SharedLibraryLoadsAndDeclaresItsParameters) {
  plugin::Registry reg;
  plugin::Loader loader(reg);
  const Status loaded = loader.loadLibrary(AERONDT_OMPL_PLANNER_MODULE);
  ASSERT_TRUE(loaded.ok()) << loaded;
  const plugin::ComponentInfo* info = reg.find<ApproachPlanner>("ompl");
  ASSERT_NE(info, nullptr);
  const auto has = [&](const std::string& name) {
    return std::any_of(info->params.begin(), info->params.end(),
                       [&](const ParamDecl& d) { return d.name == name; });
  };
  for (const char* name : {"planner", "time_budget_s", "cage_radius_m", "clearance_margin_m",
                           "unknown_is_occupied"}) {
    EXPECT_TRUE(has(name)) << name;
  }
  EXPECT_FALSE(has("seed"));  // the run's seed comes with activate(ComponentContext)
  ParamSet p;
  EXPECT_THROW(p.setFromText(info->params, "planner", "prm"), std::invalid_argument);
}

}  // namespace
}  // namespace aerondt
