// VehicleRuntime: the host side of a flight. Owns the clock, the multi-rate
// executor, the platform, the controller, the NDT sensor, the planner and the
// logs, and runs one MissionStep at a time to completion under a timeout and
// the mission's guards. The mission language (Sequence, ForEachTarget, ...)
// sits on top of it; a step only ever sees the MissionContext it implements.
//
// Tick order (base rate = platform update rate, e.g. 1 kHz):
//   platform.update -> controller.updateEstimator (100 Hz)
//   -> controller.updateReference (50 Hz) -> step.tick + guards (50 Hz)
//   -> controller.computeSetpoint + platform.command (200 Hz) -> flight log row
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/interfaces/mission_step.hpp"
#include "aerondt/interfaces/ndt_sensor.hpp"
#include "aerondt/interfaces/platform.hpp"
#include "aerondt/map/world_map.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace aerondt::mission {

namespace supervisor {
struct Fault;
}

struct RuntimeConfig {
  std::string out_dir;        ///< logs go here; empty = no files
  bool realtime = false;      ///< pace with the wall clock (hardware)
  unsigned seed = 1;
  /// flight.csv rows per second (200: the control rate, the full log). On the
  /// platform's tick grid (rounded to it; `aerondt run --log-rate` refuses a
  /// rate that is not on it, see checkLogRate). Only the log: the flight, the
  /// report and truth.csv are the same at any rate.
  double log_rate_hz = 200.0;
  double truth_rate_hz = 200.0; ///< truth.csv rows per second (simulation), whatever log_rate_hz
  bool log_compress = false;    ///< flight.csv.gz (gzip, streamed) instead of flight.csv
};

/// Ok if `log_rate_hz` is finite, > 0 and divides `platform_rate_hz` exactly
/// (the executor's tick grid); else InvalidInput naming the rate and listing
/// the valid ones, e.g. "log rate 7 Hz does not divide the platform's update
/// rate 1000 Hz; valid rates: 1000, 500, ..., 1 Hz".
[[nodiscard]] Status checkLogRate(double log_rate_hz, double platform_rate_hz);

/// Per-target figures the runtime gathers while steps run (report row).
struct TargetSummary {
  bool measured = false;
  double thickness_mm = 0.0;
  double quality = 0.0;
  double force_mean_n = 0.0;        ///< |f_est| along the normal during Measure
  double force_std_n = 0.0;
  double max_force_n = 0.0;
  double contact_yz_error_m = 0.0;  ///< probe tip vs target, tangent plane, odometry
  double good_stable_fraction = 0.0;
  double thickness_truth_mm = 0.0;  ///< simulation only, NaN otherwise
  double start_s = 0.0, end_s = 0.0;
};

/// State numbers logged in flight.csv (column `state`), after the paper's
/// Section "Inspection algorithm": 1 Idle, 2 Approach, 3 Prepare Contact,
/// 4 Move Forward, 5 Perform Measurement, 6 Detach; beyond the paper:
/// 7 Hover/Wait, 8 ReturnHome, 9 Land, 10 SafeStop (back-off).
enum class InspectionState : int {
  Idle = 1, Approach = 2, PrepareContact = 3, MoveForward = 4, Measure = 5, Detach = 6,
  Hover = 7, ReturnHome = 8, Land = 9, SafeStop = 10
};
/// Maps a step name sent as event("state", name) to its number; Idle if unknown.
[[nodiscard]] InspectionState inspectionStateFromName(const std::string& name);

/// A guard returns ok while it holds, and a non-ok Status (usually Aborted,
/// Timeout for a time budget) with the reason when breached (geofence,
/// clearance, force, budget).
using Guard = std::function<Status(const MissionContext&)>;

class VehicleRuntime : public MissionContext {
 public:
  /// Activates the components (in order platform, controller, NDT sensor,
  /// planner; deactivated in reverse by the destructor), gives the controller
  /// the vehicle, holds the current pose and opens the logs in cfg.out_dir:
  /// flight.csv (flight.csv.gz with cfg.log_compress), truth.csv (only if
  /// platform.groundTruth() exists) and events.jsonl. Throws if a log cannot
  /// be opened.
  VehicleRuntime(RuntimeConfig cfg, std::unique_ptr<Platform> platform,
                 std::unique_ptr<InteractionController> controller,
                 std::unique_ptr<NdtSensor> ndt, std::unique_ptr<ApproachPlanner> planner,
                 std::shared_ptr<const WorldMap> map);
  ~VehicleRuntime() override;
  VehicleRuntime(const VehicleRuntime&) = delete;
  VehicleRuntime& operator=(const VehicleRuntime&) = delete;

