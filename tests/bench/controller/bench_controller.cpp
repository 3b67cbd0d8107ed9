// One controller tick (observer + admittance + PD, as if all three loops fell
// on the same tick) for the paper's admittance controller, against the
// pd_baseline tick (observer + PD) and the bare PD law in the same run.
// Time per iteration is the tick; compare the CPU column (the machine is shared).
//   bench_controller --benchmark_repetitions=3
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "aerondt/trajectory/min_snap.hpp"
#include "contact_controller.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_contact_controller();

namespace {

using namespace aerondt;

std::unique_ptr<InteractionController> make(const char* name) {
  static plugin::Registry reg = [] {
    plugin::Registry r;
    aerondt_plugin_descriptor_contact_controller()->register_components(&r);
    return r;
  }();
  auto c = reg.create<InteractionController>(name, ParamSet{});
  VehicleInfo v;
  v.thrust_coefficient = 1.5e-5;
  c->setVehicle(v);
  std::vector<trajectory::Waypoint> w(2);
  w[1].position = Eigen::Vector3d(2, 1, 0.5);
  w[1].yaw_rad = 1.0;
  c->setTrajectory(trajectory::generateMinSnap(w).trajectory, 0.0);
  c->enableAdmittance(true);
  return c;
}

Telemetry telemetry(double t) {
  Telemetry tel;
  tel.t_s = t;
  tel.pose = Pose::fromYaw(Eigen::Vector3d(0.1 * std::sin(t), 0.05, 0.02), 0.1);
  tel.twist.linear_world = Eigen::Vector3d(0.01, -0.02, 0.0);
  tel.imu_specific_force_body = Eigen::Vector3d(-0.3, 0.1, kGravity);
  tel.rotor_speed_radps = {610.0, 612.0, 608.0, 611.0};
  return tel;
}

void tick(benchmark::State& st, const char* name) {
  auto c = make(name);
  Telemetry tel = telemetry(0.0);
  double t = 0.0;
  for (auto _ : st) {
    t += 0.005;
    if (t > 8.0) t = 0.0;  // stay inside the trajectory
    tel.t_s = t;
    c->updateEstimator(tel);
    c->updateReference(t);
    Setpoint sp = c->computeSetpoint(tel);
    benchmark::DoNotOptimize(sp);
  }
}

void BM_AdmittanceTick(benchmark::State& st) { tick(st, "admittance"); }
void BM_PdBaselineTick(benchmark::State& st) { tick(st, "pd_baseline"); }

void BM_PdLawOnly(benchmark::State& st) {
  contact_controller::PdConfig cfg;
  ReferenceState ref;
  ref.position = Eigen::Vector3d(0.2, 0.1, 0.0);
  Eigen::Vector3d f(0.5, 0.0, 0.1);
  const Telemetry tel = telemetry(1.0);
  for (auto _ : st) {
    benchmark::DoNotOptimize(f);
    Setpoint sp = contact_controller::pdSetpoint(cfg, ref, tel, f, 2.3);
    benchmark::DoNotOptimize(sp);
  }
}

BENCHMARK(BM_PdLawOnly);
BENCHMARK(BM_PdBaselineTick);
BENCHMARK(BM_AdmittanceTick);

}  // namespace

BENCHMARK_MAIN();
