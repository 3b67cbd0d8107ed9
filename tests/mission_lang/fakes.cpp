#include "fakes.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace aerondt::mission::testing {
namespace {

constexpr double kTick_s = 0.02;  // 50 Hz, the step rate of VehicleRuntime

class FakePlatform final : public Platform {
 public:
  explicit FakePlatform(World& w) : w_(w) {}
  VehicleInfo info() const override { return w_.vehicle; }
  double update_rate_hz() const override { return 50.0; }
  void update(double) override {}
  const Telemetry& telemetry() const override { return w_.telemetry; }
  void command(const Setpoint&) override {}
  Status dispenseCouplant(double) override { return {}; }
  std::optional<RawNdtReading> takeNdtReading() override { return std::nullopt; }

 private:
  World& w_;
};

class FakeController final : public InteractionController {
 public:
  explicit FakeController(World& w) : w_(w) {}
  ControllerRates rates() const override { return {}; }
  void setVehicle(const VehicleInfo&) override {}
  void setTrajectory(const SampledTrajectory&, double) override {}
  void hold(const ReferenceState&) override {}
  void enableAdmittance(bool) override {}
  void beginBiasEstimation() override {}
  void endBiasEstimation() override {}
  void updateEstimator(const Telemetry&) override {}
  void updateReference(double) override {}
  Setpoint computeSetpoint(const Telemetry&) override { return {}; }
  const ControllerState& state() const override {
    st_.force_estimate_world = w_.force_world;
    return st_;
  }
  double stiffnessAlong(const Eigen::Vector3d&) const override { return 100.0; }

 private:
  World& w_;
  mutable ControllerState st_;
};

/// Base of the test steps: runs for duration_s of mission time, then ends.
class TimedStep : public MissionStep {
 public:
  TimedStep(World& w, std::string name, double duration_s, bool succeed, std::string why = "failed on purpose")
      : w_(w), name_(std::move(name)), duration_s_(duration_s), succeed_(succeed), why_(std::move(why)) {}
  void start(MissionContext& ctx) override {
    t0_ = ctx.now_s();
    ++w_.starts[name_];
    w_.log.push_back("step:" + name_);
    onStart(ctx);
  }
  StepResult tick(MissionContext& ctx) override {
    onTick(ctx);
    if (ctx.now_s() - t0_ + 1e-9 < duration_s_) return StepResult::running();
    onEnd(ctx);
    return succeed_ ? StepResult::success() : StepResult::failure(why_);
  }
  void halt(MissionContext&) override {
    w_.log.push_back("halt:" + name_);
    w_.force_world.setZero();
  }

 protected:
  virtual void onStart(MissionContext&) {}
  virtual void onTick(MissionContext&) {}
  virtual void onEnd(MissionContext&) {}
  World& w_;
  std::string name_;
  double duration_s_;
  bool succeed_;
  std::string why_;
  double t0_ = 0.0;
};

class MeasureStep final : public TimedStep {
 public:
  MeasureStep(World& w, double d, double thickness) : TimedStep(w, "TestMeasure", d, true), th_(thickness) {}
  void onEnd(MissionContext& ctx) override {
    NdtMeasurement m;
    m.valid = m.good_and_stable = true;
    m.thickness_mm = th_;
    m.quality = 0.9;
    ctx.reportMeasurement(m);
  }

 private:
  double th_;
};

class MoveStep final : public TimedStep {
 public:
  MoveStep(World& w, double d, Eigen::Vector3d v) : TimedStep(w, "TestMove", d, true), v_(v) {}
  void onTick(MissionContext&) override { w_.telemetry.pose.position += v_ * kTick_s; }

 private:
  Eigen::Vector3d v_;
};

class PushStep final : public TimedStep {
 public:
  PushStep(World& w, double d, double f) : TimedStep(w, "TestPush", d, true), f_(f) {}
  void onStart(MissionContext&) override { w_.force_world = Eigen::Vector3d(f_, 0, 0); }
  void onEnd(MissionContext&) override { w_.force_world.setZero(); }

 private:
  double f_;
};

class WallPlanner final : public ApproachPlanner {
 public:
  explicit WallPlanner(double x) : x_(x) {}
  void setMap(std::shared_ptr<const WorldMap>) override {}
  PlanResult plan(const Pose&, const Pose&, const Deadline&) override {
    PlanResult r;
    r.status = Status::noSolution("fake");
    return r;
  }
  double clearance(const Eigen::Vector3d& p, double max_m) const override {
    return std::clamp(x_ - p.x(), 0.0, max_m);
  }

