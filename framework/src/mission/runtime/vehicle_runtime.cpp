// VehicleRuntime: wires platform, controller, steps and logs on the executor.
// Module order within a base tick (documented in vehicle_runtime.hpp):
//   platform (base rate) -> estimator -> reference -> step + guards (50 Hz)
//   -> control (setpoint to the platform) -> log.
#include "aerondt/mission/vehicle_runtime.hpp"

#include "aerondt/core/clock.hpp"
#include "aerondt/core/error.hpp"
#include "aerondt/log/flight_log.hpp"
#include "aerondt/mission/builtin_steps.hpp"
#include "aerondt/runtime/executor.hpp"

#include "flight_recorder.hpp"
#include "maneuvers.hpp"
#include "supervisor/release_ladder.hpp"
#include "supervisor/response_table.hpp"
#include "supervisor/safe_ending.hpp"
#include "supervisor/supervisor.hpp"
#include "target_stats.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <utility>

namespace aerondt::mission {

InspectionState inspectionStateFromName(const std::string& name) {
  static const std::map<std::string, InspectionState> k{
      {"Idle", InspectionState::Idle},
      {"Approach", InspectionState::Approach},
      {"PrepareContact", InspectionState::PrepareContact},
      {"MoveForward", InspectionState::MoveForward},
      {"Contact", InspectionState::MoveForward},
      {"Measure", InspectionState::Measure},
      {"Detach", InspectionState::Detach},
      {"Hover", InspectionState::Hover},
      {"Wait", InspectionState::Hover},
      {"ReturnHome", InspectionState::ReturnHome},
      {"Land", InspectionState::Land},
      {"SafeStop", InspectionState::SafeStop},
  };
  auto it = k.find(name);
  return it == k.end() ? InspectionState::Idle : it->second;
}

Status checkLogRate(double log_rate_hz, double platform_rate_hz) {
  // The executor's test (executor.cpp): an integer divider within 1e-9.
  const auto divides = [platform_rate_hz](double hz) {
    const double ratio = platform_rate_hz / hz;
    const double divider = std::round(ratio);
    return divider >= 1.0 && std::abs(ratio - divider) <= 1e-9 * ratio;
  };
  if (std::isfinite(log_rate_hz) && log_rate_hz > 0.0 && std::isfinite(platform_rate_hz) &&
      platform_rate_hz > 0.0 && divides(log_rate_hz)) {
    return Status::success();
  }
  // The whole rates that divide it (a 1 kHz simulator: 1000, 500, 250, 200, ..., 1),
  // else the first dividers' rates.
  std::vector<std::string> valid;
  if (std::isfinite(platform_rate_hz) && platform_rate_hz > 0.0) {
    for (double k = 1.0; k <= platform_rate_hz && valid.size() < 64; k += 1.0) {
      const double hz = platform_rate_hz / k;
      if (std::abs(hz - std::round(hz)) <= 1e-9 * hz) valid.push_back(fmt::format("{:g}", hz));
    }
    for (int k = 1; valid.empty() && k <= 8; ++k) valid.push_back(fmt::format("{:g}", platform_rate_hz / k));
  }
  const std::string rate = fmt::format("{:g}", log_rate_hz);
  if (!std::isfinite(log_rate_hz) || log_rate_hz <= 0.0) {
    return Status::invalidInput(fmt::format("log rate {} Hz is not a positive finite number of rows per second; "
                                            "valid rates (dividing the platform's update rate {:g} Hz): {} Hz",
                                            rate, platform_rate_hz, fmt::join(valid, ", ")));
  }
  return Status::invalidInput(fmt::format("log rate {} Hz does not divide the platform's update rate {:g} Hz; "
                                          "valid rates: {} Hz",
                                          rate, platform_rate_hz, fmt::join(valid, ", ")));
}

namespace {
constexpr double kStepRate_hz = 50.0;
/// How long the force feedback stays dropped after a runaway about the
/// pinned probe (supervisor/contact_runaway_detector.hpp): the vehicle is
/// pushed clear of the surface within it.
constexpr double kRunawayUnload_s = 0.5;
/// Contact faults (oscillation or runaway at the surface) a flight goes on
/// after; the next one ends the mission.
constexpr int kContactFaultsPerFlight = 2;
/// Hold after such a fault's back-off that must pass without a fault.
constexpr double kSteadyHoldS = 2.0;
/// ... and where it holds: far enough out that the position loop asks for a
/// brisk move away (kp 6: 3 m/s^2). At 0.25 m (1.5 m/s^2) 3 of the 28
/// runaways of 1200 envelope runs still met the wall with the cage, at 0.5 m
/// none.
constexpr double kRunawayBack_m = 0.5;
/// Bound on flying out a halted step's back-off (see step_base.cpp).
constexpr double kFlyOut_s = 20.0;
/// What pulling on a probe the hood holds looks like to the supervisor: the
/// body left behind its reference (tracking) and the estimate jolted
/// (collision). The release ladder deals with the cause.
bool holdSymptom(const supervisor::Fault& f) {
  return f.detector == supervisor::Detector::Tracking ||
         f.detector == supervisor::Detector::Collision;
}

/// Rate on the base grid closest to `want_hz` (the executor needs exact dividers).
double onGrid(double base_hz, double want_hz) {
  const double div = std::max(1.0, std::round(base_hz / std::max(want_hz, 1e-9)));
  return base_hz / div;
}

bool flagOf(const std::map<std::string, ParamValue>& b, const char* key) {
  auto it = b.find(key);
  return it != b.end() && std::holds_alternative<bool>(it->second) && std::get<bool>(it->second);
}
double realOf(const std::map<std::string, ParamValue>& b, const char* key, double def) {
  auto it = b.find(key);
  return it != b.end() && std::holds_alternative<double>(it->second) ? std::get<double>(it->second)
                                                                      : def;
}
std::int64_t intOf(const std::map<std::string, ParamValue>& b, const char* key) {
  auto it = b.find(key);
  return it != b.end() && std::holds_alternative<std::int64_t>(it->second)
             ? std::get<std::int64_t>(it->second)
             : 0;
}
}  // namespace

struct VehicleRuntime::Impl {
  RuntimeConfig cfg;
  std::unique_ptr<Platform> platform;
  std::unique_ptr<InteractionController> controller;
  std::unique_ptr<NdtSensor> ndt;
  std::unique_ptr<ApproachPlanner> planner;
  std::shared_ptr<const WorldMap> map;

