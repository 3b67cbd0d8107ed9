// Move Forward / Contact (paper state 4): a slow minimum-snap move along the
// inward normal to a goal depth beyond the surface of force_n (1/K_n + 1/k_m),
// K_n the admittance stiffness along the normal and k_m the probe mount's
// spring in series with it, so that the steady-state contact force is the
// desired one (paper, "System Evaluation": depth from the desired force and
// the virtual stiffness; with a compliant mount F/K alone settles at
// F k_m / (K + k_m), 1.79 N instead of 2 N on the Elios-3). Once at the goal
// in contact, a slow outer loop (ForceTrim, maneuvers.hpp) trims the depth
// so the estimated normal force converges to force_n despite friction and
// pitch; Measure keeps it running. Contact is detected
// when the estimated force along the normal exceeds threshold_n for
// debounce_s (and, with a range sensor along the probe, its nearest return
// is within range_confirm_m of the tip); the step succeeds once in contact
// the move has ended and the force had settle_s to settle, so Measure starts
// at the regulated force.
#include "../slip_watch.hpp"
#include "step_base.hpp"
#include "steps.hpp"

#include "aerondt/mission/builtin_steps.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aerondt::mission::detail {

namespace {

/// Travel allowed past the goal's depth before no_contact (m).
constexpr double kTravelMarginM = 0.05;
/// Oldest range frame that may refute a contact (30 Hz frames: two missed).
constexpr double kRangeMaxAgeS = 0.1;
/// What the keep-out plane leaves the probe to press: its mount's 3 cm
/// stroke and 1 cm more.
constexpr double kStrokeRoomM = 0.04;

class MoveForward final : public StepBase {
 public:
  explicit MoveForward(const ParamSet& p) : StepBase("MoveForward", p, true) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    const Target* t = target();
    if (!t) return "no_target: MoveForward needs a current target";
    above_since_.reset();
    finished_since_.reset();
    low_since_.reset();
    contact_ = false;
    surface_.start();
    refuted_ = false;
    rebased_ = false;
    const Eigen::Vector3d n = t->normal.normalized();
    const double k = ctx.controller().stiffnessAlong(n);
    // The force to regulate: force_n, or what PrepareContact chose for a
    // surface tilted beyond what the probe meets at force_n (kBbPressForce).
    ctx.blackboard()[kBbNominalForce] = params().real("force_n");
    force_ = blackboardReal(ctx, kBbPressForce).value_or(params().real("force_n"));
    const double force = force_;
    // Without a stiffness (a controller that cannot say) aim at the surface
    // plus rigid_depth_m: the probe mount's stroke takes it up.
    // The probe's compliant mount is in series with the admittance: a goal
    // F / K behind the surface settles at F k_m / (K + k_m) only, so the
    // depth uses the series compliance 1/K + 1/k_m (k_m = 0: rigid mount).
    const double km = params().real("mount_stiffness_npm");
    const double depth = k > 1e-6 ? force * (1.0 / k + (km > 0.0 ? 1.0 / km : 0.0))
                                  : params().real("rigid_depth_m");
    depth_ = depth;
    trim_ = ForceTrim{};
    yaw_ = ctx.controller().state().nominal.yaw_rad;
    goal_ = bodyForTip(t->position - depth * n, yaw_, ctx.vehicle());
    start_tip_dist_ = tipDistance(*t, tipFromPose(ctx.telemetry().pose, ctx.vehicle()));
    ctx.event("contact_goal", "depth " + std::to_string(depth) + " m beyond the surface (K_n " +
                                  std::to_string(k) + " N/m)");
    // Two moves: briskly to slow_distance_m off the surface, then at
    // contact speed through the surface to the goal depth, so the probe
    // touches slowly (the impact is what excites the mount and the magnet).
    const double slow = params().real("slow_distance_m");
    const Eigen::Vector3d nominal_tip =
        tipFromPose(Pose::fromYaw(ctx.controller().state().nominal.position, yaw_), ctx.vehicle());
    if (tipDistance(*t, nominal_tip) > slow + 0.02) {
      phase_ = Phase::Brisk;
      return flyTo(ctx, bodyForTip(t->position + slow * n, yaw_, ctx.vehicle()), yaw_,
                   {params().real("approach_speed_mps"), params().real("max_acc_mps2")});
    }
    phase_ = Phase::Slow;
    return flyTo(ctx, goal_, yaw_, {params().real("speed_mps"), params().real("max_acc_mps2")});
  }

