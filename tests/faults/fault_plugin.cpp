// A plugin of faulty components for the software-fault tests (never
// installed): each wraps the real component, created through the same
// Registry, and injects one fault at a moment of the flight the test picks.
//
//   faulty_ut          the ut_multi_echo NDT sensor; on reading `reading` of
//                      the `target`-th Measure (in contact) it
//                        fault="throw"        throws from process()
//                        fault="logs_full"    points flight.csv and
//                                             events.jsonl at /dev/full (the
//                                             disk is full for them from now
//                                             on; truth.csv stays, to judge)
//                        fault="report_unwritable"  occupies the names of the
//                                             report writer's temporary files
//                                             with folders, so no report can
//                                             be committed from now on (what
//                                             a read-only folder does; root
//                                             ignores permissions)
//   faulty_admittance  the admittance controller; computeSetpoint throws
//                      `throws` times once the force estimate has been above
//                      `force_n` for `after_s` (pressed on the wall)
//   <ThrowOnStart/>    a mission step whose start() throws (placed after
//                      MoveForward: with the probe on the wall)
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

using namespace aerondt;  // NOLINT(google-build-using-namespace): test fixture
namespace fs = std::filesystem;

/// The open file of this process whose path ends with `name`, or "".
std::string openFile(const std::string& name, int* fd_out = nullptr) {
  for (const auto& e : fs::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const fs::path target = fs::read_symlink(e.path(), ec);
    if (ec || target.filename() != name) continue;
    if (fd_out != nullptr) *fd_out = std::stoi(e.path().filename().string());
    return target.string();
  }
  return {};
}

void fillDiskFor(const std::string& name) {
  int fd = -1;
  if (openFile(name, &fd).empty()) throw std::logic_error("faulty_ut: " + name + " is not open");
  const int full = ::open("/dev/full", O_WRONLY);
  if (full < 0 || ::dup2(full, fd) < 0) throw std::logic_error("faulty_ut: cannot open /dev/full");
  ::close(full);
}

void blockReportCommits() {
  const fs::path dir = fs::path(openFile("truth.csv")).parent_path();
  if (dir.empty()) throw std::logic_error("faulty_ut: no truth.csv open");
  // report.cpp's writeFileAtomic writes PATH.tmp<pid> and renames it.
  for (const char* f : {"report.json", "report.csv"})
    fs::create_directories(dir / (std::string(f) + ".tmp" + std::to_string(::getpid())));
}

class FaultyUt final : public NdtSensor {
 public:
  FaultyUt(std::unique_ptr<NdtSensor> inner, const ParamSet& p)
      : inner_(std::move(inner)), fault_(p.text("fault")),
        target_(static_cast<int>(p.integer("target"))), reading_(static_cast<int>(p.integer("reading"))) {}
  void activate(const ComponentContext& c) override { inner_->activate(c); }
  void deactivate() override { inner_->deactivate(); }
  void reset() override {
    ++measures_;
    readings_ = 0;
    inner_->reset();
  }
  NdtMeasurement process(const RawNdtReading& raw) override {
    if (measures_ == target_ && ++readings_ == reading_) {
      if (fault_ == "throw") throw std::runtime_error("faulty_ut: injected fault in contact");
      if (fault_ == "logs_full") {
        fillDiskFor("flight.csv");
        fillDiskFor("events.jsonl");
      }
      if (fault_ == "report_unwritable") blockReportCommits();
    }
    return inner_->process(raw);
  }

 private:
  std::unique_ptr<NdtSensor> inner_;
  std::string fault_;
  int target_, reading_;
  int measures_ = 0, readings_ = 0;
};