  std::unique_ptr<SimClock> sim_clock;
  std::unique_ptr<WallClock> wall_clock;
  std::unique_ptr<Executor> exec;
  std::unique_ptr<EventLog> events;
  std::unique_ptr<detail::FlightRecorder> recorder;

  VehicleInfo info;
  Pose home;
  Setpoint setpoint;
  std::map<std::string, ParamValue> blackboard;
  std::optional<Target> target;
  std::optional<Target> last_target;  ///< the target just left (the probe may still hang on it)
  int target_index = -1;
  detail::TargetStats stats;
  std::int64_t ndt_seq_seen = 0;

  InspectionState state = InspectionState::Idle;
  std::string state_name = "Idle";
  MissionStep* active = nullptr;
  StepResult result;
  bool halt_needed = false;
  std::vector<std::pair<std::string, Guard>> guards;

  // Safety supervisor (supervisor/response_table.hpp has the table).
  std::unique_ptr<supervisor::Supervisor> sup;
  /// Gain check (issue 17): while Table I's gains fly free of the surface
  /// (PrepareContact, MoveForward 5 cm off the surface; transit is on the robust
  /// gains), the oscillation pattern is watched far below the safety threshold; a vehicle whose
  /// position loop starts to ring on them (an inner loop slower or later
  /// than the gains allow) keeps the robust gains for the rest of the flight.
  std::unique_ptr<supervisor::OscillationDetector> gain_check;
  std::optional<supervisor::Fault> fault;     ///< detected, not yet acted upon
  std::optional<supervisor::Fault> in_step;   ///< aborted the running step; acted upon after its halt
  bool acting = false;                        ///< a response is being flown
  double unload_until_s = -1.0;               ///< force feedback dropped until then (ContactRunaway)
  bool robust_mode = false;                   ///< the controller flies its robust fallback (latched by the supervisor)
  bool transit_gains = false;                 ///< in transit (Approach, Hover, ReturnHome, Land, Idle)
  bool disarmed = false;                      ///< landed by a safe ending, motors off
  bool probe_held = false;                    ///< the release ladder did not free the probe
  bool backing_off = false;                   ///< the step flies its own back-off
  int contact_faults = 0;                     ///< contact faults the survey went on after
  bool target_faulted = false;                ///< the current target ended in one
  /// Between steps: no phase, no step back-off.
  void toIdle() {
    state = InspectionState::Idle;
    state_name = "Idle";
    backing_off = false;
  }
  Status mission_stop;                        ///< not ok: the mission must end (no more steps)
  Status record_error;                        ///< not ok: a log could not be written
  double force_limit_n = 8.0;

  /// The target the probe may be on: the current one, or between targets the
  /// one just left (the probe may still hang on it).
  [[nodiscard]] const Target* supervisedTarget() const {
    return target ? &*target : (last_target ? &*last_target : nullptr);
  }

  [[nodiscard]] double now() const {
    return sim_clock ? sim_clock->now_s() : wall_clock->now_s();
  }

  /// A log that cannot be written never stops the flight: the first failure
  /// is kept (exit code 4 at the end) and logging goes on where it can.
  void recordFailure(const std::string& why) {
    if (record_error.ok()) record_error = Status::ioError(why);
  }
  void writeEvent(const std::string& kind, const std::string& message, const std::string& extra = {}) {
    if (!events) return;
    try {
      if (extra.empty()) events->write(now(), kind, message);
      else events->writeJson(now(), kind, message, extra);
    } catch (const std::exception& e) {
      recordFailure(std::string("event log: ") + e.what());
    }
  }
  /// Hands a failure of flight.csv or truth.csv over (the other log goes on).
  void takeRecorderError() {
    const std::string why = recorder->takeError();
    if (why.empty()) return;
    recordFailure(why);
    writeEvent("warning", "logging stopped: " + why);
  }
};

VehicleRuntime::VehicleRuntime(RuntimeConfig cfg, std::unique_ptr<Platform> platform,
                               std::unique_ptr<InteractionController> controller,
                               std::unique_ptr<NdtSensor> ndt,
                               std::unique_ptr<ApproachPlanner> planner,
                               std::shared_ptr<const WorldMap> map)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  AERONDT_THROW_UNLESS(platform != nullptr, "VehicleRuntime needs a platform");
  AERONDT_THROW_UNLESS(controller != nullptr, "VehicleRuntime needs a controller");
  I.cfg = std::move(cfg);
  I.platform = std::move(platform);
  I.controller = std::move(controller);
  I.ndt = std::move(ndt);
  I.planner = std::move(planner);
  I.map = std::move(map);

