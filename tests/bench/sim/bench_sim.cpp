// Simulator performance. Each case reports `rtf` = simulated seconds per
// wall-clock second (steps/s / 1000). Baseline in the same run: the bare
// rigid body + rotors (BM_RigidBodyOnly); the others are ratios to it.
//   BM_VehicleAlone        hover in free space: FC, dynamics, sensors
//   BM_VehicleContact      pressed on the paper_duct face with the magnet
//                          attached: + contact queries over 14 primitives, turbulence
//   BM_VehicleContactNdt   + A-scans at 20 Hz
//   BM_AScan               one 4096-sample A-scan
#include "aerondt/sim/simulator.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

namespace {

using namespace aerondt;
using namespace aerondt::sim;

World freeSpace() {
  return loadWorldFromString(
      "<world name=\"free\"><plane name=\"floor\" point=\"0 0 0\" normal=\"0 0 1\">"
      "<material wall_thickness_mm=\"200\" speed_of_sound_mps=\"4000\" ferromagnetic=\"false\"/>"
      "</plane></world>",
      "free");
}

void runSim(benchmark::State& state, Simulator& sim, const Setpoint& sp) {
  long steps = 0;
  for (auto _ : state) {
    // Commands at 200 Hz, as the host does.
    sim.command(sp);
    for (int i = 0; i < 5; ++i) sim.step();
    steps += 5;
    benchmark::ClobberMemory();
  }
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(steps) * sim.dt(),
                                             benchmark::Counter::kIsRate);
}

void BM_RigidBodyOnly(benchmark::State& state) {
  VehicleParams p;
  VehicleDynamics d(p, p.mass_kg);
  const double w = std::sqrt(p.mass_kg * kGravity / (4 * p.thrust_coefficient));
  const std::array<double, 4> cmd{w, w, w, w};
  long steps = 0;
  for (auto _ : state) {
    d.step(0.001, cmd, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    benchmark::DoNotOptimize(d.state());
    ++steps;
  }
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(steps) * 0.001, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RigidBodyOnly);

void BM_VehicleAlone(benchmark::State& state) {
  SimOptions o;
  o.start_position = Eigen::Vector3d(0, 0, 2);
  Simulator sim(freeSpace(), o);
  sim.setNdtEnabled(false);
  runSim(state, sim, Setpoint{});
}
BENCHMARK(BM_VehicleAlone);

Simulator* pressedOnDuct(bool ndt) {
  SimOptions o;
  o.start_position = Eigen::Vector3d(2.0 - 0.27 - 0.005, 0, 1.4);
  auto* sim = new Simulator(loadWorld("paper_duct"), o);
  sim->setNdtEnabled(ndt);
  (void)sim->dispenseCouplant(0.2);
  return sim;
}

Setpoint push() {
  Setpoint sp;
  sp.thrust_acceleration_world = Eigen::Vector3d(2.0 / 2.3, 0, kGravity);  // ~2 N into the duct
  return sp;
}

void BM_VehicleContact(benchmark::State& state) {
  std::unique_ptr<Simulator> sim(pressedOnDuct(false));
  for (int i = 0; i < 2000; ++i) sim->step();  // settle into contact
  runSim(state, *sim, push());
  state.counters["in_contact"] = sim->contact().probe_contact ? 1 : 0;
}
BENCHMARK(BM_VehicleContact);

void BM_VehicleContactNdt(benchmark::State& state) {
  std::unique_ptr<Simulator> sim(pressedOnDuct(true));
  for (int i = 0; i < 2000; ++i) sim->step();
  runSim(state, *sim, push());
}
BENCHMARK(BM_VehicleContactNdt);

void BM_AScan(benchmark::State& state) {
  VehicleParams p;
  AScanGenerator gen(p, 1);
  std::vector<float> out;
  for (auto _ : state) {
    gen.generate({0.003, 5920, 1.2, 1.0}, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_AScan)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
