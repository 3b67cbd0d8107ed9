// Detach (paper state 6): the paper's yaw while moving back and sideways,
// flown as a swing of the body about the held probe tip (flyDetach): unload
// into a gentle pull (tip target pull_m off the surface), turn by yaw_deg
// (limited so the cage keeps cage_clearance_m off a flat surface) about the
// tip, which pries the yaw-rigid magnetic hood off its edge; if it still
// holds, pull back_m along the probe axis (plus side_m along the surface).
// The release shows as the probe moving release_distance_m from where it sat
// with no force left, or as a strong pull collapsing to half its maximum. At
// the release the return to the standoff is re-planned from the ACTUAL
// position (minus the admittance offset, so p_r starts on the vehicle), the
// force estimate is forgotten (the force that held the probe is gone) and
// the admittance is switched off (the probe is free). Success when released
// and back at the standoff; "stuck" if that does not happen within
// timeout_s (the vehicle then keeps pulling gently at the standoff
// reference, never pushing).
#include "step_base.hpp"
#include "steps.hpp"

#include "aerondt/mission/builtin_steps.hpp"
#include "aerondt/trajectory/min_snap.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::mission::detail {

namespace {

/// Released once the pull falls below this share of its maximum: the hold
/// gives way at once (the observer's 31 rad/s low-pass halves a step in ~25 ms).
constexpr double kReleaseShare = 0.5;

class Detach final : public StepBase {
 public:
  explicit Detach(const ParamSet& p) : StepBase("Detach", p, false) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    if (!target()) return "no_target: Detach needs a current target";
    released_ = false;
    held_ = false;
    // Where the probe sat, by odometry: the release is judged by how far it
    // has moved from there (the odometry may be centimetres off the target
    // plane after a long flight).
    dist0_ = tipDistance(*target(), tipFromPose(ctx.telemetry().pose, ctx.vehicle()));
    // ... or from where it touched, if that is farther out: the press
    // compressed the mount (its whole 3 cm stroke at 4 N on a mount half as
    // stiff as the nominal), and unloading lets it extend while the hood
    // still holds the tip, which moves the odometry tip (the uncompressed
    // one) out by as much with no force left.
    if (auto cp = blackboardValue<Eigen::Vector3d>(ctx, bb::kContactPoint)) {
      dist0_ = std::max(dist0_, tipDistance(*target(), *cp));
    }
    max_pull_n_ = 0.0;
    yaw0_ = ctx.controller().state().nominal.yaw_rad;
    DetachShape shape;
    shape.yaw_deg = params().real("yaw_deg");
    shape.back_m = params().real("back_m");
    shape.cage_clearance_m = params().real("cage_clearance_m");
    shape.pull_m = params().real("pull_m");
    shape.max_yaw_rate_radps = deg2rad(params().real("yaw_rate_dps"));
    shape.side_m = params().real("side_m");
    shape.standoff_m = standoff_m_;
    shape.to_standoff = false;
    returning_ = false;
    return flyDetach(ctx, *target(), shape,
                     {params().real("max_vel_mps"), params().real("max_acc_mps2")});
  }

