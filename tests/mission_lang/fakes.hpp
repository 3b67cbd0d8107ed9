// Test doubles for the mission language: fake components and steps in a test
// Registry, and a StepRuntime on a simulated clock (50 Hz ticks, as the
// VehicleRuntime runs steps), so tree semantics are tested without a simulator.
#pragma once

#include "aerondt/core/clock.hpp"
#include "aerondt/mission/step_runtime.hpp"
#include "aerondt/plugin/registry.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace aerondt::mission::testing {

/// Counters the fake steps and runtime share with a test.
struct World {
  SimClock clock;
  Telemetry telemetry;
  VehicleInfo vehicle;
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();
  std::map<std::string, int> starts;            ///< step element -> start() calls
  std::map<std::string, int> fail_counter;      ///< FailTimes key -> failures so far
  std::vector<std::string> flown_targets;       ///< ids, in the order they became current
  std::vector<std::string> log;                 ///< "step:<name>", "halt:<name>", "safe_stop"...
  int safe_stops = 0;
  double battery_drain_per_s = 0.0;
  ApproachPlanner* planner = nullptr;           ///< what the runtime offers (MinClearance)
};

/// Registry with fake components of every kind and the test steps:
///   TestStep  duration_s, outcome (succeed|fail), timeout_s
///   FailTimes key, failures, duration_s   (fails the first `failures` starts per key)
///   TestMeasure thickness_mm, duration_s   (reports a measurement)
///   TestMove  velocity (vec3 m/s), duration_s
///   TestPush  force_n, duration_s          (sets the controller's force estimate)
///   Approach  duration_s, outcome          (an approach that may fail: "unreachable")
///   ReturnHome, Land                       (succeed after 1 s)
/// A planner whose clearance is the distance to a wall at x = wall_x; it
/// plans nothing.
[[nodiscard]] std::unique_ptr<ApproachPlanner> makeWallPlanner(double wall_x);
void addFakes(plugin::Registry& reg, World& world);

class FakeRuntime final : public StepRuntime, public MissionContext {
 public:
  explicit FakeRuntime(World& w);
  ~FakeRuntime() override;

  // StepRuntime
  MissionContext& context() override { return *this; }
  StepResult run(MissionStep& step, double timeout_s, const std::function<bool()>& stop) override;
  void idle(double duration_s) override;
  void addGuard(std::string name, Guard g) override { guards_.emplace_back(std::move(name), std::move(g)); }
  void setCurrentTarget(const Target* t) override;
  TargetSummary takeTargetSummary() override;
  void safeStop() override;
  void flushLogs() override {}
  bool simulated() const override { return true; }

  // MissionContext
  double now_s() const override { return w_.clock.now_s(); }
  const Telemetry& telemetry() const override { return w_.telemetry; }
  const VehicleInfo& vehicle() const override { return w_.vehicle; }
  Platform& platform() override;
  InteractionController& controller() override;
  NdtSensor* ndtSensor() override { return nullptr; }
  ApproachPlanner* planner() override { return w_.planner; }
  std::shared_ptr<const WorldMap> map() const override { return nullptr; }
  const Target* currentTarget() const override { return target_; }
  std::map<std::string, ParamValue>& blackboard() override { return blackboard_; }
  void reportMeasurement(const NdtMeasurement& m) override;
  void event(const std::string& kind, const std::string& message) override;

  std::vector<std::pair<std::string, std::string>> events;

 private:
  void advance(double dt);
  World& w_;
  const Target* target_ = nullptr;
  std::map<std::string, ParamValue> blackboard_;
  std::vector<std::pair<std::string, Guard>> guards_;
  TargetSummary summary_;
  struct Components;
  std::unique_ptr<Components> components_;
};

/// Writes `text` to `dir/name` (creating dir) and returns the path.
std::string writeFile(const std::string& dir, const std::string& name, const std::string& text);
/// A fresh empty folder under the test temp dir.
std::string freshDir(const std::string& name);

}  // namespace aerondt::mission::testing
