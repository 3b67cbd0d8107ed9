// Prepare Contact (paper state 3): at the standoff, let the approach
// transient die out, estimate the force-observer bias (aerodynamic effects
// near walls, parameter errors), subtract it, and enable the admittance.
// The bias is taken before admittance is switched on so the compliant
// reference does not wander by bias/K while it is being estimated.
//
// Surface-relative contact (not in the paper; issue 17, item 4): during the
// bias window, the range sensor along the probe (if the platform has one)
// measures the surface. A plane fitted to its returns near the target moves the target
// onto the real surface (MissionContext::refineTarget): the distance along the
// normal and the normal itself, so a map error is absorbed before MoveForward
// places its depth. If the sensed normal differs, the vehicle first re-aligns
// (faces the sensed surface at the same distance), settles and takes the bias
// again there. A surface
// the probe cannot meet square (max_misalignment_deg) is refused
// here, before any contact. A sensed plane too far from the target to be its
// surface leaves the target as planned (MoveForward then finds no contact).
#include "../surface_sensing.hpp"
#include "step_base.hpp"
#include "steps.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aerondt::mission::detail {

namespace {

class PrepareContact final : public StepBase {
 public:
  explicit PrepareContact(const ParamSet& p) : StepBase("PrepareContact", p, false) {}

 private:
  enum class Phase { Settle, Bias, Sweep, Realign };

  std::optional<std::string> onStart(MissionContext& ctx) override {
    phase_ = Phase::Settle;
    phase_t0_ = ctx.now_s();
    ctx.blackboard().erase(kBbPressForce);  // chosen per target, below
    sensing_.reset();
    sensed_ = false;
    sweep_ = Sweep{};
    holdHere(ctx);
    return std::nullopt;
  }

  [[nodiscard]] bool canSense(MissionContext& ctx) const {
    const Target* t = target();
    const bool shape = t && (t->surface == SurfaceType::Plane ||
                             (t->surface == SurfaceType::Cylinder && params().flag("sense_pipes") &&
                              t->radius_m > 0.0 && t->axis.norm() > 0.5));
    return params().flag("sense_surface") && shape && ctx.vehicle().range_zones > 0 && !sensed_;
  }

  void enter(MissionContext& ctx, Phase p) {
    phase_ = p;
    phase_t0_ = ctx.now_s();
  }

  StepResult onTick(MissionContext& ctx) override {
    const double in_phase = ctx.now_s() - phase_t0_;
    switch (phase_) {
      case Phase::Settle:
        if (in_phase < params().real("settle_s")) break;
        sensing_.reset();
        ctx.controller().beginBiasEstimation();
        enter(ctx, Phase::Bias);
        break;
      case Phase::Bias:
        // The surface is sensed during the bias window: a target the sensor
        // confirms costs no time.
        if (canSense(ctx)) {
          sensing_.add(ctx.telemetry().range, ctx.telemetry().pose, ctx.vehicle().range_max_m);
        }
        if (in_phase < params().real("duration_s")) break;
        ctx.controller().endBiasEstimation();
        if (canSense(ctx)) {
          sensed_ = true;
          if (auto why = refine(ctx)) return fail(ctx, *why);
          if (sweep_.wanted) {
            startSweep(ctx);
            enter(ctx, Phase::Sweep);
            break;
          }
          if (realign_) {
            enter(ctx, Phase::Realign);  // the bias is taken again at the new pose
            break;
          }
        }
        return ready(ctx);
      case Phase::Sweep:
        if (!sweepTick(ctx)) break;
        // Every stop sensed: fit again with the rows the sweep added.
        if (auto why = refineCylinder(ctx)) return fail(ctx, *why);
        if (realign_) {
          enter(ctx, Phase::Realign);
          break;
        }
        return ready(ctx);
      case Phase::Realign:
        if (!ctx.controller().state().trajectory_finished) break;
        realign_ = false;
        enter(ctx, Phase::Settle);  // settle and take the bias again (no second sensing)
        break;
    }
    return StepResult::running();
  }

