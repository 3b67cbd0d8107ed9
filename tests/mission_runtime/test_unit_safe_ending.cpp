// The supervisor's landing in place (supervisor/safe_ending.cpp) on the
// kinematic fake vehicle of fakes.hpp, standing on a floor.
#include "fakes.hpp"
#include "supervisor/safe_ending.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <utility>

namespace aerondt::test {
namespace {

/// A MissionContext over the fake controller and platform, ticked by hand
/// at the 200 Hz control rate.
class Ctx final : public MissionContext {
 public:
  Ctx() : ctrl_(&log_), plat_(&log_, &ctrl_, false) {
    info_.cage_radius_m = 0.2;
    ReferenceState h;
    h.position = {1.0, 0.0, 3.0};
    ctrl_.hold(h);
    for (int i = 0; i < 10; ++i) advance();
  }
  void advance() {
    t_ += 0.005;
    ctrl_.updateReference(t_);
    plat_.update(t_);
  }
  FakePlatform& plat() { return plat_; }

  [[nodiscard]] double now_s() const override { return t_; }
  [[nodiscard]] const Telemetry& telemetry() const override { return plat_.telemetry(); }
  [[nodiscard]] const VehicleInfo& vehicle() const override { return info_; }
  Platform& platform() override { return plat_; }
  InteractionController& controller() override { return ctrl_; }
  NdtSensor* ndtSensor() override { return nullptr; }
  ApproachPlanner* planner() override { return nullptr; }
  [[nodiscard]] std::shared_ptr<const WorldMap> map() const override { return nullptr; }
  [[nodiscard]] const Target* currentTarget() const override { return nullptr; }
  std::map<std::string, ParamValue>& blackboard() override { return bb_; }
  void reportMeasurement(const NdtMeasurement&) override {}
  void event(const std::string&, const std::string&) override {}

 private:
  CallLog log_;
  FakeController ctrl_;
  FakePlatform plat_;
  VehicleInfo info_;
  double t_ = 0.0;
  std::map<std::string, ParamValue> bb_;
};

// Odometry wandering on the floor (+-5 cm here) restarted the touchdown's stop over
// and over, each time with the reference nearer its goal below the floor:
// the gap since the stop never reached kTouchdownGapM and the vehicle sat
// there, thrusting less and less, until its cage struck the floor at 62 N
// (plant campaign seed 105). The reference well below a vehicle that has
// stopped is a touchdown too.
TEST(SafeEnding, LandsInPlaceOnAFloorWithWanderingOdometry) {
  // The cage (0.2 m) resting on the ground; then the same with the odometry
  // 1.5 cm low and wandering +-5 cm (the descent's goal, 0.1 m below the
  // cage on the ground, only 8.5 cm below where the odometry has the floor).
  for (const auto& [floor, noise] : {std::pair{0.2, 0.0}, std::pair{0.185, 0.05}}) {
    SCOPED_TRACE(noise);
    Ctx ctx;
    ctx.plat().floor_z = floor;
    ctx.plat().z_noise_m = noise;
    double t_floor = -1.0;  // when the reference passed below the floor
    const auto advance = [&] {
      ctx.advance();
      if (t_floor < 0.0 && ctx.controller().state().nominal.position.z() < floor) t_floor = ctx.now_s();
    };
    const std::string r = mission::supervisor::landInPlace(ctx, advance, [] { return false; });
    EXPECT_EQ(r.rfind("landed in place", 0), 0u) << r;
    EXPECT_FALSE(ctx.plat().armed) << r;
    ASSERT_GT(t_floor, 0.0);
    // Touched down within 1.5 s of the reference reaching the floor, plus
    // the kTouchdownHoldS the offset must last (then the motors' spin-down
    // watch).
    EXPECT_LT(ctx.now_s() - mission::supervisor::kDisarmedWatchS - t_floor,
              1.5 + mission::supervisor::kTouchdownHoldS) << r;
  }
}

// A slow vehicle lagging its descent by 10 cm (the reference at 0.3 m/s)
// that pauses for 0.2 s on the way down (its vertical loop rocking) is
// still in the air: the stop must last before an offset from the reference
// counts as a touchdown. Taken as one at once, the motors went off at
// 0.5 m and the vehicle fell (plant campaign seed 208: 364 N on the floor).
TEST(SafeEnding, APauseInTheAirIsNoTouchdown) {
  Ctx ctx;
  ctx.plat().floor_z = 0.2;
  // The lag once the descent runs at its speed, the pause 0.5 s later.
  double z_at_touchdown = -1.0;  // the body's height when the motors went off
  const auto advance = [&] {
    ctx.advance();
    if (z_at_touchdown < 0.0 && !ctx.plat().armed) z_at_touchdown = ctx.telemetry().pose.position.z();
    if (!ctx.plat().pause_s && ctx.controller().state().nominal.velocity.z() < -0.9 * mission::supervisor::kDescentMps) {
      ctx.plat().lag_s = 0.35;  // 10 cm behind at 0.3 m/s
      ctx.plat().pause_s = std::pair{ctx.now_s() + 0.5, ctx.now_s() + 0.7};
    }
  };
  const std::string r = mission::supervisor::landInPlace(ctx, advance, [] { return false; });
  EXPECT_EQ(r.rfind("landed in place", 0), 0u) << r;
  // On the floor, not at the pause.
  EXPECT_NEAR(z_at_touchdown, 0.2, 0.02) << r;
  EXPECT_FALSE(ctx.plat().armed) << r;
}

// Landing in place comes down at kDescentMps to kFlareM above the cage
// resting on a floor at z = 0, then at kTouchdownDescentMps: a slow vehicle
// lagging a 0.3 m/s descent all the way met the floor at 0.32 m/s (60.7 N,
// paper campaign seed 1119). The reference's speed below and above is what
// the landing decides.
TEST(SafeEnding, LandingInPlaceSlowsBelowTheFlareHeight) {
  Ctx ctx;
  ctx.plat().floor_z = 0.2;  // the cage (0.2 m) resting on the ground at z = 0
  const double flare_z = 0.2 + mission::supervisor::kFlareM;
  double low = 0.0, high = 0.0;
  const auto advance = [&] {
    ctx.advance();
    const ReferenceState& r = ctx.controller().state().reference;
    double& fastest = r.position.z() < flare_z - 0.02 ? low : high;
    fastest = std::max(fastest, -r.velocity.z());
  };
  const std::string r = mission::supervisor::landInPlace(ctx, advance, [] { return false; });
  EXPECT_EQ(r.rfind("landed in place", 0), 0u) << r;
  EXPECT_GT(high, 0.9 * mission::supervisor::kDescentMps);
  EXPECT_GT(low, 0.9 * mission::supervisor::kTouchdownDescentMps);
  EXPECT_LE(low, mission::supervisor::kTouchdownDescentMps + 1e-6);
}

}  // namespace
}  // namespace aerondt::test