 private:
  double x_;
};

template <class I>
void addNull(plugin::Registry& reg, const std::string& name, std::vector<ParamDecl> params) {
  reg.add<I>(name, "fake " + name, std::move(params),
             [](const ParamSet&) { return std::unique_ptr<I>(); });
}

}  // namespace

struct FakeRuntime::Components {
  explicit Components(World& w) : platform(w), controller(w) {}
  FakePlatform platform;
  FakeController controller;
};

std::unique_ptr<ApproachPlanner> makeWallPlanner(double wall_x) {
  return std::make_unique<WallPlanner>(wall_x);
}

void addFakes(plugin::Registry& reg, World& w) {
  reg.setOrigin("fakes", "<test>");
  addNull<Platform>(reg, "fake_platform",
                    {ParamDecl::text("world", "default", "world file or name"),
                     ParamDecl::real("mass_kg", 2.3, "kg", "mass", 0.1, 50.0),
                     ParamDecl::text("vehicle_file", "", "vehicle file")});
  addNull<InteractionController>(reg, "fake_controller",
                                 {ParamDecl::real("gain", 1.0, "", "a gain", 0.0, 10.0)});
  addNull<NdtSensor>(reg, "fake_ndt", {ParamDecl::real("speed_mps", 5920.0, "m/s", "v", 100.0, 20000.0)});
  addNull<ApproachPlanner>(reg, "fake_planner", {ParamDecl::real("margin_m", 0.1, "m", "margin", 0.0, 1.0)});
  addNull<MapSource>(reg, "fake_map", {ParamDecl::real("resolution_m", 0.05, "m", "voxel", 0.01, 1.0)});
  addNull<TargetExtractor>(reg, "fake_extractor", {ParamDecl::integer("count", 5, "targets", 1, 100)});
  World* wp = &w;
  const auto outcome = ParamDecl::text("outcome", "succeed", "result", {"succeed", "fail"});
  reg.add<MissionStep>("TestStep", "runs duration_s then succeeds or fails",
                       {ParamDecl::real("duration_s", 1.0, "s", "how long", 0.0, 1000.0), outcome,
                        ParamDecl::real("timeout_s", 60.0, "s", "own timeout", 0.1, 1000.0)},
                       [wp](const ParamSet& p) -> std::unique_ptr<MissionStep> {
                         return std::make_unique<TimedStep>(*wp, "TestStep", p.real("duration_s"),
                                                            p.text("outcome") == "succeed");
                       });
  reg.add<MissionStep>("FailTimes", "fails the first `failures` runs per key",
                       {ParamDecl::text("key", "k", "counter"),
                        ParamDecl::integer("failures", 1, "failures before success", 0, 100),
                        ParamDecl::real("duration_s", 1.0, "s", "how long", 0.0, 1000.0)},
                       [wp](const ParamSet& p) -> std::unique_ptr<MissionStep> {
                         std::string key = p.text("key");
                         const int failures = static_cast<int>(p.integer("failures"));
                         const bool fail = wp->fail_counter[key]++ < failures;
                         return std::make_unique<TimedStep>(*wp, "FailTimes", p.real("duration_s"), !fail);
                       });
  reg.add<MissionStep>("TestMeasure", "reports a measurement",
                       {ParamDecl::real("thickness_mm", 3.0, "mm", "value", 0.0, 100.0),
                        ParamDecl::real("duration_s", 1.0, "s", "how long", 0.0, 1000.0)},
                       [wp](const ParamSet& p) -> std::unique_ptr<MissionStep> {
                         return std::make_unique<MeasureStep>(*wp, p.real("duration_s"),
                                                              p.real("thickness_mm"));
                       });
  reg.add<MissionStep>("TestMove", "moves the vehicle",
                       {ParamDecl::vec3("velocity", Eigen::Vector3d::Zero(), "m/s", "velocity"),
                        ParamDecl::real("duration_s", 1.0, "s", "how long", 0.0, 1000.0)},
                       [wp](const ParamSet& p) -> std::unique_ptr<MissionStep> {
                         return std::make_unique<MoveStep>(*wp, p.real("duration_s"), p.vec3("velocity"));
                       });
  reg.add<MissionStep>("TestPush", "pushes with force_n",
                       {ParamDecl::real("force_n", 1.0, "N", "force", 0.0, 100.0),
                        ParamDecl::real("duration_s", 1.0, "s", "how long", 0.0, 1000.0)},
                       [wp](const ParamSet& p) -> std::unique_ptr<MissionStep> {
                         return std::make_unique<PushStep>(*wp, p.real("duration_s"), p.real("force_n"));
                       });
  reg.add<MissionStep>("Approach", "fake approach",
                       {ParamDecl::real("duration_s", 1.0, "s", "how long", 0.0, 1000.0), outcome},
                       [wp](const ParamSet& p) -> std::unique_ptr<MissionStep> {
                         return std::make_unique<TimedStep>(*wp, "Approach", p.real("duration_s"),
                                                            p.text("outcome") == "succeed",
                                                            "no path to the standoff");
                       });
  for (const char* n : {"ReturnHome", "Land"}) {
    const std::string name = n;
    reg.add<MissionStep>(name, "fake " + name, {},
                         [wp, name](const ParamSet&) -> std::unique_ptr<MissionStep> {
                           return std::make_unique<TimedStep>(*wp, name, 1.0, true);
                         });
  }
  reg.setOrigin("<static>", "<static>");
}

