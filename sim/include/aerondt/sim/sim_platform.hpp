// SimPlatform: the simulator behind the Platform interface, exactly as a real
// vehicle would look (info().simulated and groundTruth() are the only tells).
// The `sim` plugin (plugins/sim_platform) creates it from declared params;
// tests construct it directly and reach the world through simulator().
// Every noise source is seeded from ComponentContext::seed at activate().
#pragma once

#include "aerondt/core/params.hpp"
#include "aerondt/interfaces/platform.hpp"
#include "aerondt/sim/simulator.hpp"

#include <memory>
#include <vector>

namespace aerondt::sim {

class SimPlatform final : public Platform {
 public:
  SimPlatform(World world, const SimOptions& opts);
  /// From the plugin's parameters (see platformParams()).
  static std::unique_ptr<SimPlatform> fromParams(const ParamSet& params);
  /// The declared parameters of the `sim` Platform component.
  static std::vector<ParamDecl> platformParams();

  /// Reseeds the simulator's noise with ctx.seed (before the first update).
  void activate(const ComponentContext& ctx) override { sim_.reseed(ctx.seed); }
  [[nodiscard]] VehicleInfo info() const override { return sim_.info(); }
  [[nodiscard]] double update_rate_hz() const override { return 1.0 / sim_.dt(); }
  void update(double t_s) override { sim_.advanceTo(t_s); }
  [[nodiscard]] const Telemetry& telemetry() const override { return sim_.telemetry(); }
  void command(const Setpoint& sp) override { sim_.command(sp); }
  Status setArmed(bool armed) override {
    sim_.setArmed(armed);
    return {};
  }
  Status dispenseCouplant(double volume_ml) override { return sim_.dispenseCouplant(volume_ml); }
  [[nodiscard]] std::optional<RawNdtReading> takeNdtReading() override {
    return sim_.takeNdtReading();
  }
  [[nodiscard]] std::optional<GroundTruth> groundTruth() const override {
    return sim_.groundTruth();
  }

  [[nodiscard]] Simulator& simulator() { return sim_; }
  [[nodiscard]] World& world() { return sim_.world(); }

 private:
  Simulator sim_;
};

}  // namespace aerondt::sim
