// Builds a VehicleRuntime on the simulator with the real contact controller
// and UT sensor, creates the built-in steps from the Registry by element name
// (as the mission language does, but without XML) and runs the paper's
// single-point inspection: Approach, PrepareContact, MoveForward, Measure,
// Detach, stopping at the first failure like a Sequence.
#pragma once

#include "aerondt/interfaces/mission_step.hpp"
#include "aerondt/mission/metrics.hpp"
#include "aerondt/mission/vehicle_runtime.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace aerondt::sim {
class World;
}

namespace aerondt::test {

struct ScenarioOptions {
  std::string name = "paper";             ///< output folder name under the test tmp dir
  std::string world = "paper_duct";
  std::string target_id = "duct_a";       ///< inspection_point of the world
  unsigned seed = 1;
  std::string controller = "admittance";  ///< or "pd_baseline"
  ParamSet controller_params;             ///< overrides of its parameters
  /// Edits of the loaded world (remove the wall, make it non-magnetic, ...).
  std::function<void(sim::World&)> edit_world;
  /// Step attribute overrides: element -> name -> value.
  std::map<std::string, std::map<std::string, ParamValue>> step_params;
  bool detach = true;
  /// Added to the target position: a map error (the surface is not where
  /// the target says).
  Eigen::Vector3d target_offset = Eigen::Vector3d::Zero();
};

struct StepRecord {
  std::string element;
  StepResult result;
  double t_end_s = 0.0;
};

struct ScenarioResult {
  std::string out_dir;
  std::vector<StepRecord> steps;
  mission::TargetSummary summary;
  mission::ExperimentMetrics metrics;
  double cpu_s = 0.0;              ///< process CPU time of the run
  double sim_s = 0.0;              ///< simulated time
  GroundTruth final_truth;
  Pose final_pose;
  Target target;
  double max_truth_force_n = 0.0;  ///< over the whole run
  bool cage_collision = false;     ///< any cage contact during the run
  [[nodiscard]] bool allSucceeded() const;
  [[nodiscard]] const StepRecord* failed() const;  ///< first failure or null
  /// Probe tip (truth) distance from the true surface plane at the end.
  double final_tip_distance_m = 0.0;
  std::vector<std::string> events;  ///< kind: message, in order
};

[[nodiscard]] ScenarioResult runInspection(const ScenarioOptions& opt);

/// Steps, key metrics and events, for test output.
[[nodiscard]] std::string describe(const ScenarioResult& r);
/// True if any event "kind: message" contains `text`.
[[nodiscard]] bool hasEvent(const ScenarioResult& r, const std::string& text);

/// Output directory for a test (under the build tree, cleaned first).
[[nodiscard]] std::string testOutDir(const std::string& name);

}  // namespace aerondt::test
