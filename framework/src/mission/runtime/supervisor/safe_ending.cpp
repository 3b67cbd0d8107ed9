#include "safe_ending.hpp"

#include "../maneuvers.hpp"

#include "aerondt/core/deadline.hpp"
#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/interfaces/platform.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aerondt::mission::supervisor {

using detail::holdAtOdometry;
using detail::waitFor;

std::string landInPlace(MissionContext& ctx, const std::function<void()>& advance,
                        const std::function<bool()>& give_up, bool* disarmed) {
  ctx.event("state", "Land");
  ctx.controller().enableAdmittance(false);
  const Pose& p = ctx.telemetry().pose;
  Eigen::Vector3d goal = p.position;
  // Aim kBelowFloorM below the cage resting on the ground, so the descent
  // surely ends on it (or on whatever is below) and the reference passes it
  // at the descent speed, not slowing to its goal: at 0.15 m below, with the
  // odometry 6 cm low, the reference crept the last 8 cm in 2.5 s while the
  // vehicle sat on the floor, thrusting and sliding, until it tipped over
  // (plant campaign seed 219).
  goal.z() = ctx.vehicle().cage_radius_m - kBelowFloorM;
  const double yaw = p.yaw_rad();
  holdAtOdometry(ctx);
  // Down to kFlareM above the cage resting on a floor at z = 0 at
  // kDescentMps, the rest at kTouchdownDescentMps: a slow vehicle lagging
  // a 0.3 m/s descent met the floor at 0.32 m/s, 60.7 N (paper campaign
  // seed 1119). Whatever stands higher is still met at kDescentMps.
  Eigen::Vector3d flare = goal;
  flare.z() = ctx.vehicle().cage_radius_m + kFlareM;
  bool flaring = p.position.z() > flare.z() + 0.02;
  if (auto err = detail::flyTo(ctx, flaring ? flare : goal, yaw,
                               {flaring ? kDescentMps : kTouchdownDescentMps, 0.25})) {
    return "land in place failed: " + *err;
  }
  const double t0 = ctx.now_s();
  // Touched down (on the ground, a pipe, a floor higher than z = 0): the
  // reference went on down by kTouchdownGapM since the vehicle stopped
  // descending, and the vehicle stayed where it stopped. An offset between
  // the vehicle and its reference (a mass error, an oscillation) is no
  // touchdown: only the reference moving past a vehicle that does not follow.
  // Decided within ~0.3 s, as an autopilot's land detector does: a caged
  // vehicle thrusting on the ground with friction at its lowest point tips
  // over.
  struct Stop {
    bool on = false;     ///< the vehicle has stopped descending
    double z = 0.0;      ///< where it stopped
    double ref_z = 0.0;  ///< where its reference was then
  } stop;
  double offset_since = -1.0;  ///< not descending, kTouchdownGapM above the reference, since
  // The odometry low-passed over kTouchdownFilterS: its noise (1 cm per
  // sample on a noisy vehicle of the envelope) otherwise reset the stop
  // over and over while the vehicle sat on the floor, thrusting, until it
  // tipped over.
  double z = ctx.telemetry().pose.position.z();
  double vz = ctx.telemetry().twist.linear_world.z();
  double t_prev = ctx.now_s();
  bool touched = false;
  while (ctx.now_s() - t0 < kLandS && !give_up()) {
    advance();
    if (flaring && ctx.controller().state().trajectory_finished) {
      flaring = false;
      if (auto err = detail::flyTo(ctx, goal, yaw, {kTouchdownDescentMps, 0.25})) {
        holdAtOdometry(ctx);
        return "land in place failed: " + *err;
      }
    }
    const double dt = std::max(0.0, ctx.now_s() - t_prev);
    t_prev = ctx.now_s();
    const double a = std::min(1.0, dt / kTouchdownFilterS);
    if (std::isfinite(ctx.telemetry().pose.position.z())) z += a * (ctx.telemetry().pose.position.z() - z);
    if (std::isfinite(ctx.telemetry().twist.linear_world.z())) vz += a * (ctx.telemetry().twist.linear_world.z() - vz);
    // The reference the vehicle is flown to (the nominal plus what the
    // controller adds): a slow vehicle after a contact runaway descended
    // 13-15 cm above the nominal, on its reference, and was taken as landed
    // at 0.3 m (plant campaign seed 419: 202 N on the floor).
    const double ref_z = ctx.controller().state().reference.position.z();
    if (std::abs(vz) >= kTouchdownMps || !(z - ref_z > kTouchdownGapM)) {
      offset_since = -1.0;
    } else if (offset_since < 0.0) {
      offset_since = ctx.now_s();
    }
    if (std::abs(vz) >= kTouchdownMps || (stop.on && std::abs(z - stop.z) > kTouchdownStillM)) {
      stop.on = false;
      continue;
    }
    if (!stop.on) stop = Stop{true, z, ref_z};
    // The reference went on down since the vehicle stopped, or it is that
    // far below a vehicle that has stopped: odometry noise on the floor
    // restarted the stop over and over, each time at a reference nearer its
    // goal, and the gap since the stop never grew to kTouchdownGapM while
    // the vehicle sat on the floor 2.5 s thrusting less and less, until its
    // cage struck it at 62 N (plant campaign seed 105).
    // The latter only once it has held for kTouchdownHoldS: a slow vehicle
    // lagging its descent by more than the gap that paused for a moment was
    // taken as landed and disarmed at 0.5 m (plant campaign seed 208: 364 N
    // on the floor). Longer is no safer: at 0.6 s a vehicle sliding on the
    // floor, still thrusting, tipped over (seed 219).
    if (stop.ref_z - ref_z > kTouchdownGapM ||
        (offset_since >= 0.0 && ctx.now_s() - offset_since >= kTouchdownHoldS)) {
      touched = true;
      break;
    }
  }
  holdAtOdometry(ctx);  // do not keep pushing into what it landed on
  if (!touched) {
    // Never motors off in the air: a descent that found no ground in kLandS
    // (or was given up) holds where it is.
    return fmt::format("no touchdown within {:.0f} s: holding at z = {:.2f} m", ctx.now_s() - t0,
                       ctx.telemetry().pose.position.z());
  }
  std::string landed = fmt::format("landed in place at z = {:.2f} m", ctx.telemetry().pose.position.z());
  // Motors off, as an autopilot's land detector does: thrusting on the
  // ground tips a caged vehicle over.
  if (const Status s = ctx.platform().setArmed(false); s.ok()) {
    landed += ", disarmed";
    if (disarmed) *disarmed = true;
    waitFor(ctx, kDisarmedWatchS, advance, [] { return false; });  // the motors spin down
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