  StepResult onTick(MissionContext& ctx) override {
    const Target& t = *target();
    const Eigen::Vector3d tip = tipFromPose(ctx.telemetry().pose, ctx.vehicle());
    const double dist = tipDistance(t, tip);
    const double f = ctx.controller().state().force_estimate_world.norm();
    // Pull felt so far: the force along the normal goes negative while the
    // magnet holds the probe.
    const double pull = -forceAlongNormal(ctx, t);
    max_pull_n_ = std::max(max_pull_n_, pull);
    // Held: the probe stays on the surface while the nominal tip is well off
    // it (a free probe follows the nominal).
    const double nominal_dist = tipDistance(t, nominalTip(ctx));
    const double moved = dist - dist0_;
    if (nominal_dist - dist > 0.5 * params().real("pull_m") && moved < params().real("release_distance_m")) {
      held_ = true;
    }
    const bool collapsed = max_pull_n_ > params().real("min_hold_pull_n") &&
                           pull < kReleaseShare * max_pull_n_;
    if (!released_ && (collapsed || (moved > params().real("release_distance_m") &&
                                     f < params().real("release_n")))) {
      released_ = true;
      ctx.event("released", "probe free, " + std::to_string(moved) + " m off where it sat, after a pull of " +
                                std::to_string(max_pull_n_) + " N" +
                                (held_ ? "" : " (no magnetic hold: non-ferromagnetic surface?)"));
      if (params().flag("replan_at_release")) {
        if (auto err = recover(ctx, t)) return fail(ctx, *err);
        returning_ = true;
        return StepResult::running();
      }
    }
    // Twist done and the probe free: back to the standoff at the Table I limits.
    if (released_ && !returning_ && ctx.controller().state().trajectory_finished) {
      returning_ = true;
      const Pose goal = standoffPose(t, standoff_m_, ctx.vehicle(), ctx.controller().state().nominal.yaw_rad);
      if (auto err = flyTo(ctx, goal.position, facingYaw(t.normal, goal.yaw_rad()), MoveLimits{})) {
        return fail(ctx, *err);
      }
      return StepResult::running();
    }
    if (released_ && returning_ && dist > standoff_m_ - 0.05 && arrived(ctx, 0.1, 0.1)) {
      ctx.controller().enableAdmittance(false);
      return StepResult::success();
    }
    return StepResult::running();
  }

  /// Return to the standoff, re-planned from the actual state (see the top).
  std::optional<std::string> recover(MissionContext& ctx, const Target& t) {
    const ControllerState& s = ctx.controller().state();
    const Telemetry& tel = ctx.telemetry();
    // Start the nominal where the vehicle is, minus the admittance offset, so
    // p_r = p at the release. It starts at rest: the release throws the
    // vehicle up and sideways (the hood slid on the wall while the pull
    // exceeded its clamp) towards the rods around the duct face; a reference
    // that followed that velocity would carry it into them, one at rest
    // brakes it at once (measured: no cage contact on three seeds, while
    // following the velocity touched rod_left and rod_top).
    const Eigen::Vector3d off = s.reference.position - s.nominal.position;
    // The force that held the probe is gone: without this the force
    // feedback would keep pulling for the estimate's 1/L decay.
    ctx.controller().forgetForceEstimate();
    trajectory::Waypoint a;
    a.position = tel.pose.position - off;
    a.yaw_rad = s.nominal.yaw_rad + std::remainder(tel.pose.yaw_rad() - s.nominal.yaw_rad, 2.0 * M_PI);
    const Pose goal = standoffPose(t, standoff_m_, ctx.vehicle(), yaw0_);
    trajectory::Waypoint b;
    b.position = goal.position;
    b.yaw_rad = a.yaw_rad + std::remainder(goal.yaw_rad() - a.yaw_rad, 2.0 * M_PI);
    trajectory::MinSnapOptions opt;
    opt.max_vel_mps = 0.5;  // Table I
    opt.max_acc_mps2 = std::max(0.25, params().real("recover_acc_mps2"));
    opt.max_yaw_rate_radps = deg2rad(params().real("yaw_rate_dps"));
    const trajectory::MinSnapResult r = trajectory::generateMinSnap({a, b}, opt);
    if (r.ok() && !r.trajectory.empty()) {
      // The probe is free: no contact to be compliant with. Without this the
      // observer's transient after the throw (a few N while the vehicle
      // tilts hard) would keep moving p_r. The controller hands the offset
      // over smoothly (it decays with admittance_release_tau_s), so p_r
      // still starts on the vehicle.
      if (params().flag("admittance_off_at_release")) ctx.controller().enableAdmittance(false);
      ctx.controller().setTrajectory(r.trajectory, ctx.now_s());
      return std::nullopt;
    }
    ctx.event("warning", "Detach: re-planning from the actual state failed (" + r.status.reason() +
                             "), returning from the nominal");
    return flyTo(ctx, goal.position, goal.yaw_rad(), MoveLimits{});
  }