  /// Fits the sensed surface and refines the target; a reason to fail when
  /// the probe cannot meet it.
  std::optional<std::string> refine(MissionContext& ctx) {
    const Target& t = *target();
    // A cylinder whose sag over the sensed footprint (r^2 / 2R) is within a
    // plane fit's roughness is a plane there: the storage tank (R 4 m, sag
    // 1.5 cm) gave the pipe fit an axis 0.64 m off, so its target was kept
    // 22 cm behind the real wall and the probe met it at speed (plant
    // campaign seed 18).
    const double footprint = params().real("sense_radius_m");
    if (t.surface == SurfaceType::Cylinder &&
        footprint * footprint / (2.0 * t.radius_m) > params().real("max_surface_rms_m")) {
      return refineCylinder(ctx);
    }
    const SurfaceFit f = sensing_.fit(t.position, params().real("sense_radius_m"));
    if (!f.valid || f.rms_m > params().real("max_surface_rms_m")) {
      ctx.event("surface", fmt::format("no surface fit near target {} ({}; {} returns in {} frames, rms {:.4f} m): the target is kept as planned",
                                       t.id, f.valid ? "too rough" : f.why, f.returns,
                                       sensing_.frames(), f.rms_m));
      return std::nullopt;
    }
    const Eigen::Vector3d n0 = t.normal.normalized();
    const double along = (t.position - f.point).dot(f.normal);  // planned point above the plane
    const double angle = angleDeg(n0, f.normal);
    if (std::abs(along) > params().real("max_correction_m") ||
        angle > params().real("max_correction_deg")) {
      ctx.event("surface", fmt::format("the sensed surface is {:+.3f} m and {:.1f} deg off target {} (more than {} m / {} deg): not its surface, the target is kept as planned",
                                       -along, angle, t.id, params().real("max_correction_m"),
                                       params().real("max_correction_deg")));
      return std::nullopt;
    }
    if (std::abs(along) < params().real("min_correction_m") &&
        angle < params().real("min_correction_deg")) {
      ctx.event("surface", fmt::format("surface sensed near target {}: {:+.3f} m along the normal, normal {:.1f} deg off the plan (within the sensing accuracy: the target is kept)",
                                       t.id, -along, angle));
      return std::nullopt;
    }
    if (auto why = choosePress(ctx, n0, f.normal)) return why;
    // A target moved along the sensed normal onto the sensed plane, facing it.
    const auto onSurface = [&f](Target x) {
      x.position -= (x.position - f.point).dot(f.normal) * f.normal;
      x.normal = f.normal;
      return x;
    };
    const Target r = onSurface(t);
    // The steps seat their copy of the target (StepBase); the context holds
    // the unseated one: refine that by the same correction.
    if (const Target* plan = ctx.currentTarget()) ctx.refineTarget(onSurface(*plan));
    ctx.event("surface", fmt::format("surface sensed near target {}: {} of {} returns on a plane (rms {:.4f} m), {:+.3f} m along the normal, normal {:.1f} deg off the plan",
                                     t.id, f.inliers, f.returns, f.rms_m, -along, angle));
    // Re-align: face the sensed surface at the distance the tip has now.
    const Pose pose = ctx.telemetry().pose;
    const double d = std::clamp(tipDistance(r, tipFromPose(pose, ctx.vehicle())), 0.25, 1.0);
    const double yaw0 = ctx.controller().state().nominal.yaw_rad;
    const Pose goal = standoffPose(r, d, ctx.vehicle(), yaw0);
    const double moved = (goal.position - ctx.controller().state().nominal.position).norm();
    const double turned = std::abs(std::remainder(goal.yaw_rad() - yaw0, 2.0 * M_PI)) * 180.0 / M_PI;
    realign_ = moved > params().real("realign_tol_m") || turned > params().real("realign_tol_deg");
    if (realign_) {
      if (auto err = flyTo(ctx, goal.position, goal.yaw_rad(), {params().real("realign_speed_mps"), 0.25})) {
        return "realign: " + *err;
      }
    }
    return std::nullopt;
  }

