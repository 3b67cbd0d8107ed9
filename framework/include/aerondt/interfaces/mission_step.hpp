// MissionStep: a mission element contributed by the host or a plugin. The
// mission engine creates one per XML element occurrence (attributes validated
// against the declared parameters), calls start() once, then tick() at the
// reference rate until it returns Success or Failure, or halt() if a guard,
// timeout or the user stops it.
#pragma once

#include "aerondt/core/params.hpp"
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

enum class StepStatus { Running, Success, Failure };

struct StepResult {
  StepStatus status = StepStatus::Running;
  std::string reason;  ///< required on Failure
  static StepResult running() { return {}; }
  static StepResult success() { return {StepStatus::Success, {}}; }
  static StepResult failure(std::string why) { return {StepStatus::Failure, std::move(why)}; }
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
