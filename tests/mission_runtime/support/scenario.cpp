#include "scenario.hpp"

#include "aerondt/mission/builtin_steps.hpp"
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "aerondt/sim/sim_platform.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <ctime>
#include <filesystem>
#include <stdexcept>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_contact_controller();
#ifdef AERONDT_HAVE_UT_THICKNESS
extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_ut_thickness();
#else
#include "simple_echo_sensor.hpp"
#endif

namespace aerondt::test {

namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

plugin::Registry& registry() {
  static plugin::Registry* r = [] {
    auto* reg = new plugin::Registry;
    mission::registerBuiltinSteps(*reg);
    aerondt_plugin_descriptor_contact_controller()->register_components(reg);
#ifdef AERONDT_HAVE_UT_THICKNESS
    aerondt_plugin_descriptor_ut_thickness()->register_components(reg);
#endif
    return reg;
  }();
  return *r;
}

Target findTarget(const sim::World& w, const std::string& id) {
  for (const auto& ip : w.inspection_points) {
    if (ip.id == id) {
      Target t;
      t.id = ip.id;
      t.position = ip.position;
      t.normal = ip.normal.normalized();
      t.surface = SurfaceType::Plane;
      return t;
    }
  }
  throw std::runtime_error("no inspection point " + id + " in world " + w.name);
}

}  // namespace

bool ScenarioResult::allSucceeded() const {
  if (steps.empty()) return false;
  for (const auto& s : steps)
    if (s.result.status != StepStatus::Success) return false;
  return true;
}

const StepRecord* ScenarioResult::failed() const {
  for (const auto& s : steps)
    if (s.result.status == StepStatus::Failure) return &s;
  return nullptr;
}

std::string testOutDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(AERONDT_TEST_OUT_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

ScenarioResult runInspection(const ScenarioOptions& opt) {
  ScenarioResult res;
  res.out_dir = testOutDir(opt.name);
  const double cpu0 = cpuSeconds();

  sim::World world = sim::loadWorld(opt.world);
  res.target = findTarget(world, opt.target_id);
  if (opt.edit_world) opt.edit_world(world);
  sim::SimOptions so;
  so.seed = opt.seed;
  auto platform = std::make_unique<sim::SimPlatform>(std::move(world), so);

  plugin::Registry& reg = registry();
  auto controller = reg.create<InteractionController>(opt.controller, ParamSet{});
#ifdef AERONDT_HAVE_UT_THICKNESS
  auto ndt = reg.create<NdtSensor>("ut_multi_echo", ParamSet{});
#else
  std::unique_ptr<NdtSensor> ndt = std::make_unique<SimpleEchoSensor>();
#endif

  mission::RuntimeConfig cfg;
  cfg.out_dir = res.out_dir;
  cfg.seed = opt.seed;
  mission::VehicleRuntime rt(cfg, std::move(platform), std::move(controller), std::move(ndt),
                             nullptr, nullptr);
  // Ground-truth watcher (evaluation only; returns no breach).
  rt.addGuard("truth_watch", [&](const MissionContext&) -> std::optional<std::string> {
    if (auto gt = rt.groundTruth()) {
      res.max_truth_force_n = std::max(res.max_truth_force_n, gt->contact_force_world_n.norm());
      res.cage_collision = res.cage_collision || gt->cage_collision;
    }
    return std::nullopt;
  });
  rt.setCurrentTarget(&res.target);

  std::vector<std::string> seq{"Approach", "PrepareContact", "MoveForward", "Measure"};
  if (opt.detach) seq.push_back("Detach");
  for (const auto& element : seq) {
    ParamSet p;
    if (auto it = opt.step_params.find(element); it != opt.step_params.end()) {
      for (const auto& [k, v] : it->second) p.set(k, v);
    }
    auto step = reg.create<MissionStep>(element, p);
    const StepResult r = rt.run(*step, 120.0);
    res.steps.push_back({element, r, rt.now_s()});
    if (r.status != StepStatus::Success) break;
  }
  rt.idle(1.0);  // a second of hover after the procedure, as the paper's plots end
  res.summary = rt.takeTargetSummary();
  rt.setCurrentTarget(nullptr);
  res.sim_s = rt.now_s();
  if (auto gt = rt.groundTruth()) res.final_truth = *gt;
  res.final_pose = rt.telemetry().pose;
  rt.flushLogs();
  res.cpu_s = cpuSeconds() - cpu0;
  res.metrics = mission::writeMetrics(res.out_dir);
  return res;
}

}  // namespace aerondt::test