  /// A force the range sensor along the probe says is no contact: every
  /// zone's return lies more than range_confirm_m ahead of the tip (a gust
  /// or near-wall turbulence lifts the estimate over threshold_n; taken as
  /// contact, the target was re-based up to 0.24 m short of the wall).
  bool refutedByRange(MissionContext& ctx, double f) {
    const double confirm = params().real("range_confirm_m");
    if (!(confirm > 0.0)) return false;
    const auto gap = rangeGapAhead(ctx.telemetry().range, ctx.vehicle(), ctx.telemetry().t_s, kRangeMaxAgeS);
    if (!gap || !(*gap > confirm)) return false;
    if (!refuted_) {
      refuted_ = true;
      ctx.event("contact_refuted",
                fmt::format("{:.2f} N along the normal, but the range sensor sees the nearest surface {:.3f} m "
                            "ahead of the probe tip (more than range_confirm_m {:.3f} m): no contact yet",
                            f, *gap, confirm));
    }
    return true;
  }

  StepResult onTick(MissionContext& ctx) override {
    const Target& t = *target();
    const double f = forceAlongNormal(ctx, t);
    if (f > params().real("max_force_n")) {
      return fail(ctx, "force_limit: " + std::to_string(f) + " N along the normal", true);
    }
    const bool finished = ctx.controller().state().trajectory_finished;
    if (phase_ == Phase::Brisk && finished) {
      phase_ = Phase::Slow;
      if (auto err = flyTo(ctx, goal_, yaw_, {params().real("speed_mps"), params().real("max_acc_mps2")})) {
        return fail(ctx, *err, false);
      }
      return StepResult::running();
    }
    if (contact_) {
      const Eigen::Vector3d tip_now = tipFromPose(ctx.telemetry().pose, ctx.vehicle());
      const double slip = slip_.press(tip_now, ctx.now_s(), f, params().real("lost_threshold_n"),
                                      params().real("threshold_n"));
      if (slip_.retouched()) {
        // Touched again: this is where the probe sits now (Measure's
        // reference too).
        contact_dist_ = tipDistance(t, tip_now);
        ctx.blackboard()[bb::kContactPoint] = tip_now;
      }
      if (slip > params().real("max_slip_m")) {
        return fail(ctx, slippedReason(slip), false);  // a sliding tip is not held: straight back
      }
      if (auto why = probeSlidOff(ctx, t, surface_, params().real("range_lost_m"))) {
        return fail(ctx, *why, false);
      }
      // Contact made, then gone (the wall moved away, the probe slipped off):
      // no force and the probe further in than where it touched. A magnet
      // holding the probe at zero push is not a loss.
      const double beyond = contact_dist_ - tipDistance(t, tipFromPose(ctx.telemetry().pose, ctx.vehicle()));
      if (f < params().real("lost_threshold_n") && beyond > params().real("lost_travel_m")) {
        if (!low_since_) low_since_ = ctx.now_s();
        if (ctx.now_s() - *low_since_ >= params().real("lost_debounce_s")) {
          return fail(ctx, "contact_lost: force " + std::to_string(f) + " N along the normal after contact", false);
        }
      } else {
        low_since_.reset();
      }
    } else {
      if (f > params().real("threshold_n") && refutedByRange(ctx, f)) {
        above_since_.reset();
      } else if (f > params().real("threshold_n")) {
        if (!above_since_) above_since_ = ctx.now_s();
        if (ctx.now_s() - *above_since_ >= params().real("debounce_s")) {
          contact_ = true;
          surface_.start();
          const Eigen::Vector3d tip = tipFromPose(ctx.telemetry().pose, ctx.vehicle());
          contact_dist_ = tipDistance(t, tip);
          ctx.blackboard()[bb::kContactPoint] = tip;
          slip_.start(tip, t.normal, ctx.now_s());
          slip_.seatAt(t.position);
          keepCageOff(ctx, tip, t.normal);
          ctx.event("contact", "contact at " + std::to_string(f) + " N, tip " +
                                   std::to_string(tipDistance(t, tip)) + " m from the target plane");
          if (auto err = rebaseGoal(ctx, t, f)) return fail(ctx, *err, true);
          if (rebased_) return StepResult::running();  // a new move: this tick's `finished` was the old one's
        }
      } else {
        above_since_.reset();
      }
    }
    const double travel =
        start_tip_dist_ - tipDistance(t, tipFromPose(ctx.telemetry().pose, ctx.vehicle()));
    // Never short of the goal itself: a surface sensed farther than the plan
    // (the target refined 0.285 m deeper) was touched 1 cm past 0.8 m of
    // travel, after no_contact had turned the vehicle back (plant seed 17).
    const double max_travel =
        std::max(params().real("max_travel_m"), start_tip_dist_ + depth_ + kTravelMarginM);
    if (!contact_ && travel > max_travel) {
      return fail(ctx, "no_contact: no contact within " + std::to_string(travel) + " m travel",
                  false);
    }
    if (phase_ == Phase::Slow && finished) {
      if (!finished_since_) finished_since_ = ctx.now_s();
      const double waited = ctx.now_s() - *finished_since_;
      // In contact: done once the goal depth is reached and the force had
      // settle_s to settle, so Measure starts at the regulated force.
      if (contact_ && !trim_.active()) {
        trim_.start(ctx, force_, params().real("force_trim_mpns"),
                    params().real("max_trim_m"));
      }
      trim_.update(ctx, t);
      if (contact_ && waited >= params().real("settle_s")) {
        ctx.blackboard()[kBbContactForce] = force_;
        return StepResult::success();
      }
      if (!contact_ && waited > params().real("no_contact_wait_s")) {
        // At the goal depth the probe is at or near the surface: a touch too
        // light to detect can still have let the magnetic hood grab it, and
        // a straight pull may not release it. Back off with the detach
        // twist, which pries a held hood off and is harmless on a free one.
        return fail(ctx, "no_contact: reached the goal depth without contact", true);
      }
    }
    return StepResult::running();
  }