  const double base_hz = I.platform->update_rate_hz();
  AERONDT_THROW_UNLESS(std::isfinite(base_hz) && base_hz > 0.0, "platform update rate", base_hz);
  const Clock* clock = nullptr;
  if (I.cfg.realtime) {
    I.wall_clock = std::make_unique<WallClock>();
    I.exec = std::make_unique<Executor>(base_hz, *I.wall_clock);
    clock = I.wall_clock.get();
  } else {
    I.sim_clock = std::make_unique<SimClock>(0.0);
    I.exec = std::make_unique<Executor>(base_hz, *I.sim_clock);
    clock = I.sim_clock.get();
  }

  if (!I.cfg.out_dir.empty()) {
    std::filesystem::create_directories(I.cfg.out_dir);
    I.events = std::make_unique<EventLog>(I.cfg.out_dir + "/events.jsonl");
  }

  const ComponentContext cctx{clock, I.events.get(), I.cfg.seed};
  I.platform->activate(cctx);
  I.controller->activate(cctx);
  if (I.ndt) I.ndt->activate(cctx);
  if (I.planner) I.planner->activate(cctx);
  if (I.planner && I.map) I.planner->setMap(I.map);

  I.info = I.platform->info();
  I.controller->setVehicle(I.info);
  I.platform->update(I.now());
  I.home = I.platform->telemetry().pose;
  ReferenceState hold;
  hold.position = I.home.position;
  hold.yaw_rad = I.home.yaw_rad();
  I.controller->hold(hold);

  if (!I.cfg.out_dir.empty()) {
    I.recorder = std::make_unique<detail::FlightRecorder>(
        I.cfg.out_dir, I.platform->groundTruth().has_value(), I.cfg.log_compress);
  }

  // --- the tick order -------------------------------------------------------
  Impl* ip = impl_.get();
  I.exec->add("platform", base_hz, [ip](double t) { ip->platform->update(t); });
  const ControllerRates rates = I.controller->rates();
  I.exec->add("estimator", onGrid(base_hz, rates.estimator_hz),
              [ip](double) { ip->controller->updateEstimator(ip->platform->telemetry()); });
  I.exec->add("reference", onGrid(base_hz, rates.reference_hz),
              [ip](double t) { ip->controller->updateReference(t); });
  I.exec->add("step", onGrid(base_hz, kStepRate_hz), [this](double) { stepTick(); });
  I.exec->add("control", onGrid(base_hz, rates.control_hz), [ip](double t) {
    ip->setpoint = ip->controller->computeSetpoint(ip->platform->telemetry());
    ip->setpoint.t_s = t;
    ip->platform->command(ip->setpoint);
  });
  I.sup = std::make_unique<supervisor::Supervisor>(I.info);
  I.gain_check = std::make_unique<supervisor::OscillationDetector>(
      I.info.max_tilt_rad, supervisor::OscillationDetector::Thresholds::early());
  I.exec->add("supervisor", onGrid(base_hz, rates.control_hz), [this](double t) { superviseTick(t); });
  if (I.recorder) {
    // flight.csv at its rate, truth.csv at its own: one task when they are
    // the same (the default), else the flight log's task then truth's.
    const double flight_hz = onGrid(base_hz, I.cfg.log_rate_hz);
    const double truth_hz = onGrid(base_hz, I.cfg.truth_rate_hz);
    if (flight_hz == truth_hz) {
      I.exec->add("log", flight_hz, [this](double t) { logRow(t, true, true); });
    } else {
      I.exec->add("log", flight_hz, [this](double t) { logRow(t, true, false); });
      I.exec->add("truth_log", truth_hz, [this](double t) { logRow(t, false, true); });
    }
  }

  nlohmann::json start{{"seed", I.cfg.seed},
                       {"realtime", I.cfg.realtime},
                       {"platform_rate_hz", base_hz},
                       {"vehicle", I.info.name},
                       {"simulated", I.info.simulated},
                       {"order", I.exec->order()}};
  I.writeEvent("start", "runtime started", start.dump());
  resetHome();
}

VehicleRuntime::~VehicleRuntime() {
  Impl& I = *impl_;
  try {
    flushLogs();
  } catch (...) {
  }
  if (I.planner) I.planner->deactivate();
  if (I.ndt) I.ndt->deactivate();
  I.controller->deactivate();
  I.platform->deactivate();
}

void VehicleRuntime::resetHome() {
  Impl& I = *impl_;
  I.blackboard[bb::kHomePosition] = I.home.position;
  I.blackboard[bb::kHomeYawRad] = I.home.yaw_rad();
}

void VehicleRuntime::stepTick() {
  Impl& I = *impl_;
  if (I.target) {
    const Telemetry& tel = I.platform->telemetry();
    const Eigen::Vector3d tip = detail::tipFromPose(tel.pose, I.info);
    const Eigen::Vector3d f = I.controller->state().force_estimate_world;
    const auto gt = I.platform->groundTruth();
    I.stats.sample(I.state == InspectionState::Measure, f.dot(I.target->normal.normalized()),
                   f.norm(), detail::tangentError(*I.target, tip), gt ? &*gt : nullptr);
  }
  if (!I.active || I.result.state != StepState::Running) return;
  try {
    I.result = I.active->tick(*this);
  } catch (const std::exception& e) {
    I.result = StepResult::failure(Status::internal(std::string("exception: ") + e.what()));
    I.halt_needed = true;
    if (!I.in_step) I.in_step = supervisor::Fault{supervisor::Detector::Software,
                                                 std::string("step threw: ") + e.what(), I.now()};
  }
  // NDT readings the step published this tick count for the report row.
  const std::int64_t seq = intOf(I.blackboard, bb::kNdtSeq);
  if (seq != I.ndt_seq_seen) {
    I.ndt_seq_seen = seq;
    if (I.state == InspectionState::Measure) I.stats.ndtReading(flagOf(I.blackboard, bb::kNdtGoodStable));
  }
  if (I.result.state != StepState::Running) return;
  for (const auto& [name, guard] : I.guards) {
    Status why;
    try {
      why = guard(*this);
    } catch (const std::exception& e) {
      why = Status::internal(std::string("guard threw: ") + e.what());
    }
    if (!why.ok()) {
      I.result = StepResult::failure(Status(why.code(), "guard " + name + ": " + why.reason()));
      I.halt_needed = true;
      break;
    }
  }
}

