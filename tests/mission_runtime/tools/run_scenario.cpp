// Manual driver of the scenario runner (not a test): runs the paper's
// single-point inspection with overrides and prints the metrics, e.g.
//   mission_runtime_run_scenario seed=2 controller=pd_baseline MoveForward.speed_mps=0.05
#include "scenario.hpp"

#include "aerondt/sim/world.hpp"

#include <cstdio>
#include <functional>
#include <vector>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  aerondt::test::ScenarioOptions opt;
  opt.name = "manual";
  std::vector<std::function<void(aerondt::sim::World&)>> edits;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = a.substr(0, eq), v = a.substr(eq + 1);
    if (k == "seed") opt.seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "controller") opt.controller = v;
    else if (k == "name") opt.name = v;
    else if (k == "target") opt.target_id = v;
    else if (k == "world") opt.world = v;
    else if (k == "detach") opt.detach = v == "1";
    else if (k == "nonmagnetic") {
      edits.push_back([](aerondt::sim::World& w) {
        for (auto& p : w.primitives) p.material.ferromagnetic = false;
      });
    } else if (k == "fc_bw") {
      const double bw = std::atof(v.c_str());
      edits.push_back([bw](aerondt::sim::World& w) { w.vehicle.fc_attitude_bandwidth_radps = bw; });
    } else if (k == "tan_k") {
      const double kt = std::atof(v.c_str());
      edits.push_back([kt](aerondt::sim::World& w) { w.vehicle.probe_tangential_stiffness_npm = kt; });
    } else if (k == "nowall") {
      edits.push_back([](aerondt::sim::World& w) { w.setEnabled("duct", false); });
    } else if (k == "vanish") {
      const double s = std::atof(v.c_str());
      edits.push_back([s](aerondt::sim::World& w) { w.primitives[static_cast<std::size_t>(w.indexOf("duct"))].vanish_after_contact_s = s; });
    } else {
      const auto dot = k.find('.');
      if (dot == std::string::npos) continue;
      opt.step_params[k.substr(0, dot)][k.substr(dot + 1)] = std::atof(v.c_str());
    }
  }
  opt.edit_world = [edits](aerondt::sim::World& w) {
    for (const auto& e : edits) e(w);
  };
  const auto r = aerondt::test::runInspection(opt);
  for (const auto& s : r.steps) {
    std::printf("%-15s %s %s (t=%.2f s)\n", s.element.c_str(),
                s.result.state == aerondt::StepState::Success ? "ok" : "FAILED",
                s.result.status.reason().c_str(), s.t_end_s);
  }
  std::printf("%s\ncpu %.3f s, simulated %.1f s, out %s\n",
              aerondt::mission::metricsToJson(r.metrics).c_str(), r.cpu_s, r.sim_s,
              r.out_dir.c_str());
  return r.allSucceeded() ? 0 : 1;
}
