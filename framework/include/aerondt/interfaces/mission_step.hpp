// MissionStep: a mission element contributed by the host or a plugin. The
// mission engine creates one per XML element occurrence (attributes validated
// against the declared parameters), calls start() once, then tick() at the
// reference rate until it returns Success or Failure, or halt() if a guard,
// timeout or the user stops it.
#pragma once

#include "aerondt/core/params.hpp"
#include "aerondt/core/status.hpp"
#include "aerondt/core/types.hpp"

#include <map>
#include <memory>
#include <string>

namespace aerondt {

class Platform;
class InteractionController;
class NdtSensor;
class ApproachPlanner;
struct WorldMap;
struct NdtMeasurement;

/// A behaviour-tree tick state: a step is still running, or has finished one
/// way or the other. Kept beside the Status because "not finished yet" is no
/// outcome.
enum class StepState { Running, Success, Failure };

struct StepResult {
  StepState state = StepState::Running;
  /// Ok unless state is Failure; then the code and the reason. A step's own
  /// failure is Aborted (or any code the step chooses), its reason starting
  /// with the step's failure code ("no_contact: ...", see
  /// mission/builtin_steps.hpp); the runtime adds Timeout (timeout_s),
  /// Cancelled (stop), Internal (the step threw) and the code of a breached guard.
  Status status;

  static StepResult running() { return {}; }
  static StepResult success() { return {StepState::Success, {}}; }
  /// `why` must not be ok (an ok one becomes Internal: a failure needs a reason).
  static StepResult failure(Status why) {
    if (why.ok()) why = Status::internal("step failed without a reason");
    return {StepState::Failure, std::move(why)};
  }
  /// A step's own failure (code Aborted), e.g. failure("no_contact: ...").
  static StepResult failure(std::string why) { return failure(Status::aborted(std::move(why))); }
};

/// What a step may use. Implemented by the host's mission runtime.
class MissionContext {
 public:
  virtual ~MissionContext() = default;
  [[nodiscard]] virtual double now_s() const = 0;
  [[nodiscard]] virtual const Telemetry& telemetry() const = 0;
  [[nodiscard]] virtual const VehicleInfo& vehicle() const = 0;
  virtual Platform& platform() = 0;
  virtual InteractionController& controller() = 0;
  virtual NdtSensor* ndtSensor() = 0;          ///< null if the mission has none
  virtual ApproachPlanner* planner() = 0;      ///< null if the mission has none
  [[nodiscard]] virtual std::shared_ptr<const WorldMap> map() const = 0;
  [[nodiscard]] virtual const Target* currentTarget() const = 0;  ///< inside ForEachTarget
  /// The current target as the vehicle's own sensors found the surface
  /// (surface-relative contact: PrepareContact's range fit): later steps, the
  /// supervisor and the contact metrics use it; the report keeps the planned
  /// target and records the correction. False when there is no current target.
  virtual bool refineTarget(const Target& /*sensed*/) { return false; }
  /// True while the runtime unloads the probe after a runaway about it
  /// (the safety supervisor's ContactRunaway): a step that backs off then
  /// flies straight out along the normal, never the detach twist, which
  /// swings the body about the tip it just let go.
  [[nodiscard]] virtual bool unloading() const { return false; }
  /// Shared values between steps of one target (e.g. "contact_point").
  virtual std::map<std::string, ParamValue>& blackboard() = 0;
  /// Report a measurement for the current target's report row.
  virtual void reportMeasurement(const NdtMeasurement& m) = 0;
  /// Event log entry (JSON lines), e.g. ("state", "MoveForward").
  virtual void event(const std::string& kind, const std::string& message) = 0;
};

class MissionStep {
 public:
  virtual ~MissionStep() = default;
  virtual void start(MissionContext& ctx) = 0;
  /// <= 1 ms, never throws; outcomes are values.
  [[nodiscard]] virtual StepResult tick(MissionContext& ctx) = 0;
  /// Stop now and leave the vehicle safe (hold / back off).
  virtual void halt(MissionContext& /*ctx*/) {}
};

}  // namespace aerondt
