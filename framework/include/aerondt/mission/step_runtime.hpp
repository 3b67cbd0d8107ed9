// The narrow runtime the mission runner needs: run one step to completion,
// hover, guards, per-target summaries, safe stop. VehicleRuntime provides it
// through VehicleRuntimeAdapter; tests provide a fake on a simulated clock, so
// tree execution, reports and resume are testable without the simulator.
#pragma once

#include "aerondt/interfaces/mission_step.hpp"
#include "aerondt/mission/vehicle_runtime.hpp"

#include <functional>
#include <string>

namespace aerondt::mission {

class StepRuntime {
 public:
  virtual ~StepRuntime() = default;
  virtual MissionContext& context() = 0;
  /// Runs `step` (start, then ticks) until success, failure, timeout_s, a
  /// guard or `stop`; halts it on timeout, guard or stop.
  virtual StepResult run(MissionStep& step, double timeout_s,
                         const std::function<bool()>& stop) = 0;
  virtual void idle(double duration_s) = 0;
  virtual void addGuard(std::string name, Guard g) = 0;
  virtual void setCurrentTarget(const Target* t) = 0;
  [[nodiscard]] virtual TargetSummary takeTargetSummary() = 0;
  virtual void safeStop() = 0;
  virtual void flushLogs() = 0;
  /// Simulator ground truth available (report's thickness_truth_mm).
  [[nodiscard]] virtual bool simulated() const = 0;
  /// Not ok once the safety supervisor ended the mission (VehicleRuntime::missionStop).
  [[nodiscard]] virtual Status missionStop() const { return {}; }
  /// True once a contact fault failed the current target and the survey goes
  /// on (VehicleRuntime::targetFaulted): no further attempt at it.
  [[nodiscard]] virtual bool targetFaulted() const { return false; }
  /// Not ok once a log could not be written.
  [[nodiscard]] virtual Status recordError() const { return {}; }
  /// The mission's MaxForce, for the supervisor.
  virtual void setForceLimit(double /*force_n*/) {}
  /// Between sorties, landed (VehicleRuntime::serviceBreak): motors off,
  /// battery swapped, motors on. Unavailable: the operator has to.
  virtual Status serviceBreak(double /*pause_s*/) {
    return Status::unavailable("this runtime cannot swap the battery");
  }
};

/// StepRuntime over a VehicleRuntime (which it does not own). Header-only, so
/// only code that flies a vehicle links against the VehicleRuntime.
class VehicleRuntimeAdapter final : public StepRuntime {
 public:
  explicit VehicleRuntimeAdapter(VehicleRuntime& rt) : rt_(rt) {}
  MissionContext& context() override { return rt_; }
  StepResult run(MissionStep& step, double timeout_s,
                 const std::function<bool()>& stop) override {
    return rt_.run(step, timeout_s, stop);
  }
  void idle(double duration_s) override { rt_.idle(duration_s); }
  void addGuard(std::string name, Guard g) override { rt_.addGuard(std::move(name), std::move(g)); }
  void setCurrentTarget(const Target* t) override { rt_.setCurrentTarget(t); }
  [[nodiscard]] TargetSummary takeTargetSummary() override { return rt_.takeTargetSummary(); }
  void safeStop() override { rt_.safeStop(); }
  void flushLogs() override { rt_.flushLogs(); }
  [[nodiscard]] bool simulated() const override { return rt_.vehicle().simulated; }
  [[nodiscard]] Status missionStop() const override { return rt_.missionStop(); }
  [[nodiscard]] bool targetFaulted() const override { return rt_.targetFaulted(); }
  [[nodiscard]] Status recordError() const override { return rt_.recordError(); }
  void setForceLimit(double force_n) override { rt_.setForceLimit(force_n); }
  Status serviceBreak(double pause_s) override { return rt_.serviceBreak(pause_s); }

 private:
  VehicleRuntime& rt_;
};

}  // namespace aerondt::mission