  /// Halted (a fault, a stop): the twist is the way off the surface, so it
  /// is not cut short. Holding where it was left the vehicle at the wall
  /// with the probe on it (an oscillation fault 1.3 s into the unload: the
  /// hood attached again in the hold and the landing in place dragged it
  /// down the wall into the duct's edge, the cage at 18 N; campaign seed
  /// 3117). The twist flies on, watched by the runtime's safe stop (straight
  /// out once the probe is free, the release ladder if it stays held); a
  /// return to the standoff already under way flies on as well.
  void halt(MissionContext& ctx) override {
    const bool near =
        target() && tipDistance(*target(), tipFromPose(ctx.telemetry().pose, ctx.vehicle())) <
                        ReleaseWatch::kArm_m;
    if (returning_ || (near && !ctx.controller().state().trajectory_finished)) return;
    StepBase::halt(ctx);
  }

  [[nodiscard]] std::string timeoutReason() const override {
    return released_ ? "stuck: released but not back at the standoff in time"
                     : "stuck: the probe did not release";
  }

  bool released_ = false;
  bool held_ = false;  // the probe stayed put while the nominal pulled away
  double dist0_ = 0.0;  // odometry tip distance from the target plane at the start
  bool returning_ = false;
  double max_pull_n_ = 0.0;
  double yaw0_ = 0.0;
};

}  // namespace

std::vector<ParamDecl> detachParams() {
  return {
      ParamDecl::real("yaw_deg", 60.0, "deg", "yaw twist while pulling away (paper: 60 deg)", -180.0, 180.0),
      ParamDecl::real("cage_clearance_m", 0.03, "m", "the twist (a swing of the body about the held probe tip) stops where the cage would come closer than this to a flat surface", 0.0, 1.0),
      ParamDecl::real("pull_m", 0.05, "m", "the probe tip target is this far off the surface from the start (a gentle pull; a pried-off hood lifts clear)", 0.0, 1.0),
      ParamDecl::real("yaw_rate_dps", 15.0, "deg/s", "yaw rate limit of the twist", 1.0, 90.0),
      ParamDecl::real("back_m", 0.25, "m", "if the hood still holds after the twist: the probe tip target moves this far back along the probe axis", 0.0, 2.0),
      ParamDecl::real("side_m", 0.0, "m", "... and this far along the surface, in the sense of the yaw (peels the hood)", -2.0, 2.0),
      ParamDecl::real("standoff_m", 0.5, "m", "final distance of the probe tip from the surface", 0.1, 5.0),
      ParamDecl::real("max_vel_mps", 0.1, "m/s", "trajectory speed limit (slow: the pull builds up gently)", 0.02, 3.0),
      ParamDecl::real("max_acc_mps2", 0.25, "m/s^2", "trajectory acceleration limit (Table I)", 0.05, 5.0),
      ParamDecl::real("release_n", 1.0, "N", "released when the force estimate norm is below this", 0.05, 20.0),
      ParamDecl::real("release_distance_m", 0.03, "m", "... and the probe tip this far from where it sat (odometry; from where it touched, if that is farther out, for the mount's compression). Larger is fewer false releases where odometry drifts, later ones where the twist swings on after the hood let go (the paper's duct, rods beside it: 0.045 and 0.06 each put the cage on a rod in 1 of 200 envelope runs; procedures/inspect_plant.xml flies 0.06: see there)", 0.0, 1.0),
      ParamDecl::real("min_hold_pull_n", 4.0, "N", "a pull above this is a magnetic hold, released once it falls below half its maximum (well above the twist's gentle pull and the wall turbulence; below it the release shows as distance)", 0.1, 20.0),
      ParamDecl::flag("replan_at_release", true, "re-plan the return from the actual state at the release (false: finish the twist first)"),
      ParamDecl::flag("admittance_off_at_release", true, "switch the admittance off at the release (the probe is free)"),
      ParamDecl::real("recover_acc_mps2", 0.25, "m/s^2", "acceleration limit of that re-planned return (at least Table I's 0.25)", 0.25, 5.0),
      ParamDecl::real("timeout_s", 40.0, "s", "fails with stuck after this", 1.0, 600.0),
  };
}

std::unique_ptr<MissionStep> makeDetach(const ParamSet& p) { return std::make_unique<Detach>(p); }

}  // namespace aerondt::mission::detail