  /// The body reference kept keep_out_margin_m more than the cage radius
  /// (at most the probe's reach less kStrokeRoomM) out from the surface the
  /// tip touched, along the normal:
  /// when the probe slides off a pipe, the admittance, which had the body
  /// goal behind the surface, runs the body on, and the cage meets the pipe
  /// (plant campaign, 200 mm pipe: 4 of 4 unsafe runs of seeds 601-620 -- the
  /// body 7 cm on in 0.4 s).
  void keepCageOff(MissionContext& ctx, const Eigen::Vector3d& tip, const Eigen::Vector3d& normal) {
    const VehicleInfo& v = ctx.vehicle();
    const double reach = v.probe_tip_body.x() - kStrokeRoomM;
    const double d = std::min(v.cage_radius_m + params().real("keep_out_margin_m"), reach);
    if (!(params().real("keep_out_margin_m") >= 0.0) || !(d > 0.0)) return;
    const Eigen::Vector3d n = normal.normalized();
    if (ctx.controller().setKeepOut(KeepOutPlane{tip + d * n, n})) {
      ctx.event("keep_out", fmt::format("body reference kept {:.3f} m out from the touched surface (cage {:.2f} m)", d, v.cage_radius_m));
    }
  }

  [[nodiscard]] std::string timeoutReason() const override { return "no_contact: timeout"; }
  // The detach twist pries a probe the surface holds; before a contact the
  // probe is free, and the swing about it carries the cage sideways (0.18 m
  // for the paper's 36 deg: into the rods beside the duct). A halt (the
  // supervisor's abort, a stop) or a timeout before contact goes straight
  // back; a hood that grabbed the probe unnoticed is the held-probe
  // detector's (its release ladder pries with the twist).
  [[nodiscard]] bool twistOnFailure() const override { return contact_; }

