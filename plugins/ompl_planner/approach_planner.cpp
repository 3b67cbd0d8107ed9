// The "ompl" ApproachPlanner component (see approach_planner.hpp).
#include "approach_planner.hpp"
#include "escape.hpp"

#include "aerondt/core/param_bindings.hpp"

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <sstream>

namespace aerondt::ompl_planner {
namespace {

std::string fmtVec(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
}

std::string fmtNum(double v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << v;
  return s.str();
}

double trajectoryLength(const SampledTrajectory& t) {
  double l = 0.0;
  for (std::size_t k = 1; k < t.samples.size(); ++k) {
    l += (t.samples[k].position - t.samples[k - 1].position).norm();
  }
  return l;
}

using C = PlannerConfig;

/// Each parameter once: declaration and the field it sets.
ParamBindings<C> bindings() {
  ParamBindings<C> b;
  b.text("planner", [](C& c) -> auto& { return c.search.planner; }, "rrtconnect",
         "OMPL planner: rrtconnect (first solution), informed_rrtstar or bitstar "
         "(optimize path length for the whole time budget)",
         {"rrtconnect", "informed_rrtstar", "bitstar"})
      .real("time_budget_s", [](C& c) -> auto& { return c.search.time_budget_s; }, 1.0, "s",
            "search time limit (also bounded by the caller's deadline)", 0.001, 600.0)
      .real("cage_radius_m", &C::cage_radius_m, 0.25, "m",
            "radius of the sphere enclosing the cage", 0.01, 5.0)
      .real("clearance_margin_m", &C::clearance_margin_m, 0.10, "m",
            "added to the cage radius for the planned path", 0.0, 5.0)
      .real("trajectory_margin_m", &C::trajectory_margin_m, 0.05, "m",
            "added to the cage radius for the smooth trajectory (<= clearance margin: "
            "the polynomial may deviate from the path by the difference)",
            0.0, 5.0)
      .flag("unknown_is_occupied", [](C& c) -> auto& { return c.collision.unknown_is_occupied; },
            true, "treat unobserved space as an obstacle (off: fly through unmapped space)")
      .flag("fcl_exact", [](C& c) -> auto& { return c.collision.fcl_exact; }, false,
            "decide near-obstacle checks with FCL against the octree instead of the "
            "voxel grid (same answers, slower)")
      .real("occupancy_threshold", [](C& c) -> auto& { return c.collision.occupancy_threshold; },
            0.5, "", "voxel occupancy probability counted as occupied", 0.01, 0.99)
      .integer("attempts", [](C& c) -> auto& { return c.search.attempts; }, 8,
               "rrtconnect: runs after the first solution within improve_time_s, the "
               "shortest simplified path is kept (1: first solution only)",
               1, 1000)
      .real("improve_time_s", [](C& c) -> auto& { return c.search.improve_time_s; }, 0.01, "s",
            "time for the extra rrtconnect runs", 0.0, 60.0)
      .real("simplify_time_s", [](C& c) -> auto& { return c.search.simplify_time_s; }, 0.02, "s",
            "path simplification time limit", 0.0, 10.0)
      .real("recheck_step_m", [](C& c) -> auto& { return c.search.recheck_step_m; }, 0.02, "m",
            "sample spacing of the final dense path re-check", 0.001, 1.0)
      .real("range_m", [](C& c) -> auto& { return c.search.range_m; }, 0.0, "m",
            "RRT extension length (0: OMPL's default)", 0.0, 100.0)
      .real("max_vel_mps", [](C& c) -> auto& { return c.smooth.min_snap.max_vel_mps; }, 0.5,
            "m/s", "trajectory speed limit (Table I)", 0.01, 10.0)
      .real("max_acc_mps2", [](C& c) -> auto& { return c.smooth.min_snap.max_acc_mps2; }, 0.25,
            "m/s^2", "trajectory acceleration limit (Table I)", 0.01, 20.0)
      .real("max_yaw_rate_radps",
            [](C& c) -> auto& { return c.smooth.min_snap.max_yaw_rate_radps; }, 0.8, "rad/s",
            "trajectory yaw-rate limit", 0.01, 10.0)
      .integer("max_smoothing_iterations", [](C& c) -> auto& { return c.smooth.max_iterations; },
               12, "trajectory regenerations with added waypoints before failing", 0, 100)
      .flag("lattice_search", &C::lattice_search, true,
            "also search a lattice with A* (string-pulled); the shorter checked path "
            "of it and the OMPL planner wins")
      .real("lattice_time_s", &C::lattice_time_s, 0.05, "s", "time limit of the lattice search",
            0.0, 60.0)
      .flag("reachability_check", &C::reachability_check, true,
            "answer no_solution at once when start and goal lie in separate free regions");
  return b;
}

}  // namespace

std::vector<ParamDecl> plannerParams() { return bindings().declarations(); }

PlannerConfig configFromParams(const ParamSet& p) {
  PlannerConfig c = bindings().read(p);
  c.trajectory_margin_m = std::min(c.trajectory_margin_m, c.clearance_margin_m);
  return c;
}

OmplApproachPlanner::OmplApproachPlanner(PlannerConfig config) : config_(std::move(config)) {
  config_.search.radius_m = config_.cage_radius_m + config_.clearance_margin_m;
  config_.smooth.radius_m =
      config_.cage_radius_m + std::min(config_.trajectory_margin_m, config_.clearance_margin_m);
}

void OmplApproachPlanner::activate(const ComponentContext& ctx) {
  seed_ = ctx.seed;
  seedOmplOnce(seed_);
}

void OmplApproachPlanner::setMap(std::shared_ptr<const WorldMap> map) {
  map_ = std::move(map);
  checker_.reset();
  components_ = FreeSpaceComponents();
  lattice_ = LatticeSearch();
  if (!map_ || !map_->octree) return;
  checker_ = std::make_unique<CollisionChecker>(map_->octree, config_.collision);
  bounds_ = map_->bounds;
  if (bounds_.isEmpty()) {
    double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
    map_->octree->getMetricMin(x0, y0, z0);
    map_->octree->getMetricMax(x1, y1, z1);
    bounds_ = Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1));
  }
  config_.search.bounds = bounds_;
  if (config_.reachability_check) {
    const double step = std::max(map_->octree->getResolution(), 0.1);
    components_ = FreeSpaceComponents(*checker_, bounds_, config_.search.radius_m, step);
  }
  if (config_.lattice_search) {
    const double step = std::max(2.0 * map_->octree->getResolution(), 0.2);
    lattice_ = LatticeSearch(*checker_, bounds_, config_.search.radius_m, step);
  }
}

