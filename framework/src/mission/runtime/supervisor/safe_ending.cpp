#include "safe_ending.hpp"

#include "../maneuvers.hpp"

#include "aerondt/core/deadline.hpp"
#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/interfaces/platform.hpp"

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
                        const std::function<bool()>& give_up, bool* disarmed) {
  ctx.event("state", "Land");
  ctx.controller().enableAdmittance(false);
  const Pose& p = ctx.telemetry().pose;
  Eigen::Vector3d goal = p.position;
  // Aim 10 cm below the cage resting on the ground, so the descent surely
  // ends on it (or on whatever is below) and the stop below is seen.
  goal.z() = ctx.vehicle().cage_radius_m - kBelowFloorM;
  holdAtOdometry(ctx);
  if (auto err = detail::flyTo(ctx, goal, p.yaw_rad(), {kDescentMps, 0.25})) {
    return "land in place failed: " + *err;
  }
  const double t0 = ctx.now_s();
  double still_since = -1.0;
  while (ctx.now_s() - t0 < kLandS && !give_up()) {
    advance();
    // Touched down (on the ground, a pipe, a floor higher than z = 0): the
    // reference goes on down, the vehicle does not. Decided within
    // kTouchdownS, as an autopilot's land detector does: a caged vehicle
    // thrusting on the ground with friction at its lowest point tips over.
    const bool below = ctx.controller().state().nominal.position.z() <
                       ctx.telemetry().pose.position.z() - kTouchdownGapM;
    // Tipping while held up by what is below: on the ground already.
    const Eigen::Vector3d up = ctx.telemetry().pose.orientation * Eigen::Vector3d::UnitZ();
    if (below && up.z() < std::cos(kTippingRad)) break;
    if (below && std::abs(ctx.telemetry().twist.linear_world.z()) < kTouchdownMps) {
      if (still_since < 0.0) still_since = ctx.now_s();
      if (ctx.now_s() - still_since > kTouchdownS) break;
    } else {
      still_since = -1.0;
    }
  }
  holdAtOdometry(ctx);  // do not keep pushing into what it landed on
  std::string landed = fmt::format("landed in place at z = {:.2f} m", ctx.telemetry().pose.position.z());
  // Motors off, as an autopilot's land detector does: thrusting on the
  // ground tips a caged vehicle over.
  if (const Status s = ctx.platform().setArmed(false); s.ok()) {
    landed += ", disarmed";
    if (disarmed) *disarmed = true;
    const double t1 = ctx.now_s();
    while (ctx.now_s() - t1 < kDisarmedWatchS) advance();  // the motors spin down
  }
  return landed;
}

std::string flySafeEnding(MissionContext& ctx, Rung rung, const Pose& home,
                          const std::function<void()>& advance,
                          const std::function<bool()>& give_up, bool* disarmed) {
  if (rung == Rung::Land) return landInPlace(ctx, advance, give_up, disarmed);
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
      const std::string landed = landInPlace(ctx, advance, give_up, disarmed);
      return "returned home on a planned path; " + landed;
    }
    why = "planner: " + r.status.toString();
  }
  // No planned path: never a straight line through the plant.
  ctx.event("warning", "no planned path home (" + why + "): holding, then landing in place");
  ctx.event("state", "Hover");
  waitFor(ctx, kHoldBeforeLandS, advance, give_up);
  return "no planned path home (" + why + "); " + landInPlace(ctx, advance, give_up, disarmed);
}

}  // namespace aerondt::mission::supervisor