  /// The surface is where the probe touched, not where the target put it:
  /// the goal depth is re-based on it (not in the paper, whose depth is from
  /// the expected position; rebase_on_contact). The odometry tip is the
  /// uncompressed one, so the surface lies the mount's compression f / k_m in
  /// front of it. Without this, a pipe 9 cm nearer than its target (map and
  /// target errors of the robustness envelope) was pressed 9 cm deeper than
  /// planned: 5-7 N instead of 2, the vehicle pitching ever further until the
  /// probe slid over the crest and the cage met the pipe.
  std::optional<std::string> rebaseGoal(MissionContext& ctx, const Target& t, double f) {
    if (!params().flag("rebase_on_contact")) return std::nullopt;
    const double km = params().real("mount_stiffness_npm");
    const double surface = contact_dist_ + (km > 0.0 ? std::max(0.0, f) / km : 0.0);
    if (!(std::abs(surface) > params().real("rebase_tolerance_m"))) return std::nullopt;
    const Eigen::Vector3d n = t.normal.normalized();
    goal_ = bodyForTip(t.position + (surface - depth_) * n, yaw_, ctx.vehicle());
    // Measure, Detach and the supervisor work from the surface as touched
    // (Detach's unload and pull are measured from it: from the planned
    // target 16 cm behind the real pipe, its "gentle pull" still pressed
    // and the twist swung the cage into the pipe).
    // (The step's target is the seated one; the runtime's is the plan's,
    // seated again by every step: it moves by the same vector.)
    if (const Target* plan = ctx.currentTarget()) {
      Target touched = *plan;
      touched.position = plan->position + surface * n;
      ctx.refineTarget(touched);
    }
    phase_ = Phase::Slow;
    finished_since_.reset();
    rebased_ = true;
    ctx.event("contact_goal", fmt::format("re-based on the contact: the surface is {:+.3f} m off the target along "
                                          "its normal; depth {:.4f} m beyond it",
                                          surface, depth_));
    // Touched during the brisk move (the surface nearer than slow_distance_m
    // before the target): the move starts at that speed and must stop within
    // the depth, so the limits make room for it; if even that is no
    // trajectory, the nominal holds where it is and the force trim does the rest.
    const ReferenceState& nom = ctx.controller().state().nominal;
    const double v0 = nom.velocity.norm();
    const double dist = std::max(1e-3, (goal_ - nom.position).norm());
    MoveLimits lim{std::max(params().real("speed_mps"), 1.05 * v0),
                   std::max(params().real("max_acc_mps2"), 1.2 * v0 * v0 / (2.0 * dist))};
    if (auto err = flyTo(ctx, goal_, yaw_, lim)) {
      ctx.event("contact_goal", "re-based move not flyable (" + *err + "): holding the nominal where it is");
      goal_ = nom.position;
      holdHere(ctx);
    }
    return std::nullopt;
  }

  enum class Phase { Brisk, Slow };
  Phase phase_ = Phase::Brisk;
  ForceTrim trim_;
  bool contact_ = false;
  bool refuted_ = false;  ///< a refuted contact was logged this step
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0;
  double depth_ = 0.0;
  SurfaceWatch surface_;  ///< after contact: the probe slid off (range_lost_m)
  double force_ = 0.0;  ///< regulated: force_n, or PrepareContact's choice (kBbPressForce)
  bool rebased_ = false;
  double start_tip_dist_ = 0.0;
  SlipWatch slip_;
  double contact_dist_ = 0.0;
  std::optional<double> above_since_;
  std::optional<double> finished_since_;
  std::optional<double> low_since_;
};

}  // namespace

