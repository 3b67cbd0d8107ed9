#include "safe_ending.hpp"

#include "../maneuvers.hpp"

#include "aerondt/core/deadline.hpp"
#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/interfaces/interaction_controller.hpp"

#include <fmt/format.h>

#include <cmath>

namespace aerondt::mission::supervisor {

namespace {

void holdAtOdometry(MissionContext& ctx) {
  ReferenceState h;
  h.position = ctx.telemetry().pose.position;
  h.yaw_rad = ctx.telemetry().pose.yaw_rad();
  ctx.controller().hold(h);
}

void waitFor(MissionContext& ctx, double s, const std::function<void()>& advance,
             const std::function<bool()>& give_up) {
  const double t0 = ctx.now_s();
  while (ctx.now_s() - t0 < s && !give_up()) advance();
}

}  // namespace

std::string landInPlace(MissionContext& ctx, const std::function<void()>& advance,
                        const std::function<bool()>& give_up) {
  ctx.event("state", "Land");
  ctx.controller().enableAdmittance(false);
  const Pose& p = ctx.telemetry().pose;
  Eigen::Vector3d goal = p.position;
  goal.z() = ctx.vehicle().cage_radius_m;  // the cage bottom on the ground
  holdAtOdometry(ctx);
  if (auto err = detail::flyTo(ctx, goal, p.yaw_rad(), {kDescentMps, 0.25})) {
    return "land in place failed: " + *err;
  }
  const double t0 = ctx.now_s();
  double still_since = -1.0;
  while (ctx.now_s() - t0 < kLandS && !give_up()) {
    advance();
    if (detail::arrived(ctx, 0.05, 0.05)) break;
    // Stopped above the ground (on a pipe, a floor higher than z = 0).
    const bool below = ctx.controller().state().nominal.position.z() <
                       ctx.telemetry().pose.position.z() - 0.05;
    if (below && std::abs(ctx.telemetry().twist.linear_world.z()) < 0.02) {
      if (still_since < 0.0) still_since = ctx.now_s();
      if (ctx.now_s() - still_since > 1.0) break;
    } else {
      still_since = -1.0;
    }
  }
  holdAtOdometry(ctx);  // do not keep pushing into what it landed on
  return fmt::format("landed in place at z = {:.2f} m", ctx.telemetry().pose.position.z());
}

std::string flySafeEnding(MissionContext& ctx, Rung rung, const Pose& home,
                          const std::function<void()>& advance,
                          const std::function<bool()>& give_up) {
  if (rung == Rung::Land) return landInPlace(ctx, advance, give_up);
  ctx.controller().enableAdmittance(false);
  holdAtOdometry(ctx);
  if (rung != Rung::ReturnHome) {
    ctx.event("state", "Hover");
    waitFor(ctx, kHoldBeforeLandS, advance, give_up);
    return "holding where it is";
  }
  ApproachPlanner* planner = ctx.planner();
  std::string why = "no planner";
  if (planner != nullptr) {
    const PlanResult r = planner->plan(ctx.telemetry().pose, home, Deadline::in(5.0));
    if (r.ok() && !r.trajectory.empty()) {
      ctx.event("state", "ReturnHome");
      ctx.controller().setTrajectory(r.trajectory, ctx.now_s());
      const double t0 = ctx.now_s();
      while (ctx.now_s() - t0 < kReturnHomeS && !give_up() &&
             !(detail::arrived(ctx, 0.1, 0.1) &&
               (ctx.telemetry().pose.position - home.position).norm() < 0.15)) {
        advance();
      }
      if (give_up()) return "return home on the planned path cut short";
      const std::string landed = landInPlace(ctx, advance, give_up);
      return "returned home on a planned path; " + landed;
    }
    why = "planner: " + r.status.toString();
  }
  // No planned path: never a straight line through the plant.
  ctx.event("warning", "no planned path home (" + why + "): holding, then landing in place");
  ctx.event("state", "Hover");
  waitFor(ctx, kHoldBeforeLandS, advance, give_up);
  return "no planned path home (" + why + "); " + landInPlace(ctx, advance, give_up);
}

}  // namespace aerondt::mission::supervisor