void VehicleRuntime::logRow(double t, bool flight, bool truth) {
  Impl& I = *impl_;
  logRowUnguarded(t, flight, truth);  // the recorder never throws: a failed log stops alone
  I.takeRecorderError();
}

void VehicleRuntime::logRowUnguarded(double t, bool flight, bool truth) {
  Impl& I = *impl_;
  if (!flight) {
    if (auto gt = I.platform->groundTruth()) I.recorder->truth(t, static_cast<int>(I.state), *gt);
    return;
  }
  const Telemetry& tel = I.platform->telemetry();
  detail::FlightSample s;
  s.state = static_cast<int>(I.state);
  s.target_index = I.target ? I.target_index : -1;
  s.tel = &tel;
  s.ctrl = &I.controller->state();
  s.setpoint = &I.setpoint;
  s.tip_world = detail::tipFromPose(tel.pose, I.info);
  s.force_normal_n = I.target ? s.ctrl->force_estimate_world.dot(I.target->normal.normalized())
                              : std::numeric_limits<double>::quiet_NaN();
  s.ndt_valid = flagOf(I.blackboard, bb::kNdtValid);
  s.ndt_good_stable = flagOf(I.blackboard, bb::kNdtGoodStable);
  s.ndt_thickness_mm = realOf(I.blackboard, bb::kNdtThicknessMm, 0.0);
  I.recorder->flight(t, s);
  if (!truth) return;
  if (auto gt = I.platform->groundTruth()) I.recorder->truth(t, s.state, *gt);
}

StepResult VehicleRuntime::run(MissionStep& step, double timeout_s,
                               const std::function<bool()>& stop) {
  Impl& I = *impl_;
  if (I.blackboard.count(bb::kHomePosition) == 0) resetHome();
  if (!I.mission_stop.ok()) return StepResult::failure(I.mission_stop);
  I.active = &step;
  I.result = StepResult::running();
  I.halt_needed = false;
  const double t_start = I.now();
  bool started = true;
  try {
    step.start(*this);
  } catch (const std::exception& e) {
    // A software fault like a throw from tick(); the step never ran, so its
    // halt has nothing to undo: the runtime backs off itself (below).
    I.result =
        StepResult::failure(Status::internal(std::string("exception in start: ") + e.what()));
    started = false;
    I.in_step = supervisor::Fault{supervisor::Detector::Software,
                                  std::string("step threw in start: ") + e.what(), I.now()};
  }
  const std::string name = I.state_name;
  const double t_end = timeout_s > 0.0 ? t_start + timeout_s : std::numeric_limits<double>::infinity();
  while (I.result.state == StepState::Running) {
    if (stop && stop()) {
      I.result = StepResult::failure(Status::cancelled("stopped"));
      I.halt_needed = true;
      break;
    }
    if (I.now() >= t_end) {
      I.result = StepResult::failure(
          Status::timeout("timeout: " + name + " exceeded " + std::to_string(timeout_s) + " s"));
      I.halt_needed = true;
      break;
    }
    advance();
  }
  I.active = nullptr;
  StepResult out = I.result;
  const std::optional<supervisor::Fault> aborted_by = I.in_step;
  I.in_step.reset();
  bool held_freed = false;  ///< the release ladder freed a probe during the back-off
  // Telemetry that cannot be trusted: no back-off flown on it, land at once.
  const bool blind = aborted_by && supervisor::responseFor(aborted_by->detector).first ==
                                       supervisor::Rung::Land;
  if (I.halt_needed && !blind) {
    detail::ReleaseWatch release(*this, I.supervisedTarget());
    step.halt(*this);
    event("state", "SafeStop");
    const double t0 = I.now();
    // The back-off is the response's first rung: a fault detected on the way
    // out (the release jolt reads as a collision) waits for it to end, it does
    // not cut it short and land the vehicle with the probe on the wall; a
    // fault that cannot be flown on (telemetry) still lands at once, and a
    // probe still held ends it for the release ladder (the back-off pulled
    // 11 N on a held hood for its 20 s, then the landing in place swung the
    // cage into the wall about the held tip: campaign seed 6028).
    const bool was_acting = I.acting;
    I.acting = aborted_by.has_value();
    while (I.now() - t0 < kFlyOut_s && !detail::arrived(*this, 0.1, 0.25)) {
      advance();
      release.update(*this);
      if (I.fault && (supervisor::responseFor(I.fault->detector).first == supervisor::Rung::Land ||
                      I.fault->detector == supervisor::Detector::HeldProbe)) {
        break;
      }
    }
    I.acting = was_acting;
    detail::holdHere(*this);
    if (I.fault && I.fault->detector == supervisor::Detector::HeldProbe) {
      const supervisor::Fault held = *I.fault;
      I.fault.reset();
      respond(held);
      held_freed = !I.probe_held;
    }
  } else if (!started) {
    safeStop();  // off the wall if the probe is on it (before that step had pressed: a hold)
  }
  if (aborted_by && held_freed && holdSymptom(*aborted_by)) {
    // The tracking error (or the jolt read as a collision) was the hood
    // holding the body back, and the ladder has freed it: the target
    // failed, the vehicle flies free; a fault that persists trips again.
    I.sup->reset();
    event("supervisor", aborted_by->text() +
                            " -> the hood held the probe and the release ladder freed it: "
                            "target failed, the survey goes on");
  } else if (aborted_by) {
    respond(*aborted_by);
  }
  const bool succeeded = out.state == StepState::Success;
  const std::string& reason = out.status.reason();
  nlohmann::json extra{{"status", succeeded ? "success" : "failure"},
                       {"step", name},
                       {"duration_s", I.now() - t_start}};
  if (!out.status.ok()) extra["code"] = toString(out.status.code());
  if (!reason.empty()) extra["reason"] = reason;
  I.writeEvent("step", name + (succeeded ? " succeeded" : " failed: " + reason), extra.dump());
  if (out.state == StepState::Failure) I.writeEvent("failure", reason, extra.dump());
  I.toIdle();
  flushLogs();
  return out;
}

