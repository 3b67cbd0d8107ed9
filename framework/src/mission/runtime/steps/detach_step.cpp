// Detach (paper state 6): the paper found the Elios-3's magnetic hood lets go
// most easily under a yaw twist while the vehicle moves back (and sideways).
// Flown in three phases so the release is gentle and the vehicle is not
// thrown:
//  1. Twist: unload the push (probe target at the surface), then yaw by up
//     to yaw_deg ABOUT THE PROBE TIP (the body swings on a circle around the
//     clamped tip), so the hood twists without dragging the tip against its
//     friction (rotating about the centre of mass would, and the yaw stalls).
//     The twist is capped where the cage would come within cage_margin_m of
//     the surface (tip held at the wall: body distance = tip_x cos(twist)).
//  2. Pull: straight back along the normal at pull_speed_mps; the pull
//     through the admittance builds up slowly until the twisted hood lets go.
//  3. Recover: at the release (the pull estimate collapses or the probe tip
//     leaves the wall in the odometry) the return to the standoff is
//     re-planned from the ACTUAL state (position and velocity minus the
//     admittance offset, so the compliant reference starts on the vehicle),
//     with recover_acc_mps2, instead of chasing a reference the vehicle left.
// Success when released and back at the standoff; "stuck" if that does not
// happen within timeout_s (the vehicle keeps pulling gently, never pushing).
#include "step_base.hpp"
#include "steps.hpp"

#include "aerondt/trajectory/min_snap.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace aerondt::mission::detail {

namespace {

class Detach final : public StepBase {
 public:
  explicit Detach(const ParamSet& p) : StepBase("Detach", p, false) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    if (!target()) return "no_target: Detach needs a current target";
    released_ = false;
    returning_ = false;
    max_pull_n_ = 0.0;
    phase_ = Phase::Twist;
    const Target& t = *target();
    const VehicleInfo& v = ctx.vehicle();
    const Eigen::Vector3d n = t.normal.normalized();
    const Eigen::Vector3d tip_odom = tipFromPose(ctx.telemetry().pose, v);
    tip_dist0_ = tipDistance(t, tip_odom);
    tip_s_ = tip_odom - tip_dist0_ * n;
    yaw0_ = ctx.controller().state().nominal.yaw_rad;
    // Twist cap: cage (sphere on the CoM) cage_margin_m off the surface.
    const double lever = std::max(1e-3, v.probe_tip_body.x());
    const double c = std::clamp((v.cage_radius_m + params().real("cage_margin_m")) / lever, -1.0, 1.0);
    const double cap_deg = std::acos(c) * 180.0 / M_PI;
    const double want = params().real("yaw_deg");
    twist_deg_ = std::copysign(std::min(std::abs(want), cap_deg), want);
    ctx.event("detach", "twist " + std::to_string(twist_deg_) + " deg about the probe tip (asked " +
                            std::to_string(want) + ", cage cap " + std::to_string(cap_deg) + ")");
    // Unload, then swing about the tip in steps of <= 10 deg.
    std::vector<trajectory::Waypoint> wps;
    trajectory::Waypoint a;
    a.position = ctx.controller().state().nominal.position;
    a.yaw_rad = yaw0_;
    wps.push_back(a);
    const Eigen::Vector3d tip_goal = tip_s_ + params().real("unload_m") * n;
    wps.push_back({bodyForTip(tip_goal, yaw0_, v), yaw0_, std::nullopt});
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(twist_deg_) / 10.0)));
    for (int i = 1; i <= steps; ++i) {
      const double yaw = yaw0_ + deg2rad(twist_deg_) * i / steps;
      wps.push_back({bodyForTip(tip_goal, yaw, v), yaw, std::nullopt});
    }
    trajectory::MinSnapOptions opt;
    opt.max_vel_mps = params().real("max_vel_mps");
    opt.max_acc_mps2 = params().real("max_acc_mps2");
    opt.max_yaw_rate_radps = deg2rad(params().real("yaw_rate_dps"));
    const trajectory::MinSnapResult r = trajectory::generateMinSnap(wps, opt);
    if (!r.ok || r.trajectory.empty()) return "trajectory_failed: " + r.reason;
    ctx.controller().setTrajectory(r.trajectory, ctx.now_s());
    return std::nullopt;
  }

  StepResult onTick(MissionContext& ctx) override {
    const Target& t = *target();
    const VehicleInfo& v = ctx.vehicle();
    const Eigen::Vector3d n = t.normal.normalized();
    const Eigen::Vector3d tip = tipFromPose(ctx.telemetry().pose, v);
    const double dist = tipDistance(t, tip);
    const double f = ctx.controller().state().force_estimate_world.norm();
    const double pull = -forceAlongNormal(ctx, t);
    max_pull_n_ = std::max(max_pull_n_, pull);
    const bool finished = ctx.controller().state().trajectory_finished;
    if (phase_ == Phase::Twist && finished) {
      phase_ = Phase::Pull;
      const double yaw = yaw0_ + deg2rad(twist_deg_);
      const Eigen::Vector3d goal = bodyForTip(tip_s_ + params().real("back_m") * n, yaw, v);
      if (auto err = flyTo(ctx, goal, yaw, {params().real("pull_speed_mps"), params().real("max_acc_mps2")})) {
        return fail(ctx, *err);
      }
      return StepResult::running();
    }
    if (!released_) {
      // A hold was felt and has collapsed, or the tip left the wall.
      const double min_pull = params().real("min_hold_pull_n");
      const bool collapsed = max_pull_n_ > min_pull && pull < params().real("release_fraction") * max_pull_n_;
      const bool left = dist - tip_dist0_ > params().real("release_distance_m");
      const bool free_no_hold = max_pull_n_ <= min_pull && left && f < params().real("release_n");
      if ((collapsed && phase_ == Phase::Pull) || (left && max_pull_n_ > min_pull) || free_no_hold) {
        released_ = true;
        ctx.event("released", "probe free " + std::to_string(dist) + " m from the surface after a pull of " +
                                  std::to_string(max_pull_n_) + " N" +
                                  (max_pull_n_ <= min_pull ? " (no magnetic hold: non-ferromagnetic surface?)" : ""));
        if (auto err = recover(ctx, t)) return fail(ctx, *err);
        returning_ = true;
        return StepResult::running();
      }
      if (phase_ == Phase::Pull && finished && f < params().real("release_n") && left) {
        released_ = true;  // pulled out without a noticeable hold
      }
    }
    if (released_ && !returning_) {
      if (auto err = recover(ctx, t)) return fail(ctx, *err);
      returning_ = true;
      return StepResult::running();
    }
    if (released_ && returning_ && dist > standoff_m_ - 0.05 && arrived(ctx, 0.1, 0.1)) {
      ctx.controller().enableAdmittance(false);
      return StepResult::success();
    }
    return StepResult::running();
  }

  /// Return to the standoff, re-planned from the actual state.
  std::optional<std::string> recover(MissionContext& ctx, const Target& t) {
    const ControllerState& s = ctx.controller().state();
    const Telemetry& tel = ctx.telemetry();
    const Eigen::Vector3d off = s.reference.position - s.nominal.position;
    const Eigen::Vector3d off_v = s.reference.velocity - s.nominal.velocity;
    trajectory::Waypoint a;
    a.position = tel.pose.position - off;
    a.yaw_rad = s.nominal.yaw_rad;
    const Eigen::Vector3d v0 = tel.twist.linear_world - off_v;
    if (v0.allFinite() && v0.norm() > 1e-3) a.velocity = v0;
    const Pose goal = standoffPose(t, standoff_m_, ctx.vehicle(), yaw0_);
    trajectory::Waypoint b;
    b.position = goal.position;
    b.yaw_rad = a.yaw_rad + std::remainder(goal.yaw_rad() - a.yaw_rad, 2.0 * M_PI);
    trajectory::MinSnapOptions opt;
    opt.max_vel_mps = std::max(0.5, v0.norm() * 1.2);
    opt.max_acc_mps2 = params().real("recover_acc_mps2");
    const trajectory::MinSnapResult r = trajectory::generateMinSnap({a, b}, opt);
    if (r.ok && !r.trajectory.empty()) {
      ctx.controller().setTrajectory(r.trajectory, ctx.now_s());
      return std::nullopt;
    }
    return flyTo(ctx, goal.position, goal.yaw_rad(), MoveLimits{});
  }

  [[nodiscard]] std::string timeoutReason() const override {
    return released_ ? "stuck: released but not back at the standoff in time"
                     : "stuck: the probe did not release";
  }

  enum class Phase { Twist, Pull };
  Phase phase_ = Phase::Twist;
  bool released_ = false;
  bool returning_ = false;
  double max_pull_n_ = 0.0;
  double tip_dist0_ = 0.0;
  double yaw0_ = 0.0;
  double twist_deg_ = 0.0;
  Eigen::Vector3d tip_s_ = Eigen::Vector3d::Zero();
};

}  // namespace