  /// Runs `step` until it succeeds, fails, times out (timeout_s) or a guard
  /// or `stop` fires; on timeout/guard/stop the step is halted. The failure's
  /// status: the step's own, Timeout, the guard's, Cancelled (stop) or
  /// Internal (the step threw).
  StepResult run(MissionStep& step, double timeout_s, const std::function<bool()>& stop = {});
  /// Lets time pass holding the current reference (hover).
  void idle(double duration_s);
  /// Between sorties, landed: motors off for pause_s (a simulated vehicle's
  /// battery is swapped meanwhile), then on again, holding where it sits.
  /// Unavailable on a real vehicle (the operator swaps the battery and
  /// resumes the survey) or a platform aerondt cannot disarm.
  Status serviceBreak(double pause_s);

  void addGuard(std::string name, Guard g);
  void setCurrentTarget(const Target* t);   ///< null between targets
  [[nodiscard]] TargetSummary takeTargetSummary();  ///< and reset for the next target

  /// Back off from any contact and hover: used on abort and Ctrl-C.
  void safeStop();
  /// Never throws: a log that cannot be written sets recordError().
  void flushLogs();

  /// Not ok once the safety supervisor (or a software fault) has ended the
  /// mission: the vehicle has flown the table's response (held, returned home
  /// on a planned path, or landed) and run() refuses every further step with
  /// this status (Aborted; Internal for a software fault).
  [[nodiscard]] Status missionStop() const;
  /// True once a fault of the contact itself (an oscillation or a runaway
  /// at the surface) has failed the current target and the survey goes on:
  /// the target is not tried again.
  [[nodiscard]] bool targetFaulted() const;
  /// Not ok once a log could not be written (full disk): the first failure.
  /// That log stopped, the others and the flight went on.
  [[nodiscard]] Status recordError() const;
  /// The mission's MaxForce, for the supervisor's sustained-overforce detector.
  void setForceLimit(double force_n);

  // Additions for tests, the runner and the metrics (not part of MissionContext).
  [[nodiscard]] const RuntimeConfig& config() const;
  /// Pose at construction: where ReturnHome goes.
  [[nodiscard]] const Pose& homePose() const;
  /// Inspection state number as in the paper (see stateId()), logged per row.
  [[nodiscard]] int stateId() const;
  /// Newest setpoint sent to the platform.
  [[nodiscard]] const Setpoint& lastSetpoint() const;
  [[nodiscard]] std::optional<GroundTruth> groundTruth() const;

  // MissionContext
  [[nodiscard]] double now_s() const override;
  [[nodiscard]] const Telemetry& telemetry() const override;
  [[nodiscard]] const VehicleInfo& vehicle() const override;
  Platform& platform() override;
  InteractionController& controller() override;
  NdtSensor* ndtSensor() override;
  ApproachPlanner* planner() override;
  [[nodiscard]] std::shared_ptr<const WorldMap> map() const override;
  [[nodiscard]] const Target* currentTarget() const override;
  bool refineTarget(const Target& sensed) override;
  [[nodiscard]] bool unloading() const override;
  std::map<std::string, ParamValue>& blackboard() override;
  void reportMeasurement(const NdtMeasurement& m) override;
  void event(const std::string& kind, const std::string& message) override;

 private:
  void stepTick();
  /// One row of flight.csv and/or truth.csv at t_s.
  void logRow(double t_s, bool flight, bool truth);
  void logRowUnguarded(double t_s, bool flight, bool truth);
  void eventUnguarded(const std::string& kind, const std::string& message);
  /// One base tick with the supervisor acting on what it found.
  void advance();
  void superviseTick(double t_s);
  void respond(const supervisor::Fault& f);
  /// A contact fault the survey may go on after (see the definition).
  bool surveyGoesOn(const supervisor::Fault& f);
  void unloadProbe();
  void resetHome();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerondt::mission