void VehicleRuntime::idle(double duration_s) {
  Impl& I = *impl_;
  const double t_end = I.now() + std::max(0.0, duration_s);
  while (I.now() < t_end) advance();
}

Status VehicleRuntime::serviceBreak(double pause_s) {
  Impl& I = *impl_;
  if (!I.info.simulated) {
    return Status::unavailable("a real vehicle: the operator swaps the battery and resumes");
  }
  if (Status s = I.platform->setArmed(false); !s.ok()) return s;
  I.disarmed = true;
  event("sortie", fmt::format("landed, motors off for {:.0f} s: battery swap", pause_s));
  // The reference follows the resting vehicle, so nothing winds up.
  const double t_end = I.now() + std::max(0.0, pause_s);
  while (I.now() < t_end) {
    detail::holdAtOdometry(*this);
    advance();
  }
  if (Status s = I.platform->setArmed(true); !s.ok()) return s;
  // Take off straight up, kTakeoffM, before the supervisor watches again:
  // the floor's support fading as the thrust builds is no collision.
  constexpr double kTakeoffM = 0.4;
  ReferenceState up;
  up.position = I.platform->telemetry().pose.position + Eigen::Vector3d(0, 0, kTakeoffM);
  up.yaw_rad = I.platform->telemetry().pose.yaw_rad();
  I.controller->hold(up);
  idle(5.0);
  I.controller->forgetForceEstimate();
  idle(1.0);
  if (I.sup) I.sup->reset();  // its history ends before the break: a new phase
  I.disarmed = false;
  event("sortie", fmt::format("motors on, took off to z = {:.2f} m, battery {:.0f}%",
                              I.platform->telemetry().pose.position.z(),
                              100.0 * I.platform->telemetry().battery_fraction));
  return {};
}

void VehicleRuntime::addGuard(std::string name, Guard g) {
  impl_->guards.emplace_back(std::move(name), std::move(g));
}

void VehicleRuntime::setCurrentTarget(const Target* t) {
  Impl& I = *impl_;
  if (!t) {
    if (I.target) I.last_target = I.target;
    I.target.reset();
    return;
  }
  I.last_target.reset();
  I.target_faulted = false;
  I.target = *t;
  I.target->normal.normalize();
  ++I.target_index;
  I.stats.reset(I.now());
  if (I.events) {
    const Eigen::Vector3d& p = I.target->position;
    const Eigen::Vector3d& n = I.target->normal;
    nlohmann::json extra{{"index", I.target_index},
                         {"id", I.target->id},
                         {"position", {p.x(), p.y(), p.z()}},
                         {"normal", {n.x(), n.y(), n.z()}}};
    I.writeEvent("target", "target " + I.target->id, extra.dump());
  }
}

bool VehicleRuntime::refineTarget(const Target& sensed) {
  Impl& I = *impl_;
  if (!I.target || !sensed.position.allFinite() || !sensed.normal.allFinite() ||
      !(sensed.normal.norm() > 0.5)) {
    return false;
  }
  const Eigen::Vector3d n0 = I.target->normal.normalized();
  const Eigen::Vector3d n1 = sensed.normal.normalized();
  const Eigen::Vector3d d = sensed.position - I.target->position;
  const double angle_deg = detail::angleDeg(n0, n1);
  I.target->position = sensed.position;
  I.target->normal = n1;
  if (I.events) {
    const Eigen::Vector3d& p = sensed.position;
    nlohmann::json extra{{"id", I.target->id},
                         {"position", {p.x(), p.y(), p.z()}},
                         {"normal", {n1.x(), n1.y(), n1.z()}},
                         {"moved_along_normal_m", d.dot(n0)},
                         {"moved_m", d.norm()},
                         {"normal_change_deg", angle_deg}};
    I.writeEvent("target_refined",
                 fmt::format("target {} refined (the surface as sensed or touched): {:+.3f} m along the normal, normal {:.1f} deg off the plan",
                             I.target->id, d.dot(n0), angle_deg),
                 extra.dump());
  }
  return true;
}

