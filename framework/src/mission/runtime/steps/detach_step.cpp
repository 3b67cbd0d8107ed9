// Detach (paper state 6): yaw by yaw_deg while moving back_m away from the
// surface and side_m sideways (the paper found this releases the Elios-3's
// magnetic hood most easily), then to the standoff facing the target again.
// Success when the force estimate shows the release and the vehicle is back
// at the standoff; "stuck" if that does not happen within timeout_s (the
// vehicle then keeps pulling gently at the standoff reference, never pushing).
#include "step_base.hpp"
#include "steps.hpp"

#include <cmath>

namespace aerondt::mission::detail {

namespace {

class Detach final : public StepBase {
 public:
  explicit Detach(const ParamSet& p) : StepBase("Detach", p, false) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    if (!target()) return "no_target: Detach needs a current target";
    released_ = false;
    DetachShape shape;
    shape.yaw_deg = params().real("yaw_deg");
    shape.back_m = params().real("back_m");
    shape.side_m = params().real("side_m");
    shape.standoff_m = standoff_m_;
    return flyDetach(ctx, *target(), shape,
                     {params().real("max_vel_mps"), params().real("max_acc_mps2")});
  }

  StepResult onTick(MissionContext& ctx) override {
    const Target& t = *target();
    const Eigen::Vector3d tip = tipFromPose(ctx.telemetry().pose, ctx.vehicle());
    const double dist = tipDistance(t, tip);
    const double f = ctx.controller().state().force_estimate_world.norm();
    if (!released_ && dist > params().real("release_distance_m") && f < params().real("release_n")) {
      released_ = true;
      ctx.event("released", "probe free " + std::to_string(dist) + " m from the surface");
    }
    if (released_ && dist > standoff_m_ - 0.05 && arrived(ctx, 0.1, 0.1)) {
      ctx.controller().enableAdmittance(false);
      return StepResult::success();
    }
    return StepResult::running();
  }

  [[nodiscard]] std::string timeoutReason() const override {
    return released_ ? "stuck: released but not back at the standoff in time"
                     : "stuck: the probe did not release";
  }

  bool released_ = false;
};

}  // namespace

std::vector<ParamDecl> detachParams() {
  return {
      ParamDecl::real("yaw_deg", 60.0, "deg", "yaw twist while pulling away (paper: 60 deg)", -180.0, 180.0),
      ParamDecl::real("back_m", 0.25, "m", "distance moved back along the normal during the twist", 0.0, 2.0),
      ParamDecl::real("side_m", -0.15, "m", "sideways distance during the twist (+: left facing the surface; opposite to the yaw so the probe tip stays near the contact and the cage between obstacles)", -2.0, 2.0),
      ParamDecl::real("standoff_m", 0.5, "m", "final distance of the probe tip from the surface", 0.1, 5.0),
      ParamDecl::real("max_vel_mps", 0.5, "m/s", "trajectory speed limit (Table I)", 0.05, 3.0),
      ParamDecl::real("max_acc_mps2", 0.25, "m/s^2", "trajectory acceleration limit (Table I)", 0.05, 5.0),
      ParamDecl::real("release_n", 1.0, "N", "released when the force estimate norm is below this", 0.05, 20.0),
      ParamDecl::real("release_distance_m", 0.03, "m", "... and the probe tip this far off the surface", 0.0, 1.0),
      ParamDecl::real("timeout_s", 25.0, "s", "fails with stuck after this", 1.0, 600.0),
  };
}

std::unique_ptr<MissionStep> makeDetach(const ParamSet& p) { return std::make_unique<Detach>(p); }

}  // namespace aerondt::mission::detail
