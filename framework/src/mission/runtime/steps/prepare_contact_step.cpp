// Prepare Contact (paper state 3): at the standoff, let the approach
// transient die out, estimate the force-observer bias (aerodynamic effects
// near walls, parameter errors), subtract it, and enable the admittance.
// The bias is taken before admittance is switched on so the compliant
// reference does not wander by bias/K while it is being estimated.
#include "step_base.hpp"
#include "steps.hpp"

namespace aerondt::mission::detail {

namespace {

class PrepareContact final : public StepBase {
 public:
  explicit PrepareContact(const ParamSet& p) : StepBase("PrepareContact", p, false) {}

 private:
  enum class Phase { Settle, Bias };

  std::optional<std::string> onStart(MissionContext& ctx) override {
    phase_ = Phase::Settle;
    holdHere(ctx);
    return std::nullopt;
  }

  StepResult onTick(MissionContext& ctx) override {
    const double settle_s = params().real("settle_s");
    if (phase_ == Phase::Settle && elapsed_s(ctx) >= settle_s) {
      ctx.controller().beginBiasEstimation();
      phase_ = Phase::Bias;
    }
    if (phase_ == Phase::Bias && elapsed_s(ctx) >= settle_s + params().real("duration_s")) {
      ctx.controller().endBiasEstimation();
      ctx.controller().enableAdmittance(true);
      const Eigen::Vector3d b = ctx.controller().state().force_bias_world;
      ctx.event("bias", "force bias " + std::to_string(b.x()) + " " + std::to_string(b.y()) +
                            " " + std::to_string(b.z()) + " N");
      return StepResult::success();
    }
    return StepResult::running();
  }

  Phase phase_ = Phase::Settle;
};

}  // namespace

std::vector<ParamDecl> prepareContactParams() {
  return {
      ParamDecl::real("settle_s", 1.0, "s", "hover before the bias window (approach transient)", 0.0, 30.0),
      ParamDecl::real("duration_s", 2.0, "s", "bias averaging window", 0.1, 60.0),
      ParamDecl::real("timeout_s", 30.0, "s", "fails with timeout after this", 1.0, 600.0),
  };
}

std::unique_ptr<MissionStep> makePrepareContact(const ParamSet& p) {
  return std::make_unique<PrepareContact>(p);
}

}  // namespace aerondt::mission::detail