TargetSummary VehicleRuntime::takeTargetSummary() {
  Impl& I = *impl_;
  TargetSummary s = I.stats.summary(I.now());
  I.stats.reset(I.now());
  return s;
}

void VehicleRuntime::safeStop() {
  Impl& I = *impl_;
  event("state", "SafeStop");
  detail::ReleaseWatch release(*this, I.target ? &*I.target : nullptr);
  const ControllerState& c = I.controller->state();
  bool in_contact = c.admittance_enabled;
  if (I.target) {
    const Eigen::Vector3d tip = detail::tipFromPose(I.platform->telemetry().pose, I.info);
    const double dist = detail::tipDistance(*I.target, tip);
    in_contact = in_contact && dist < 0.5;
    std::optional<std::string> err;
    if (in_contact || dist < 0.45) err = detail::flyBackoff(*this, *I.target, 0.5, in_contact);
    else detail::holdHere(*this);
    if (err) {
      event("warning", "safeStop: " + *err);
      detail::holdHere(*this);
    }
  } else {
    detail::holdHere(*this);
  }
  const double t0 = I.now();
  while (I.now() - t0 < kFlyOut_s && !detail::arrived(*this, 0.1, 0.25)) {
    advance();
    release.update(*this);
  }
  detail::holdHere(*this);
  I.toIdle();
  flushLogs();
}

void VehicleRuntime::superviseTick(double t) {
  Impl& I = *impl_;
  if (I.disarmed) return;  // landed, motors off: nothing left to protect by flying
  supervisor::Sample s;
  s.t_s = t;
  s.tel = &I.platform->telemetry();
  s.thrust_cmd_world = I.setpoint.thrust_acceleration_world;
  const ControllerState& c = I.controller->state();
  s.force_est_world = c.force_estimate_world;
  s.p_reference = c.reference.position;
  s.p_nominal = c.nominal.position;
  s.nominal_yaw_rad = c.nominal.yaw_rad;
  s.state = I.state;
  s.backing_off = I.backing_off;
  s.force_limit_n = I.force_limit_n;
  if (const Target* tg = I.supervisedTarget()) {
    s.has_target = true;
    s.target_position = tg->position;
    s.target_normal = tg->normal;
  }
  // One pending fault; a more urgent one replaces it while a response is
  // flown (a repeated oscillation must not hide a held probe or a telemetry
  // loss: supervisor::urgency).
  if (auto f = I.sup->update(s);
      f && (!I.fault || supervisor::urgency(f->detector) > supervisor::urgency(I.fault->detector))) {
    I.fault = std::move(f);
  }
  // Watched while Table I's gains fly free of the surface: holding at the
  // standoff (PrepareContact) and moving in (MoveForward while the probe tip
  // is more than 5 cm off the surface). In contact the touch-down and the press ring
  // in ways that pass for growth (10 of 20 nominal runs tripped it there).
  if (!I.gain_check || I.robust_mode) return;  // nothing to check (the default: Table I throughout)
  const Target* tg_now = I.supervisedTarget();
  const bool free_on_table_gains =
      I.state == InspectionState::PrepareContact ||
      (I.state == InspectionState::MoveForward && tg_now &&
       detail::tipDistance(*tg_now, detail::tipFromPose(s.tel->pose, I.info)) > 0.05);
  if (free_on_table_gains) {
    if (auto f = I.gain_check->update(s)) {
      I.robust_mode = I.controller->setRobustMode(true);
      if (I.robust_mode) {
        event("adaptation", "the position loop rings on Table I's gains (" + f->text() +
                                "): the controller keeps its robust gains for the rest of the flight");
        I.sup->reset();  // the detectors judge the new gains afresh (as after the supervisor's switch)
      }
    }
  } else {
    I.gain_check->reset();
  }
}

void VehicleRuntime::advance() {
  Impl& I = *impl_;
  try {
    I.exec->step();
  } catch (const std::exception& e) {
    // A component threw inside the tick (platform, controller, logger): a
    // fault like any other; the next tick tries again.
    if (!I.fault) I.fault = supervisor::Fault{supervisor::Detector::Software,
                                              std::string("a component threw: ") + e.what(), I.now()};
  }
  if (I.now() < I.unload_until_s) {
    // Unloading: the contact force is not cancelled (Eq. 5's f_hat / m is
    // dropped), so it pushes the vehicle off the surface at once instead of
    // after a back-off trajectory has built up.
    I.controller->forgetForceEstimate();
  }
  if (!I.fault || I.acting) return;
  const supervisor::Fault f = *I.fault;
  I.fault.reset();
  if (f.detector == supervisor::Detector::ContactRunaway) unloadProbe();
  if (f.detector == supervisor::Detector::Oscillation && !I.robust_mode) {
    // The gains are too high for this vehicle's inner loop: the rest of the
    // flight (back-off, hold, landing) is flown on the controller's robust
    // fallback, and the detectors start afresh on it.
    I.robust_mode = I.controller->setRobustMode(true);
    event("supervisor", I.robust_mode ? "oscillation: the controller's robust gains are on"
                                          : "oscillation: the controller has no robust mode");
    I.sup->reset();
  }
  if (I.active && I.result.state == StepState::Running) {
    // Rung 1: abort the step; the back-off and the rest follow its halt.
    I.result = StepResult::failure(Status::aborted("supervisor: " + f.text()));
    I.halt_needed = true;
    if (!I.in_step) {
      I.in_step = f;
      const Target* tg = I.supervisedTarget();
      I.in_step->at_surface =
          tg && (supervisor::contactWanted(I.state) || I.state == InspectionState::Detach) &&
          detail::tipDistance(*tg, detail::tipFromPose(I.platform->telemetry().pose, I.info)) <
              detail::ReleaseWatch::kArm_m;
    }
    event("supervisor", f.text() + " -> abort the step");
    return;
  }
  respond(f);
}

