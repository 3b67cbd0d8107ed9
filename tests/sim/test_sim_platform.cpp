// The `sim` plugin: registration, parameters, the Platform contract.
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"
#include "aerondt/sim/sim_platform.hpp"

#include <gtest/gtest.h>

#include <cmath>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_sim();

namespace aerondt::sim {
namespace {

std::unique_ptr<Platform> makeSim(const std::string& world, double added = 0.0) {
  plugin::Registry reg;
  aerondt_plugin_descriptor_sim()->register_components(&reg);
  ParamSet p;
  p.set("world", world);
  p.set("added_mass_kg", added);
  return reg.create<Platform>("sim", p);
}

TEST(SimPlatform, RegistersAsPlatformSim) {
  plugin::Registry reg;
  const auto* d = aerondt_plugin_descriptor_sim();
  EXPECT_EQ(d->abi_version, AERONDT_PLUGIN_ABI_VERSION);
  d->register_components(&reg);
  const auto* info = reg.find<Platform>("sim");
  ASSERT_NE(info, nullptr);
  bool has_world = false;
  for (const auto& pd : info->params) has_world = has_world || (pd.name == "world" && pd.required);
  EXPECT_TRUE(has_world);
  EXPECT_THROW((void)reg.create<Platform>("sim", ParamSet{}), std::runtime_error);
}

TEST(SimPlatform, FindsWorldsByBareNameAndHovers) {
  auto p = makeSim("paper_duct");
  EXPECT_TRUE(p->info().simulated);
  EXPECT_DOUBLE_EQ(p->update_rate_hz(), 1000.0);
  EXPECT_GT(p->info().thrust_coefficient, 0.0);
  const Eigen::Vector3d start = p->groundTruth()->pose.position;
  // Hover setpoint (g e3, no yaw rate) for 2 s: with the FC's 2 % c_f error
  // the vehicle sinks slowly (a = -0.02 g -> ~0.4 m in 2 s; drag limits it).
  Setpoint sp;
  for (int k = 1; k <= 400; ++k) {
    p->command(sp);
    p->update(k * 0.005);
  }
  const auto g = p->groundTruth();
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->t_s, 2.0, 1e-6);
  EXPECT_LT((g->pose.position - start).head<2>().norm(), 0.05);
  EXPECT_LT(std::abs(g->pose.position.z() - start.z()), 0.5);
  // Telemetry is the (noisy, delayed) odometry, close to truth.
  EXPECT_LT((p->telemetry().pose.position - g->pose.position).norm(), 0.05);
  EXPECT_NEAR(p->telemetry().imu_specific_force_body.z(), kGravity, 0.6);
  // A-scans arrive at the payload rate.
  int n = 0;
  for (int k = 401; k <= 600; ++k) {
    p->command(sp);
    p->update(k * 0.005);
    if (p->takeNdtReading()) ++n;
  }
  EXPECT_NEAR(n, 20, 1);
}

// The seed is the run's (ComponentContext::seed at activate), not a parameter:
// activating with seed s gives exactly the noise of a simulator built with s.
TEST(SimPlatform, SeedComesFromTheComponentContext) {
  const auto fly = [](Platform& p) {
    Setpoint sp;
    for (int k = 1; k <= 100; ++k) {
      p.command(sp);
      p.update(k * 0.005);
    }
    return p.telemetry().pose.position;
  };
  const auto activated = [&](unsigned seed) {
    auto p = makeSim("paper_duct");
    ComponentContext ctx;
    ctx.seed = seed;
    p->activate(ctx);
    return fly(*p);
  };
  SimOptions o;
  o.seed = 7;
  auto built = makeSim("paper_duct");  // for its (completed) world
  SimPlatform direct(dynamic_cast<SimPlatform&>(*built).world(), o);
  EXPECT_EQ(activated(7), fly(direct));
  EXPECT_EQ(activated(7), activated(7));
  EXPECT_NE(activated(7), activated(8));

  plugin::Registry reg;
  aerondt_plugin_descriptor_sim()->register_components(&reg);
  ParamSet with_seed;
  with_seed.set("world", std::string("paper_duct"));
  with_seed.set("seed", std::int64_t{3});
  EXPECT_THROW((void)reg.create<Platform>("sim", with_seed), std::runtime_error);

  ComponentContext late;
  late.seed = 9;
  EXPECT_THROW(direct.activate(late), std::invalid_argument);  // after the first step
}

TEST(SimPlatform, ExposesWorldForSetEnabled) {
  auto p = makeSim("paper_duct");
  auto* sp = dynamic_cast<SimPlatform*>(p.get());
  ASSERT_NE(sp, nullptr);
  EXPECT_TRUE(sp->world().setEnabled("duct", false));
  EXPECT_FALSE(sp->world().setEnabled("no_such_thing", false));
}

TEST(SimPlatform, CouplantReservoirRunsOut) {
  auto p = makeSim("plant");
  const Status bad = p->dispenseCouplant(-1.0);
  EXPECT_EQ(bad.code(), StatusCode::InvalidInput);
  EXPECT_FALSE(bad.reason().empty());
  int ok = 0;
  for (int i = 0; i < 20 && p->dispenseCouplant(1.0).ok(); ++i) ++ok;
  EXPECT_EQ(ok, 10);  // 10 ml reservoir
  const Status empty = p->dispenseCouplant(1.0);
  EXPECT_EQ(empty.code(), StatusCode::Unavailable);
  EXPECT_NE(empty.reason().find("empty"), std::string::npos) << empty;
}

}  // namespace
}  // namespace aerondt::sim
