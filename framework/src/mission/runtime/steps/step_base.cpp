#include "step_base.hpp"

#include <exception>

namespace aerondt::mission::detail {

namespace {
/// Generous bound on the back-off flight: 0.6 m at Table I limits takes ~4 s,
/// the detach twist ~8 s.
constexpr double kBackoffTimeout_s = 20.0;
}  // namespace

StepBase::StepBase(std::string name, const ParamSet& p, bool contact)
    : name_(std::move(name)), params_(p), contact_(contact) {
  timeout_s_ = params_.has("timeout_s") ? params_.real("timeout_s") : 60.0;
  if (params_.has("standoff_m")) standoff_m_ = params_.real("standoff_m");
}

void StepBase::start(MissionContext& ctx) {
  t0_s_ = ctx.now_s();
  backing_off_ = false;
  pending_reason_.clear();
  start_failure_.reset();
  target_.reset();
  if (const Target* t = ctx.currentTarget()) {
    // Seat the probe where its pressing pitch meets the surface square (on
    // cylinders), for the force MoveForward regulates (the paper's 2 N
    // before it has run; PrepareContact's choice for a tilted surface).
    const double force_n = blackboardReal(ctx, kBbPressForce)
                               .value_or(blackboardReal(ctx, kBbNominalForce)
                                             .value_or(regulatedContactForceN(ctx).value_or(2.0)));
    target_ = seatedTarget(*t, pressPitchRad(force_n, ctx.vehicle()));
  }
  // The keep-out plane MoveForward sets at contact holds while the probe
  // presses (MoveForward, Measure); any other step flies without it.
  if (!contact_) (void)ctx.controller().setKeepOut(std::nullopt);
  ctx.event("state", name_);
  try {
    start_failure_ = onStart(ctx);
  } catch (const std::exception& e) {
    start_failure_ = std::string("exception: ") + e.what();
  }
}

StepResult StepBase::tick(MissionContext& ctx) {
  if (backing_off_) {
    release_.update(ctx);
    const bool done = arrived(ctx, 0.1, 0.25);
    if (done || ctx.now_s() - backoff_start_s_ > kBackoffTimeout_s) {
      backing_off_ = false;
      if (!done) ctx.event("warning", name_ + ": back-off did not settle within the time limit");
      return StepResult::failure(pending_reason_);
    }
    return StepResult::running();
  }
  if (start_failure_) {
    const std::string why = *start_failure_;
    start_failure_.reset();
    return fail(ctx, why);
  }
  if (elapsed_s(ctx) > timeout_s_) return fail(ctx, timeoutReason());
  return onTick(ctx);
}

void StepBase::halt(MissionContext& ctx) {
  if (backing_off_) return;  // already on the way out
  // Unloading after a runaway (Detach pressing, the runaway detector): the
  // unload's hold 0.5 m out is the way off; holdHere would snap it back to
  // the vehicle at the wall (it is more than 0.3 m off the odometry).
  if (!contact_ && ctx.unloading()) return;
  if (contact_ && target_) {
    if (auto err = flyBackoff(ctx, *target_, standoff_m_, twistOnFailure())) {
      ctx.event("warning", name_ + ": back-off failed: " + *err);
      holdHere(ctx);
    }
  } else {
    holdHere(ctx);
  }
}

StepResult StepBase::fail(MissionContext& ctx, const std::string& reason, bool twist) {
  if (!contact_ || !target_) {
    holdHere(ctx);
    return StepResult::failure(reason);
  }
  release_ = twist ? ReleaseWatch(ctx, &*target_, standoff_m_) : ReleaseWatch();
  if (auto err = flyBackoff(ctx, *target_, standoff_m_, twist)) {
    ctx.event("warning", name_ + ": back-off failed: " + *err);
    holdHere(ctx);
    return StepResult::failure(reason);
  }
  ctx.event("backoff", name_ + ": " + reason);
  backing_off_ = true;
  backoff_start_s_ = ctx.now_s();
  pending_reason_ = reason;
  return StepResult::running();
}

}  // namespace aerondt::mission::detail
