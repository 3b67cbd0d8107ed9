#include "scenario.hpp"

#include "aerondt/mission/builtin_steps.hpp"
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "aerondt/sim/sim_platform.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <ctime>
#include <filesystem>
#include <sstream>
#include <fstream>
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
    if (s.result.state != StepState::Success) return false;
  return true;
}

const StepRecord* ScenarioResult::failed() const {
  for (const auto& s : steps)
    if (s.result.state == StepState::Failure) return &s;
  return nullptr;
}

std::string describe(const ScenarioResult& r) {
  std::ostringstream o;
  for (const auto& s : r.steps) {
    o << "  " << s.element << ": "
      << (s.result.state == StepState::Success ? "ok" : "FAILED " + s.result.status.reason()) << " (t "
      << s.t_end_s << " s)\n";
  }
  const auto& m = r.metrics;
  o << "  outcome " << m.outcome << ", rmse " << m.rmse_m.transpose() << " m, force "
    << m.measure_force_mean_n << " +- " << m.measure_force_std_n << " N, yz "
    << m.contact_yz_error_m << " m, good " << m.good_stable_fraction << ", thickness "
    << m.thickness_mm << " / " << m.thickness_truth_mm << " mm, reconverge "
    << m.detach_reconverge_s << " s, max force " << m.max_force_n << " N (truth "
    << r.max_truth_force_n << "), cage collision " << r.cage_collision << ", final tip "
    << r.final_tip_distance_m << " m off the surface, cpu " << r.cpu_s << " s for " << r.sim_s
    << " s\n";
  for (const auto& e : r.events) {
    if (e.rfind("state:", 0) != 0 && e.rfind("step:", 0) != 0) o << "    " << e << "\n";
  }
  return o.str();
}

bool hasEvent(const ScenarioResult& r, const std::string& text) {
  for (const auto& e : r.events)
    if (e.find(text) != std::string::npos) return true;
  return false;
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
  const Target true_target = res.target;
  res.target.position += opt.target_offset;
  if (opt.edit_world) opt.edit_world(world);
  sim::SimOptions so;
  so.seed = opt.seed;
  auto platform = std::make_unique<sim::SimPlatform>(std::move(world), so);

  plugin::Registry& reg = registry();
  auto controller = reg.create<InteractionController>(opt.controller, opt.controller_params);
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
  rt.addGuard("truth_watch", [&](const MissionContext&) -> Status {
    if (auto gt = rt.groundTruth()) {
      res.max_truth_force_n = std::max(res.max_truth_force_n, gt->contact_force_world_n.norm());
      res.cage_collision = res.cage_collision || gt->cage_collision;
    }
    return {};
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
    if (r.state != StepState::Success) break;
  }
  rt.idle(1.0);  // a second of hover after the procedure, as the paper's plots end
  res.summary = rt.takeTargetSummary();
  rt.setCurrentTarget(nullptr);
  res.sim_s = rt.now_s();
  if (auto gt = rt.groundTruth()) res.final_truth = *gt;
  res.final_pose = rt.telemetry().pose;
  rt.flushLogs();
  res.cpu_s = cpuSeconds() - cpu0;
  res.final_tip_distance_m =
      true_target.normal.dot(res.final_truth.probe_tip_world - true_target.position);
  res.metrics = mission::writeMetrics(res.out_dir);
  std::ifstream ev(res.out_dir + "/events.jsonl");
  for (std::string line; std::getline(ev, line);) {
    const auto k = line.find("\"kind\":\"");
    const auto m = line.find("\"message\":\"");
    if (k == std::string::npos || m == std::string::npos) continue;
    const auto k0 = k + 8, m0 = m + 11;
    res.events.push_back(line.substr(k0, line.find('"', k0) - k0) + ": " +
                         line.substr(m0, line.find('"', m0) - m0));
  }
  return res;
}

}  // namespace aerondt::test
