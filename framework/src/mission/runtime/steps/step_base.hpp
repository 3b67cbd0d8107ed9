// Common machinery of the built-in steps: the state event on start, the step's
// own timeout with its defined failure reason, and the back-off phase that a
// failing contact step flies before it reports (so the vehicle always ends at
// the standoff, never pushing blindly).
#pragma once

#include "aerondt/core/params.hpp"
#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/interfaces/mission_step.hpp"

#include "../maneuvers.hpp"

#include <optional>
#include <string>

namespace aerondt::mission::detail {

class StepBase : public MissionStep {
 public:
  void start(MissionContext& ctx) final;
  [[nodiscard]] StepResult tick(MissionContext& ctx) final;
  void halt(MissionContext& ctx) override;

 protected:
  /// `contact`: the step may touch the surface, so it backs off on failure.
  StepBase(std::string name, const ParamSet& p, bool contact);

  /// Returns a failure reason to fail right away, or nullopt.
  virtual std::optional<std::string> onStart(MissionContext& ctx) = 0;
  virtual StepResult onTick(MissionContext& ctx) = 0;
  /// Reason and back-off style when the step's own timeout_s expires.
  [[nodiscard]] virtual std::string timeoutReason() const { return "timeout"; }
  [[nodiscard]] virtual bool twistOnFailure() const { return contact_; }

  /// Fails: a contact step with a target first backs off to the standoff
  /// (with the detach twist if `twist`), then reports `reason`.
  StepResult fail(MissionContext& ctx, const std::string& reason, bool twist);
  StepResult fail(MissionContext& ctx, const std::string& reason) {
    return fail(ctx, reason, twistOnFailure());
  }

  [[nodiscard]] double elapsed_s(const MissionContext& ctx) const { return ctx.now_s() - t0_s_; }
  [[nodiscard]] const Target* target() const { return target_ ? &*target_ : nullptr; }
  [[nodiscard]] const ParamSet& params() const { return params_; }

  double standoff_m_ = 0.5;

 private:
  std::string name_;
  ParamSet params_;
  bool contact_;
  double timeout_s_;
  double t0_s_ = 0.0;
  std::optional<Target> target_;
  std::optional<std::string> start_failure_;
  // back-off phase
  bool backing_off_ = false;
  ReleaseWatch release_;  ///< straight out once a twisted back-off has freed the probe
  double backoff_start_s_ = 0.0;
  std::string pending_reason_;
};

}  // namespace aerondt::mission::detail
