// Hot paths do not allocate: a second of flight in contact with sensors,
// disturbances and A-scans (not taken) makes no heap allocation.
// Counts every operator new of this test binary.
#include "sim_test_util.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace aerondt::sim {
namespace {

TEST(HotPath, StepDoesNotAllocate) {
  // The counter sees allocations made inside libaerondt_sim (interposed).
  const long c0 = g_allocations.load();
  const World w0 = test::wallWorld();
  ASSERT_GT(g_allocations.load() - c0, 10);
  World w = test::wallWorld(true, 3.0, 5920.0, /*disturb=*/true);
  SimOptions o;
  o.start_position = Eigen::Vector3d(1.72, 0, 1.5);
  Simulator sim(std::move(w), o);
  ASSERT_TRUE(sim.dispenseCouplant(0.2).ok());
  Setpoint sp;
  sp.thrust_acceleration_world = Eigen::Vector3d(2.0 / 2.3, 0, kGravity);
  for (int i = 0; i < 500; ++i) sim.step();  // warm up, touch the wall
  const long before = g_allocations.load();
  for (int k = 0; k < 200; ++k) {
    sim.command(sp);
    for (int i = 0; i < 5; ++i) sim.step();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(sim.contact().probe_contact);
}

}  // namespace
}  // namespace aerondt::sim