std::vector<ParamDecl> moveForwardParams() {
  return {
      ParamDecl::real("force_n", 2.0, "N", "desired contact force (paper: 2 N); depth = force_n (1/K_n + 1/k_mount)", 0.1, 20.0),
      ParamDecl::real("threshold_n", 1.0, "N", "contact when the force along the normal exceeds this", 0.1, 20.0),
      ParamDecl::real("debounce_s", 0.1, "s", "... for this long", 0.0, 2.0),
      ParamDecl::real("range_confirm_m", 0.03, "m", "not in the paper: with a range sensor along the probe (VehicleInfo::range_zones), a force over threshold_n is contact only if some zone's return lies within this of the probe tip along the probe (0: the force alone)", 0.0, 1.0),
      rangeLostParam(),
      ParamDecl::real("approach_speed_mps", 0.25, "m/s", "speed limit down to slow_distance_m", 0.02, 0.5),
      ParamDecl::real("slow_distance_m", 0.05, "m", "probe distance from the surface where the slow move starts", 0.0, 1.0),
      ParamDecl::real("speed_mps", 0.03, "m/s", "speed limit of the slow move through contact", 0.005, 0.5),
      ParamDecl::real("max_acc_mps2", 0.1, "m/s^2", "acceleration limit of the move", 0.01, 1.0),
      ParamDecl::real("max_travel_m", 0.8, "m", "no_contact when the probe travels further than this (or than the surface's distance plus the goal's depth plus 5 cm, if that is more)", 0.05, 5.0),
      ParamDecl::real("lost_threshold_n", 0.3, "N", "after contact: contact_lost below this force", 0.0, 20.0),
      ParamDecl::real("lost_debounce_s", 0.3, "s", "... for this long", 0.0, 5.0),
      ParamDecl::real("lost_travel_m", 0.02, "m", "... with the probe this far beyond the contact point", 0.0, 0.5),
      ParamDecl::real("max_slip_m", 0.04, "m", "after contact: slipped when the probe tip (odometry, 0.5 s low-pass) has slid this far along the surface from where it touched", 0.005, 1.0),
      ParamDecl::real("keep_out_margin_m", 0.02, "m", "from contact to the end of Measure the body reference stays this much more than the cage radius out from the touched surface along the normal (at most the probe's reach less 4 cm of stroke), so a probe that slips off does not let the body run on into the surface (on the 200 mm pipe the cage meets it 6 cm on from where the body presses); 0.035 bound pressing bodies too (paper envelope, seeds 1-200: 109 instead of 127 targets); negative: no keep-out", -1.0, 0.5),
      ParamDecl::real("max_force_n", 8.0, "N", "force_limit above this force along the normal", 0.5, 50.0),
      ParamDecl::real("settle_s", 1.0, "s", "in contact: force settling time after the move ended", 0.0, 10.0),
      ParamDecl::real("no_contact_wait_s", 1.5, "s", "no_contact this long after the move ended", 0.0, 10.0),
      ParamDecl::real("mount_stiffness_npm", 250.0, "N/m", "probe mount spring in series with the admittance (Elios-3 UT payload: ~250 N/m); 0: rigid", 0.0, 1e6),
      ParamDecl::real("force_trim_mpns", 0.03, "m/(N s)", "outer force loop: nominal depth trim rate per N of force error once in contact at the goal (0: off)", 0.0, 1.0),
      ParamDecl::real("max_trim_m", 0.04, "m", "bound of that depth trim", 0.0, 0.2),
      ParamDecl::flag("rebase_on_contact", true, "not in the paper (false: the goal depth stays beyond the expected surface): on contact the goal depth is re-based on the surface where the probe touched"),
      ParamDecl::real("rebase_tolerance_m", 0.005, "m", "the goal is re-based only when the touched surface is farther than this off the target", 0.0, 0.5),
      ParamDecl::real("rigid_depth_m", 0.02, "m", "goal depth when the controller has no admittance", 0.0, 0.2),
      ParamDecl::real("standoff_m", 0.5, "m", "back-off distance on failure", 0.1, 5.0),
      ParamDecl::real("timeout_s", 40.0, "s", "fails with no_contact after this", 1.0, 600.0),
  };
}

std::unique_ptr<MissionStep> makeMoveForward(const ParamSet& p) {
  return std::make_unique<MoveForward>(p);
}

}  // namespace aerondt::mission::detail