std::vector<ParamDecl> detachParams() {
  return {
      ParamDecl::real("yaw_deg", 60.0, "deg", "yaw twist about the probe tip before pulling (paper: 60 deg; capped by the cage)", -180.0, 180.0),
      ParamDecl::real("cage_margin_m", 0.02, "m", "the twist stops where the cage comes this close to the surface", 0.0, 0.5),
      ParamDecl::real("unload_m", 0.0, "m", "probe tip target off the surface during the twist (0: at the surface, no push)", -0.05, 0.2),
      ParamDecl::real("yaw_rate_dps", 15.0, "deg/s", "yaw rate limit of the twist", 1.0, 90.0),
      ParamDecl::real("back_m", 0.25, "m", "probe tip target off the surface at the end of the pull", 0.0, 2.0),
      ParamDecl::real("side_m", 0.0, "m", "unused (kept for missions written for the earlier twist-and-slide shape)", -2.0, 2.0),
      ParamDecl::real("pull_speed_mps", 0.05, "m/s", "speed of the pull (slow: the pull builds up gently through the admittance)", 0.005, 0.5),
      ParamDecl::real("standoff_m", 0.5, "m", "final distance of the probe tip from the surface", 0.1, 5.0),
      ParamDecl::real("max_vel_mps", 0.1, "m/s", "speed limit of the twist", 0.02, 3.0),
      ParamDecl::real("max_acc_mps2", 0.25, "m/s^2", "acceleration limit of the twist and the pull (Table I)", 0.05, 5.0),
      ParamDecl::real("recover_acc_mps2", 1.0, "m/s^2", "acceleration limit of the return re-planned at the release", 0.1, 5.0),
      ParamDecl::real("min_hold_pull_n", 1.5, "N", "a pull above this is a magnetic hold", 0.1, 20.0),
      ParamDecl::real("release_fraction", 0.5, "", "released when the pull falls below this share of its maximum", 0.05, 0.95),
      ParamDecl::real("release_n", 1.0, "N", "without a hold: released when the force estimate norm is below this", 0.05, 20.0),
      ParamDecl::real("release_distance_m", 0.015, "m", "... or the probe tip moved this far off the wall", 0.0, 1.0),
      ParamDecl::real("timeout_s", 40.0, "s", "fails with stuck after this", 1.0, 600.0),
  };
}

std::unique_ptr<MissionStep> makeDetach(const ParamSet& p) { return std::make_unique<Detach>(p); }

}  // namespace aerondt::mission::detail