PlanResult OmplApproachPlanner::planWithEscape(const Pose& start_pose, const Eigen::Vector3d& via,
                                               const Pose& goal_pose, const Deadline& deadline,
                                               const std::string& why) {
  const auto t0 = std::chrono::steady_clock::now();
  const double yaw = start_pose.yaw_rad();
  PlanResult r = plan(Pose::fromYaw(via, yaw), goal_pose, deadline);
  const std::string esc = "escaped " + fmtNum((via - start_pose.position).norm()) + " m to " +
                          fmtVec(via) + " (" + why + ")";
  if (!r.ok()) {
    r.status = Status(r.status.code(), r.status.reason() + " [after: " + esc + "]");
    return r;
  }
  trajectory::MinSnapResult out = trajectory::generateMinSnap(
      {trajectory::Waypoint{start_pose.position, yaw, std::nullopt},
       trajectory::Waypoint{via, yaw, std::nullopt}},
      config_.smooth.min_snap);
  if (!out.ok() || out.trajectory.dt_s != r.trajectory.dt_s) {
    r.status =
        Status::invalidStart("escape trajectory: " +
                             (out.ok() ? std::string("sample rates differ") : out.status.reason()));
    r.trajectory = {};
    return r;
  }
  auto& s = out.trajectory.samples;
  s.insert(s.end(), r.trajectory.samples.begin() + (r.trajectory.samples.empty() ? 0 : 1),
           r.trajectory.samples.end());
  r.trajectory.samples = std::move(s);
  r.waypoints.insert(r.waypoints.begin(), start_pose.position);
  r.length_m += (via - start_pose.position).norm();
  r.note = esc;
  r.planning_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

double OmplApproachPlanner::clearance(const Eigen::Vector3d& p, double max_m) const {
  if (!checker_) return 0.0;
  return checker_->clearance(p, max_m);
}

PlanResult OmplApproachPlanner::plan(const Pose& start_pose, const Pose& goal_pose,
                                     const Deadline& deadline) {
  seedOmplOnce(seed_);  // not activated (tests): the default seed
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r;
  auto finish = [&](Status s) {
    r.status = std::move(s);
    r.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  if (!checker_) return finish(Status::unavailable("no map with an octree was set"));
  const Eigen::Vector3d start = start_pose.position;
  const Eigen::Vector3d goal = goal_pose.position;
  const double rad = config_.search.radius_m;
  if (!start.allFinite()) return finish(Status::invalidStart("start is not finite"));
  if (!goal.allFinite()) return finish(Status::invalidGoal("goal is not finite"));
  if (!bounds_.contains(start)) {
    return finish(Status::invalidStart("start " + fmtVec(start) + " is outside the map"));
  }
  if (!checker_->sphereFree(start, rad)) {
    const std::string where = "start " + fmtVec(start) + " in collision: clearance " +
                              fmtNum(checker_->clearance(start, rad)) + " m < " + fmtNum(rad) +
                              " m (cage + margin)";
    EscapeOptions eo;
    eo.radius_m = rad;
    eo.cage_radius_m = config_.cage_radius_m;
    eo.tolerance_m = map_->octree->getResolution();
    const auto q = escapePoint(*checker_, bounds_, start, eo);
    if (!q) return finish(Status::invalidStart(where + ", and no straight move away frees it"));
    return planWithEscape(start_pose, *q, goal_pose, deadline, where);
  }
  if (!bounds_.contains(goal)) {
    return finish(Status::invalidGoal("goal " + fmtVec(goal) + " is outside the map " +
                                      fmtVec(bounds_.min()) + "-" + fmtVec(bounds_.max())));
  }
  if (!checker_->sphereFree(goal, rad)) {
    return finish(Status::invalidGoal("goal " + fmtVec(goal) + " in collision: clearance " +
                                      fmtNum(checker_->clearance(goal, rad)) + " m < " +
                                      fmtNum(rad) + " m (cage + margin)"));
  }
  if (!components_.empty()) {
    const auto ls = components_.label(start);
    const auto lg = components_.label(goal);
    if (ls != 0 && lg != 0 && ls != lg) {
      return finish(Status::noSolution(
          "goal unreachable: start and goal lie in separate free regions of the " +
          std::string(config_.collision.unknown_is_occupied ? "known " : "") + "map for a " +
          fmtNum(rad) + " m sphere"));
    }
  }

  std::vector<Eigen::Vector3d> path;
  if (checker_->capsuleFree(start, goal, rad)) {
    path = {start, goal};  // the straight line is free: nothing to search
  } else {
    SearchResult s = search(*checker_, start, goal, config_.search, deadline);
    std::vector<Eigen::Vector3d> lp;
    if (!lattice_.empty() && !deadline.expired()) {
      const Deadline dl = Deadline::in(std::min(config_.lattice_time_s, deadline.remaining_s()));
      lp = lattice_.plan(*checker_, start, goal, dl);
      if (!lp.empty()) lp = shortenPolyline(*checker_, std::move(lp), rad);
      if (!lp.empty() && !polylineFree(*checker_, lp, rad, config_.search.recheck_step_m)) lp.clear();
    }
    if (s.status.ok()) {
      std::vector<Eigen::Vector3d> sp = shortenPolyline(*checker_, s.path, rad);
      if (polylineFree(*checker_, sp, rad, config_.search.recheck_step_m)) s.path = std::move(sp);
    }
    if (!lp.empty() && (!s.status.ok() || polylineLength(lp) < polylineLength(s.path))) {
      path = std::move(lp);
    } else if (s.status.ok()) {
      path = std::move(s.path);
    } else {
      return finish(s.status);
    }
  }

  if ((goal - start).norm() < 1e-3) {
    r.waypoints = {start, goal};
    ReferenceState st;
    st.position = goal;
    st.yaw_rad = goal_pose.yaw_rad();
    r.trajectory.samples = {st};
    r.length_m = 0.0;
    return finish(Status::success());
  }
  SmoothResult sm = smoothTrajectory(*checker_, std::move(path), start_pose.yaw_rad(),
                                     goal_pose.yaw_rad(), config_.smooth, deadline);
  if (!sm.ok) {
    r.waypoints = std::move(sm.waypoints);
    return finish(Status(deadline.expired() ? StatusCode::Timeout : StatusCode::NoSolution,
                         "trajectory: " + sm.reason));
  }
  r.waypoints = std::move(sm.waypoints);
  r.trajectory = std::move(sm.trajectory);
  r.length_m = trajectoryLength(r.trajectory);
  return finish(Status::success());
}

}  // namespace aerondt::ompl_planner
