#include "release_ladder.hpp"

#include "response_table.hpp"

#include "../maneuvers.hpp"

#include "aerondt/interfaces/interaction_controller.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace aerondt::mission::supervisor {

using detail::holdAtOdometry;
using detail::waitFor;

namespace {

/// Seated: the body straight out from where the tip is held, facing the
/// surface, the probe at rest (no pull, no twist): the pose the contact was
/// pressed from, not wherever a try left the body. Holding there had kept
/// the cage on the rod a twist swung it against (a hood that never releases:
/// 20 N on rod_right beside the duct for the rest of the flight). A hood slid
/// off the target is led back toward it, up to kSlidM a seat: where the
/// vehicle pressed from is clear, beyond it may not be.
void seatAtHeldTip(MissionContext& ctx, const Target& target, const std::function<void()>& advance,
                   const std::function<bool()>& give_up) {
  const VehicleInfo& v = ctx.vehicle();
  const Eigen::Vector3d n = target.normal.normalized();
  const Eigen::Vector3d side = detail::sideDirection(n);
  Eigen::Vector3d tip = detail::tipFromPose(ctx.telemetry().pose, v);
  tip += std::clamp(side.dot(target.position - tip), -kSlidM, kSlidM) * side;
  const double yaw = detail::facingYaw(n, ctx.telemetry().pose.yaw_rad());
  if (detail::flyTo(ctx, detail::bodyForTip(tip, yaw, v), yaw, {})) {
    holdAtOdometry(ctx);
    return;
  }
  const double t0 = ctx.now_s();
  while (ctx.now_s() - t0 < kSeatS && !give_up() && !detail::arrived(ctx, 0.05, 0.1)) advance();
}

}  // namespace

ReleaseOutcome releaseProbe(MissionContext& ctx, const Target& target,
                            const std::function<void()>& advance,
                            const std::function<bool()>& give_up) {
  ReleaseOutcome out;
  // The twist swings the body about the held tip, towards the surface: no
  // keep-out plane in front of it (MoveForward's, for a probe that slips).
  (void)ctx.controller().setKeepOut(std::nullopt);
  const Eigen::Vector3d n = target.normal.normalized();
  const VehicleInfo& v = ctx.vehicle();
  const Eigen::Vector3d held_tip = detail::tipFromPose(ctx.telemetry().pose, v);
  const auto off = [&] { return n.dot(detail::tipFromPose(ctx.telemetry().pose, v) - held_tip); };
  const auto pull = [&] { return -n.dot(ctx.controller().state().force_estimate_world); };
  ctx.controller().enableAdmittance(true);  // compliant while it pries
  // No force feedback while the hood holds: Eq. 5 cancels an estimated pull
  // with as much thrust away from the surface, which sustains itself on a
  // held probe (paper campaign seed 177: 11 N on the hood, pitched 25 deg
  // back, through every try) and drove each twist past kPullLimitN within
  // 0.5 s, before it had turned far enough to pry the hood off.
  ctx.controller().suspendForceFeedback(true);
  struct Resume {
    MissionContext& c;
    ~Resume() { c.controller().suspendForceFeedback(false); }
  } resume{ctx};
  const Eigen::Vector3d side = detail::sideDirection(n);
  const auto seat = [&] { seatAtHeldTip(ctx, target, advance, give_up); };
  double sense = 1.0;
  for (int k = 1; k <= kReleaseTries && !give_up(); ++k) {
    out.tries = k;
    holdAtOdometry(ctx);  // relieve the pull first
    waitFor(ctx, 0.5, advance, give_up);
    seat();
    // The surface where the tip is held (the believed target may be off).
    Target t = target;
    t.position = detail::tipFromPose(ctx.telemetry().pose, v);
    // The sense of the twist: alternating, but toward the target once the
    // hood has slid off it (a twist drags the held hood the way it swings the
    // body, and beyond the target lies what the approach did not clear: the
    // Detach's own twist had slid it 0.15 m toward the rod beside the duct,
    // and the next twist the same way put the cage on the rod).
    const double slid = side.dot(target.position - t.position);
    if (std::abs(slid) > kSlidM) {
      sense = slid > 0.0 ? -1.0 : 1.0;  // +yaw swings the body to the right of the surface
    } else if (k > 1) {
      sense = -sense;
    }
    detail::DetachShape shape;
    shape.yaw_deg = sense * 60.0;
    shape.pull_m = 0.03;
    shape.standoff_m = 0.5;
    if (auto err = detail::flyDetach(ctx, t, shape, {})) {
      out.reason = "release: " + *err;
      break;
    }
    const double t0 = ctx.now_s();
    double pull_since = -1.0;
    bool relieved = false;
    while (ctx.now_s() - t0 < kReleaseTryS && !give_up()) {
      advance();
      if (off() > kFreedM) {
        // Free: from rest where it is, straight out to the standoff, not the
        // rest of the swing about a tip nothing holds any more (it carried
        // the cage into the wall 7 s after the release: campaign seed 3008).
        ctx.controller().forgetForceEstimate();
        ctx.controller().enableAdmittance(false);
        holdAtOdometry(ctx);
        if (auto err = detail::flyBackoff(ctx, t, shape.standoff_m, false)) {
          ctx.event("warning", "release: back-off after the release: " + *err);
        }
        while (ctx.now_s() - t0 < kReleaseTryS && !give_up() && !detail::arrived(ctx, 0.1, 0.25))
          advance();
        ctx.controller().forgetForceEstimate();
        out.freed = true;
        out.reason = fmt::format("probe released on try {} (twist {:+.0f} deg)", k, shape.yaw_deg);
        return out;
      }
      if (pull() > kPullLimitN) {
        if (pull_since < 0.0) pull_since = ctx.now_s();
        if (ctx.now_s() - pull_since > kPullLimitS) {
          relieved = true;
          break;
        }
      } else {
        pull_since = -1.0;
      }
      if (detail::arrived(ctx, 0.1, 0.25)) break;
    }
    out.reason = relieved ? fmt::format("try {}: pull above {:.0f} N for {:.1f} s, relieved", k,
                                        kPullLimitN, kPullLimitS)
                          : fmt::format("try {}: the twist did not release the probe", k);
    ctx.event("warning", "release " + out.reason);
  }
  holdAtOdometry(ctx);
  seat();
  out.reason = fmt::format("probe not released after {} tries ({})", out.tries, out.reason);
  return out;
}

}  // namespace aerondt::mission::supervisor