  /// Pressing pitches the vehicle nose-down by atan(F / m g)
  /// (pressPitchRad), which tilts the probe down: it meets a surface facing
  /// up by that much squarer, a surface facing down by that much worse. The
  /// press force is the one lever a probe fixed to the body has: a surface
  /// the nominal force presses more than max_misalignment_deg off square is
  /// pressed lighter (facing down) or firmer (facing up), within
  /// [min_press_force_n, max_press_force_n], just enough to bring it
  /// within the limit (kBbPressForce; MoveForward regulates it); a reason
  /// to fail (misaligned) when no force in that range does.
  std::optional<std::string> choosePress(MissionContext& ctx, const Eigen::Vector3d& planned,
                                         const Eigen::Vector3d& sensed) {
    const VehicleInfo& v = ctx.vehicle();
    const double nominal = blackboardReal(ctx, kBbNominalForce).value_or(2.0);
    const double pitch = pressPitchDeg(nominal, v);
    const auto elevation_deg = [](const Eigen::Vector3d& n) {
      return std::asin(std::clamp(n.z(), -1.0, 1.0)) * 180.0 / M_PI;
    };
    const double elev = elevation_deg(sensed);
    const double mis = std::abs(elev - pitch);
    const double limit = std::max(params().real("max_misalignment_deg"),
                                  std::abs(elevation_deg(planned) - pitch) + 1.0);
    if (mis <= limit) return std::nullopt;
    // The pitch nearest the nominal one that meets the surface within the
    // limit (a margin inside it for the pitch the loop actually holds).
    const double margin = std::min(1.0, 0.5 * limit);
    const double want = std::clamp(pitch, elev - limit + margin, elev + limit - margin);
    const double lo = params().real("min_press_force_n"), hi = params().real("max_press_force_n");
    const double force = v.mass_kg * kGravity * std::tan(want * M_PI / 180.0);
    if (!(v.mass_kg > 0.0) || !(force >= lo) || !(force <= hi)) {
      const double bound = force < lo ? lo : hi;
      return fmt::format("misaligned: the probe would meet the sensed surface {:.1f} deg off square (normal {:.1f} deg from horizontal, pressing pitch {:.1f} deg at {:g} N); no press force in [{:g}, {:g}] N brings it within {:.0f} deg ({:.1f} deg at {:g} N)",
                         mis, elev, pitch, nominal, lo, hi, limit,
                         std::abs(elev - pressPitchDeg(bound, v)), bound);
    }
    ctx.blackboard()[kBbPressForce] = force;
    ctx.event("surface", fmt::format("the sensed surface faces {} {:.1f} deg: pressed at {:.2f} N instead of {:g} N (pitch {:.1f} instead of {:.1f} deg), the probe meets it {:.1f} deg off square instead of {:.1f}",
                                     elev < 0.0 ? "down" : "up", std::abs(elev), force, nominal,
                                     want, pitch, std::abs(elev - want), mis));
    return std::nullopt;
  }

  [[nodiscard]] static double pressPitchDeg(double force_n, const VehicleInfo& v) {
    return pressPitchRad(force_n, v) * 180.0 / M_PI;
  }

  /// A pipe: its radius and axis direction are the target's; where its axis
  /// is, across it, is fitted to the returns (fitCylinder), and the target
  /// moves with it. On the plant's 200 mm pipe a target 5 cm off across the
  /// pipe (the envelope's lateral map error) seats the probe 30 deg round
  /// from the crest, where it slides off and the cage meets the pipe.
  std::optional<std::string> refineCylinder(MissionContext& ctx) {
    const Target& t = *target();
    const Eigen::Vector3d a = t.axis.normalized();
    Eigen::Vector3d n = t.normal - t.normal.dot(a) * a;
    if (!(n.norm() > 1e-6)) return std::nullopt;
    n.normalize();
    const Eigen::Vector3d center = t.position - t.radius_m * n;
    const CylinderFit f = sensing_.fitCylinder(t.position, center, a, t.radius_m, params().real("sense_radius_m"));
    if (!f.valid || f.rms_m > params().real("max_surface_rms_m")) {
      ctx.event("surface", fmt::format("no cylinder fit near target {} ({}; {} returns in {} frames, rms {:.4f} m): the target is kept as planned",
                                       t.id, f.valid ? "too rough" : f.why, f.returns, sensing_.frames(), f.rms_m));
      return std::nullopt;
    }
    const double along = f.shift.dot(n);        // toward the vehicle: the pipe is nearer
    const double across = (f.shift - along * n).norm();
    if (f.shift.norm() > params().real("max_correction_m")) {
      // In front of the target: MoveForward would meet it with the probe
      // wherever the plan puts it across the pipe, not on its crest (plant
      // campaign seed 119: a pipe 0.30 m nearer than its target, met 0.28 m
      // early on the flank, the cage on it at 10.7 N). Behind it, MoveForward
      // finds no contact and backs off.
      if (along > 0.5 * f.shift.norm()) {
        return fmt::format("obstructed: a pipe {:.3f} m off target {} and in front of it (more than "
                           "max_correction_m {} m: not its pipe, and not pressed blind)",
                           f.shift.norm(), t.id, params().real("max_correction_m"));
      }
      ctx.event("surface", fmt::format("the sensed pipe is {:.3f} m off target {} (more than {} m): not its pipe, the target is kept as planned",
                                       f.shift.norm(), t.id, params().real("max_correction_m")));
      return std::nullopt;
    }
    // Not seen across: only the depth is known (fitCylinder kept the rest).
    // One row of the range sensor's zones on a thin pipe (4x4 zones, 11 deg
    // apart, over a 200 mm pipe from 0.5 m) fixes its depth only, and the
    // probe seated up to 5 cm off the crest slid round the pipe until the
    // cage met it (plant campaign, 4 of 4 unsafe runs): a sweep across the
    // pipe puts other rows on it first (startSweep).
    if (!f.across_observed && !sweep_.done && params().real("sweep_m") > 0.0 &&
        t.radius_m <= params().real("sweep_max_radius_m")) {
      sweep_.wanted = true;
      return std::nullopt;
    }
    if (f.shift.norm() < params().real("min_correction_m")) {
      ctx.event("surface", fmt::format("pipe sensed near target {}: {:+.3f} m along the normal, {:.3f} m across (within the sensing accuracy: the target is kept)",
                                       t.id, along, across));
      return std::nullopt;
    }
    const auto moved = [&f](Target x) {
      x.position += f.shift;
      return x;
    };
    const Target r = moved(t);
    if (const Target* plan = ctx.currentTarget()) ctx.refineTarget(moved(*plan));
    ctx.event("surface", fmt::format("pipe sensed near target {}: {} zones on a {:.3f} m radius (rms {:.4f} m), the axis {:+.3f} m along the normal and {:.3f} m across{}",
                                     t.id, f.inliers, t.radius_m, f.rms_m, along, across,
                                     f.across_observed ? "" : " (across: not seen, kept)"));
    const Pose pose = ctx.telemetry().pose;
    const double d = std::clamp(tipDistance(r, tipFromPose(pose, ctx.vehicle())), 0.25, 1.0);
    const double yaw0 = ctx.controller().state().nominal.yaw_rad;
    const Pose goal = standoffPose(r, d, ctx.vehicle(), yaw0);
    const double dist = (goal.position - ctx.controller().state().nominal.position).norm();
    realign_ = dist > params().real("realign_tol_m");
    if (realign_) {
      if (auto err = flyTo(ctx, goal.position, goal.yaw_rad(), {params().real("realign_speed_mps"), 0.25})) {
        return "realign: " + *err;
      }
    }
    return std::nullopt;
  }