bool VehicleRuntime::unloading() const { return impl_->now() < impl_->unload_until_s; }

void VehicleRuntime::unloadProbe() {
  // A runaway about the pinned probe (ContactRunaway): the compressed mount,
  // along the tilted body axis, lifts the body and the pinned tip turns it
  // further; the attitude no longer follows the command (pitch 15 -> 30 deg
  // under a 0-2 deg command). What stops it is the compression going: the
  // admittance off (it would move in again, for the force it wants), the
  // contact force no longer cancelled (it pushes the body off the surface)
  // and the hold point kRunawayBack_m out along the normal from where the
  // body is, at the yaw it has.
  Impl& I = *impl_;
  I.unload_until_s = I.now() + kRunawayUnload_s;
  I.controller->enableAdmittance(false);
  I.controller->forgetForceEstimate();
  const Pose& odom = I.platform->telemetry().pose;
  ReferenceState h;
  h.position = odom.position;
  h.yaw_rad = odom.yaw_rad();
  if (const Target* t = I.supervisedTarget()) h.position += kRunawayBack_m * t->normal.normalized();
  I.controller->hold(h);
}

void VehicleRuntime::respond(const supervisor::Fault& f) {
  Impl& I = *impl_;
  using supervisor::Rung;
  supervisor::Response r = supervisor::responseFor(f.detector);
  I.acting = true;
  // The response flies where it must (back off, hold, land, home): no
  // keep-out plane of the contact it left (a tilted one, left on, held a
  // landing vehicle 14 cm above its reference and 0.5 m aside, and the
  // landing took it for touched down at 0.3 m: plant campaign seed 419).
  (void)I.controller->setKeepOut(std::nullopt);
  const auto tick = [this] { advance(); };
  // A worse fault while a response is flown cuts it short: then land.
  const auto worse = [&I] {
    return I.fault && supervisor::responseFor(I.fault->detector).ends_mission;
  };
  std::string done;
  if (f.detector == supervisor::Detector::HeldProbe && I.supervisedTarget()) {
    const Target t = *I.supervisedTarget();
    I.sup->setReleasing(true);
    // The pull on a held hood leaves the body behind its reference and jolts
    // the force estimate: a tracking or collision fault is what holding
    // looks like, not a worse fault (they had ended the ladder at once, the
    // probe still held: plant campaign seeds 1-20, 4 runs ended hanging from
    // a hood after a 0 s try). The ladder bounds its own pulls and time.
    const auto worse_than_held = [&I] {
      return I.fault && !holdSymptom(*I.fault) && supervisor::responseFor(I.fault->detector).ends_mission;
    };
    const supervisor::ReleaseOutcome rel = supervisor::releaseProbe(*this, t, tick, worse_than_held);
    I.sup->setReleasing(false);
    if (I.fault && holdSymptom(*I.fault)) {
      I.fault.reset();  // raised by the pull the ladder has just dealt with
      I.sup->reset();
    }
    done = rel.reason;
    if (!rel.freed) {
      I.probe_held = true;
      // Hanging from it: cancelling the pull would keep pulling as hard.
      I.controller->suspendForceFeedback(true);
      if (I.mission_stop.ok()) I.mission_stop = Status::aborted("supervisor: " + f.text() + "; " + rel.reason);
    }
  } else if (I.probe_held) {
    // No landing or flight home on a probe the hood still holds: the land
    // detector took the vehicle hanging from it for a touchdown and the
    // motors went off 4.4 m up (plant campaign, seed 11: 1064 N on the
    // floor). It hovers relieved where it hangs, for the operator.
    detail::holdAtOdometry(*this);
    done = "holding relieved: the probe is still held (no landing on a held probe)";
  } else if (r.first == Rung::Land) {
    done = supervisor::landInPlace(*this, tick, [] { return false; }, &I.disarmed);
  } else if (surveyGoesOn(f)) {
    r.ends_mission = false;
    done = fmt::format("steady after the back-off: target failed, the survey goes on (contact fault {} of {})",
                       I.contact_faults, kContactFaultsPerFlight);
  } else {
    detail::holdHere(*this);
    if (r.ends_mission) {
      done = supervisor::flySafeEnding(*this, Rung::Hold, I.home, tick, worse);
      const Rung last = worse() ? Rung::Land : r.last;
      I.fault.reset();
      done += "; " + supervisor::flySafeEnding(*this, last, I.home, tick, [] { return false; },
                                               &I.disarmed);
    } else {
      done = "holding; the survey goes on";
    }
  }
  if (r.ends_mission && I.mission_stop.ok()) {
    I.mission_stop = f.detector == supervisor::Detector::Software
                         ? Status::internal("supervisor: " + f.text())
                         : Status::aborted("supervisor: " + f.text());
  }
  event("supervisor", f.text() + " -> " + done);
  I.fault.reset();
  I.sup->reset();
  I.acting = false;
}