class FaultyAdmittance final : public InteractionController {
 public:
  FaultyAdmittance(std::unique_ptr<InteractionController> inner, const ParamSet& p)
      : c_(std::move(inner)), force_n_(p.real("force_n")), after_s_(p.real("after_s")),
        throws_(static_cast<int>(p.integer("throws"))) {}
  void activate(const ComponentContext& c) override { c_->activate(c); }
  void deactivate() override { c_->deactivate(); }
  [[nodiscard]] ControllerRates rates() const override { return c_->rates(); }
  void setVehicle(const VehicleInfo& info) override { c_->setVehicle(info); }
  void setTrajectory(const SampledTrajectory& t, double t0_s) override { c_->setTrajectory(t, t0_s); }
  void hold(const ReferenceState& s) override { c_->hold(s); }
  void enableAdmittance(bool on) override { c_->enableAdmittance(on); }
  void beginBiasEstimation() override { c_->beginBiasEstimation(); }
  void endBiasEstimation() override { c_->endBiasEstimation(); }
  void forgetForceEstimate() override { c_->forgetForceEstimate(); }
  bool setRobustMode(bool on) override { return c_->setRobustMode(on); }
  bool setTransitMode(bool on) override { return c_->setTransitMode(on); }
  void updateEstimator(const Telemetry& tel) override { c_->updateEstimator(tel); }
  void updateReference(double t_s) override { c_->updateReference(t_s); }
  [[nodiscard]] Setpoint computeSetpoint(const Telemetry& tel) override {
    const bool pressed = c_->state().force_estimate_world.norm() > force_n_;
    if (!pressed) pressed_since_s_ = -1.0;
    if (pressed && pressed_since_s_ < 0.0) pressed_since_s_ = tel.t_s;
    if (pressed && throws_ > 0 && tel.t_s - pressed_since_s_ >= after_s_) {
      --throws_;
      throw std::runtime_error("faulty_admittance: injected fault in contact");
    }
    return c_->computeSetpoint(tel);
  }
  [[nodiscard]] const ControllerState& state() const override { return c_->state(); }
  [[nodiscard]] double stiffnessAlong(const Eigen::Vector3d& d) const override { return c_->stiffnessAlong(d); }

 private:
  std::unique_ptr<InteractionController> c_;
  double force_n_, after_s_;
  int throws_;
  double pressed_since_s_ = -1.0;
};

class ThrowOnStart final : public MissionStep {
 public:
  void start(MissionContext& /*ctx*/) override { throw std::runtime_error("ThrowOnStart: injected fault"); }
  [[nodiscard]] StepResult tick(MissionContext& /*ctx*/) override { return StepResult::success(); }
};

void registerFaulty(plugin::Registry& r) {
  r.add<MissionStep>("ThrowOnStart", "a step whose start() throws (tests only)", {},
                     [](const ParamSet&) { return std::make_unique<ThrowOnStart>(); });
  plugin::Registry* reg = &r;  // outlives its components; the real ones are made at creation
  r.add<NdtSensor>(
      "faulty_ut", "ut_multi_echo with one injected fault (tests only)",
      {ParamDecl::text("fault", "throw", "the fault", {"throw", "logs_full", "report_unwritable"}),
       ParamDecl::integer("target", 1, "the Measure (1-based) it happens in", 1, 100),
       ParamDecl::integer("reading", 5, "the reading of that Measure it happens at", 1, 100000)},
      [reg](const ParamSet& p) {
        return std::make_unique<FaultyUt>(reg->create<NdtSensor>("ut_multi_echo", ParamSet{}), p);
      });
  r.add<InteractionController>(
      "faulty_admittance", "admittance whose computeSetpoint throws when pressed (tests only)",
      {ParamDecl::real("force_n", 1.0, "N", "force estimate that counts as pressed", 0.0, 100.0),
       ParamDecl::real("after_s", 1.0, "s", "pressed this long before it throws", 0.0, 100.0),
       ParamDecl::integer("throws", 1, "consecutive control ticks that throw", 0, 1000)},
      [reg](const ParamSet& p) {
        return std::make_unique<FaultyAdmittance>(
            reg->create<InteractionController>("admittance", ParamSet{}), p);
      });
}

}  // namespace

AERONDT_PLUGIN(fault_fixture, "1.0.0", "NdtSensor,InteractionController,MissionStep", registerFaulty)