  /// The bias taken, the admittance on: ready for MoveForward.
  StepResult ready(MissionContext& ctx) {
    ctx.controller().enableAdmittance(true);
    const Eigen::Vector3d b = ctx.controller().state().force_bias_world;
    ctx.event("bias", "force bias " + std::to_string(b.x()) + " " + std::to_string(b.y()) + " " +
                          std::to_string(b.z()) + " N");
    return StepResult::success();
  }

  /// Across a pipe seen by one row of zones: stops at +sweep_m and -sweep_m
  /// along axis x normal (vertical for a horizontal pipe faced level), each
  /// sensed as its own group, then back to the start.
  struct Sweep {
    bool wanted = false;
    bool done = false;
    int stop = 0;  ///< 1, 2: the stops; 3: back at the start
    bool moving = false;
    double t0 = 0.0;
    Eigen::Vector3d start = Eigen::Vector3d::Zero();
    Eigen::Vector3d dir = Eigen::Vector3d::UnitZ();
    double yaw = 0.0;
  };

  void startSweep(MissionContext& ctx) {
    const Target& t = *target();
    Eigen::Vector3d d = t.axis.normalized().cross(t.normal.normalized());
    sweep_.wanted = false;
    sweep_.done = true;
    sweep_.stop = 0;
    sweep_.start = ctx.controller().state().nominal.position;
    sweep_.yaw = ctx.controller().state().nominal.yaw_rad;
    sweep_.dir = d.norm() > 1e-6 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
    ctx.event("surface", fmt::format("pipe of target {} seen by one row of zones: sweeping {:.2f} m either side across it", t.id, params().real("sweep_m")));
    nextStop(ctx);
  }

  void nextStop(MissionContext& ctx) {
    ++sweep_.stop;
    const double a = params().real("sweep_m");
    const double off = sweep_.stop == 1 ? a : (sweep_.stop == 2 ? -a : 0.0);
    sweep_.moving = true;
    if (flyTo(ctx, sweep_.start + off * sweep_.dir, sweep_.yaw, {params().real("realign_speed_mps"), 0.25})) {
      sweep_.stop = 3;  // cannot move: fit what there is
    }
  }

  /// True once the sweep is back at its start.
  bool sweepTick(MissionContext& ctx) {
    if (sweep_.moving) {
      if (!ctx.controller().state().trajectory_finished) return false;
      sweep_.moving = false;
      sweep_.t0 = ctx.now_s();
      if (sweep_.stop >= 3) return true;
    }
    const double in_stop = ctx.now_s() - sweep_.t0;
    if (in_stop < kSweepSettleS) return false;
    sensing_.add(ctx.telemetry().range, ctx.telemetry().pose, ctx.vehicle().range_max_m, sweep_.stop);
    if (in_stop < kSweepSettleS + kSweepSenseS) return false;
    nextStop(ctx);
    return false;
  }