FakeRuntime::FakeRuntime(World& w) : w_(w), components_(std::make_unique<Components>(w)) {
  w_.vehicle.simulated = true;
}
FakeRuntime::~FakeRuntime() = default;

Platform& FakeRuntime::platform() { return components_->platform; }
InteractionController& FakeRuntime::controller() { return components_->controller; }

void FakeRuntime::advance(double dt) {
  w_.clock.set(w_.clock.now_s() + dt);
  w_.telemetry.t_s = w_.clock.now_s();
  w_.telemetry.battery_fraction -= w_.battery_drain_per_s * dt;
}

StepResult FakeRuntime::run(MissionStep& step, double timeout_s, const std::function<bool()>& stop) {
  const double t0 = now_s();
  step.start(*this);
  for (;;) {
    advance(kTick_s);
    for (const auto& [name, g] : guards_) {
      if (const Status why = g(*this); !why.ok()) {
        step.halt(*this);
        return StepResult::failure(Status(why.code(), "guard " + name + ": " + why.reason()));
      }
    }
    if (stop && stop()) {
      step.halt(*this);
      return StepResult::failure(Status::cancelled("stopped"));
    }
    StepResult r = step.tick(*this);
    if (r.state != StepState::Running) return r;
    if (now_s() - t0 >= timeout_s - 1e-9) {
      step.halt(*this);
      return StepResult::failure(Status::timeout("timeout"));
    }
  }
}

void FakeRuntime::idle(double duration_s) {
  const double end = now_s() + duration_s;
  while (now_s() < end - 1e-9) advance(kTick_s);
  w_.log.push_back("idle");
}

void FakeRuntime::setCurrentTarget(const Target* t) {
  target_ = t;
  if (t != nullptr) {
    w_.flown_targets.push_back(t->id);
    summary_ = TargetSummary{};
    summary_.start_s = now_s();
    summary_.thickness_truth_mm = 3.0;
  }
}

TargetSummary FakeRuntime::takeTargetSummary() {
  TargetSummary s = summary_;
  s.end_s = now_s();
  summary_ = TargetSummary{};
  return s;
}

void FakeRuntime::safeStop() {
  ++w_.safe_stops;
  w_.log.push_back("safe_stop");
  w_.force_world.setZero();
}

void FakeRuntime::reportMeasurement(const NdtMeasurement& m) {
  if (!m.good_and_stable) return;
  summary_.measured = true;
  summary_.thickness_mm = m.thickness_mm;
  summary_.quality = m.quality;
  summary_.force_mean_n = 2.0;
  summary_.force_std_n = 0.05;
}

void FakeRuntime::event(const std::string& kind, const std::string& message) {
  events.emplace_back(kind, message);
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
  std::filesystem::create_directories(dir);
  const std::string path = (std::filesystem::path(dir) / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string freshDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string tag = name;
  if (info != nullptr) tag = std::string(info->test_suite_name()) + "_" + info->name() + "_" + name;
  const auto dir = std::filesystem::temp_directory_path() / "aerondt_mission_lang" / tag;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace aerondt::mission::testing