bool VehicleRuntime::surveyGoesOn(const supervisor::Fault& f) {
  // A fault of the contact itself (the coupled vehicle and probe ringing, or
  // turning about the pinned tip) that the back-off has ended: the vehicle
  // flies free again, so the survey goes on at the next target instead of
  // ending at the first difficult surface (the plant over the envelope: 12
  // of 20 runs ended there). Only when the vehicle then holds steady, and up
  // to kContactFaultsPerFlight times; the oscillation's robust gains come off
  // again (the schedule's gains are the ones contact is flown on) and the
  // detectors start afresh.
  Impl& I = *impl_;
  const bool contact = f.detector == supervisor::Detector::Oscillation ||
                       f.detector == supervisor::Detector::ContactRunaway;
  if (!contact || !f.at_surface || I.contact_faults >= kContactFaultsPerFlight) return false;
  // A tracking error seen on the way out is the unload's and the back-off's
  // own (the hold point 0.5 m out); any other fault pending from it is not.
  if (I.fault && I.fault->detector == supervisor::Detector::Tracking) I.fault.reset();
  I.controller->enableAdmittance(false);  // PrepareContact turns it on again at the next target
  detail::holdAtOdometry(*this);
  I.sup->reset();
  const double t0 = I.now();
  while (I.now() - t0 < kSteadyHoldS) {
    advance();
    if (I.fault) {  // not steady: the table's ending
      event("supervisor", "not steady after the back-off (" + I.fault->text() + "): the mission ends");
      return false;
    }
  }
  ++I.contact_faults;
  I.target_faulted = true;
  if (I.robust_mode) I.robust_mode = !I.controller->setRobustMode(false);
  I.sup->reset();
  return true;
}

bool VehicleRuntime::targetFaulted() const { return impl_->target_faulted; }

Status VehicleRuntime::missionStop() const { return impl_->mission_stop; }
Status VehicleRuntime::recordError() const { return impl_->record_error; }
void VehicleRuntime::setForceLimit(double force_n) {
  if (std::isfinite(force_n) && force_n > 0.0) impl_->force_limit_n = force_n;
}

void VehicleRuntime::flushLogs() {
  Impl& I = *impl_;
  if (!I.recorder) return;
  I.recorder->flush();
  I.takeRecorderError();
}

const RuntimeConfig& VehicleRuntime::config() const { return impl_->cfg; }
const Pose& VehicleRuntime::homePose() const { return impl_->home; }
int VehicleRuntime::stateId() const { return static_cast<int>(impl_->state); }
const Setpoint& VehicleRuntime::lastSetpoint() const { return impl_->setpoint; }
std::optional<GroundTruth> VehicleRuntime::groundTruth() const {
  return impl_->platform->groundTruth();
}

double VehicleRuntime::now_s() const { return impl_->now(); }
const Telemetry& VehicleRuntime::telemetry() const { return impl_->platform->telemetry(); }
const VehicleInfo& VehicleRuntime::vehicle() const { return impl_->info; }
Platform& VehicleRuntime::platform() { return *impl_->platform; }
InteractionController& VehicleRuntime::controller() { return *impl_->controller; }
NdtSensor* VehicleRuntime::ndtSensor() { return impl_->ndt.get(); }
ApproachPlanner* VehicleRuntime::planner() { return impl_->planner.get(); }
std::shared_ptr<const WorldMap> VehicleRuntime::map() const { return impl_->map; }
const Target* VehicleRuntime::currentTarget() const {
  return impl_->target ? &*impl_->target : nullptr;
}
std::map<std::string, ParamValue>& VehicleRuntime::blackboard() { return impl_->blackboard; }

void VehicleRuntime::reportMeasurement(const NdtMeasurement& m) {
  Impl& I = *impl_;
  I.stats.measurement(m);
  if (I.events) {
    nlohmann::json extra{{"thickness_mm", m.thickness_mm},
                         {"quality", m.quality},
                         {"echo_count", m.echo_count},
                         {"target_index", I.target ? I.target_index : -1}};
    I.writeEvent("measurement", "thickness " + std::to_string(m.thickness_mm) + " mm", extra.dump());
  }
}

void VehicleRuntime::event(const std::string& kind, const std::string& message) {
  try {
    eventUnguarded(kind, message);
  } catch (const std::exception& e) {
    impl_->recordFailure(std::string("event log: ") + e.what());
  }
}

void VehicleRuntime::eventUnguarded(const std::string& kind, const std::string& message) {
  Impl& I = *impl_;
  if (kind == "backoff") I.backing_off = true;
  if (kind == "state") {
    I.backing_off = false;
    I.state = inspectionStateFromName(message);
    I.state_name = message;
    // Transit on the robust gains (if the controller flies them: stable down
    // to the envelope's slowest, latest inner loop), interaction on the
    // contact gains: free flight does not need the stiff gains, and a vehicle
    // they would shake then shakes near a wall only after the gain check.
    const bool transit = I.state == InspectionState::Approach || I.state == InspectionState::Hover ||
                         I.state == InspectionState::ReturnHome || I.state == InspectionState::Land ||
                         I.state == InspectionState::Idle;
    if (transit != I.transit_gains) {
      I.transit_gains = transit;
      const bool flies = I.controller->setTransitMode(transit);
      if (!flies) I.gain_check.reset();  // Table I throughout: nothing to check
    }
    // NDT flags in the log belong to the Measure state only.
    I.blackboard[bb::kNdtValid] = false;
    I.blackboard[bb::kNdtGoodStable] = false;
    flushLogs();
    if (I.events) {
      nlohmann::json extra{{"state_id", static_cast<int>(I.state)}};
      I.events->writeJson(I.now(), kind, message, extra.dump());
    }
    return;
  }
  if (I.events) I.events->write(I.now(), kind, message);
}

}  // namespace aerondt::mission