  static constexpr double kSweepSettleS = 0.3;
  static constexpr double kSweepSenseS = 0.4;

  Phase phase_ = Phase::Settle;
  double phase_t0_ = 0.0;
  Sweep sweep_;
  SurfaceSensing sensing_;
  bool sensed_ = false;
  bool realign_ = false;
};

}  // namespace

std::vector<ParamDecl> prepareContactParams() {
  return {
      ParamDecl::real("settle_s", 1.0, "s", "hover before the bias window (approach transient)", 0.0, 30.0),
      ParamDecl::real("duration_s", 2.0, "s", "bias averaging window", 0.1, 60.0),
      ParamDecl::flag("sense_surface", true, "not in the paper: measure the surface with the platform's range sensor along the probe (if it has one) and move a plane target onto it (distance and normal) during the bias window; false = the map's target as given"),
      ParamDecl::flag("sense_pipes", true, "not in the paper: with sense_surface, a cylinder target (its radius and axis known) is sensed too: the pipe's axis is fitted to the returns, across it and along the normal, and the target moves with it (false: pipes are flown as planned)"),
      ParamDecl::real("sense_radius_m", 0.35, "m", "returns farther than this from the planned target are not its surface", 0.05, 2.0),
      ParamDecl::real("max_surface_rms_m", 0.025, "m", "a plane fit rougher than this (residual rms, sensor noise included: ~1 cm at 0.8 m for a VL53L5CX) is no plane: the target is kept", 0.001, 0.2),
      ParamDecl::real("min_correction_m", 0.01, "m", "a sensed surface within this of the target along the normal (and min_correction_deg) confirms it: the target is kept (the fit's own accuracy is a few mm and tenths of a degree)", 0.0, 0.5),
      ParamDecl::real("min_correction_deg", 2.0, "deg", "... and a normal within this of the plan", 0.0, 30.0),
      ParamDecl::real("max_correction_m", 0.4, "m", "a sensed surface farther than this along the normal is not the target's: the target is kept, or refused (obstructed) for a pipe in front of it (the robustness envelope's map errors reach 0.35 m: 0.15 along the normal, 0.05 across, 0.15 from a tilted surface)", 0.0, 2.0),
      ParamDecl::real("max_correction_deg", 35.0, "deg", "... or with a normal this far off", 0.0, 90.0),
      ParamDecl::real("min_press_force_n", 1.0, "N", "a surface facing down more than the probe meets at the nominal force is pressed lighter, down to this (the pressing pitch atan(F / m g) falls with the force); refused (misaligned) when even this is too much", 0.1, 20.0),
      ParamDecl::real("max_press_force_n", 4.0, "N", "... and one facing up more is pressed firmer, up to this", 0.1, 20.0),
      ParamDecl::real("max_misalignment_deg", 13.0, "deg", "refused (misaligned) when the probe, level but for the pressing pitch, would meet the sensed surface more than this off square (and more than planned): the probe's gimbal aligns within ~10 deg and the couplant still carries the echo a few degrees beyond (the simulated probe: coupling 1/e at 3 deg past its gimbal; 10 here refused 50 of the 200 paper runs of seeds 1-200, 13 refuses 28)", 0.0, 90.0),
      ParamDecl::real("sweep_m", 0.06, "m", "a pipe that only one row of the range sensor's zones sees (its position across unknown) is sensed again from this far either side across it, then fitted with all the rows (0: no sweep, the depth only)", 0.0, 0.3),
      ParamDecl::real("sweep_max_radius_m", 0.15, "m", "... on pipes up to this radius (on a thicker pipe 5 cm across is under 20 deg round its face, where the probe holds)", 0.0, 5.0),
      ParamDecl::real("realign_tol_m", 0.02, "m", "re-align when the standoff for the sensed surface is farther than this", 0.0, 1.0),
      ParamDecl::real("realign_tol_deg", 2.0, "deg", "... or its heading differs by more than this", 0.0, 90.0),
      ParamDecl::real("realign_speed_mps", 0.2, "m/s", "speed limit of the re-alignment move", 0.02, 1.0),
      ParamDecl::real("timeout_s", 30.0, "s", "fails with timeout after this", 1.0, 600.0),
  };
}

std::unique_ptr<MissionStep> makePrepareContact(const ParamSet& p) {
  return std::make_unique<PrepareContact>(p);
}

}  // namespace aerondt::mission::detail
