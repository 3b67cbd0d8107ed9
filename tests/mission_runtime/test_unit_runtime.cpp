// VehicleRuntime wiring (tick order, rates, logs, timeout / guard / stop
// handling, per-target summary) and the built-in state machine on a
// kinematic fake vehicle with a virtual wall spring.
#include "fakes.hpp"
#include "maneuvers.hpp"

#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/mission/builtin_steps.hpp"
#include "aerondt/mission/vehicle_runtime.hpp"
#include "aerondt/plugin/registry.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace aerondt::test {
namespace {

std::string outDir(const std::string& name) {
  const auto d = std::filesystem::path(AERONDT_TEST_OUT_DIR) / name;
  std::filesystem::remove_all(d);
  return d.string();
}

/// flight.csv rows (of `out_dir`) from t >= t0_s: the named columns, in order.
std::vector<std::vector<double>> flightAfter(const std::string& out_dir, double t0_s,
                                             const std::vector<std::string>& names) {
  std::ifstream f(std::filesystem::path(out_dir) / "flight.csv");
  std::string line;
  std::vector<std::vector<double>> out;
  if (!std::getline(f, line)) return out;
  std::vector<std::string> head;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) head.push_back(line);
  std::vector<std::size_t> idx;
  for (const std::string& n : names) {
    idx.push_back(static_cast<std::size_t>(std::find(head.begin(), head.end(), n) - head.begin()));
  }
  const auto it = static_cast<std::size_t>(std::find(head.begin(), head.end(), "t_s") - head.begin());
  while (std::getline(f, line)) {
    std::vector<double> v;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) v.push_back(std::atof(line.c_str()));
    if (v.size() < head.size() || v[it] < t0_s) continue;
    std::vector<double> row;
    for (std::size_t i : idx) row.push_back(i < v.size() ? v[i] : std::nan(""));
    out.push_back(std::move(row));
  }
  return out;
}

struct Rig {
  CallLog log;
  FakeController* ctrl = nullptr;
  FakePlatform* plat = nullptr;
  std::unique_ptr<mission::VehicleRuntime> rt;
  plugin::Registry reg;
  Target target;

  explicit Rig(const std::string& out, bool truth = true, double wall_x = 2.0,
               std::unique_ptr<ApproachPlanner> planner = nullptr) {
    auto c = std::make_unique<FakeController>(&log);
    c->wall_x_m = wall_x;
    ctrl = c.get();
    auto p = std::make_unique<FakePlatform>(&log, ctrl, truth);
    plat = p.get();
    mission::RuntimeConfig cfg;
    cfg.out_dir = out;
    rt = std::make_unique<mission::VehicleRuntime>(cfg, std::move(p), std::move(c),
                                                   std::make_unique<FakeNdt>(), std::move(planner), nullptr);
    mission::registerBuiltinSteps(reg);
    target.id = "t0";
    target.position = {2.0, 0.0, 1.4};
    target.normal = {-1, 0, 0};
  }
  StepResult run(const std::string& element, ParamSet p = {}, double timeout_s = 120.0) {
    auto step = reg.create<MissionStep>(element, p);
    return rt->run(*step, timeout_s);
  }
};

/// Counts ticks; succeeds after `n` (never if n < 0); records halt.
class CountingStep final : public MissionStep {
 public:
  explicit CountingStep(int n) : n_(n) {}
  void start(MissionContext& ctx) override { ctx.event("state", "Hover"); }
  StepResult tick(MissionContext&) override {
    ++ticks;
    return n_ >= 0 && ticks >= n_ ? StepResult::success() : StepResult::running();
  }
  void halt(MissionContext&) override { ++halts; }
  int ticks = 0, halts = 0;

 private:
  int n_;
};

std::vector<std::string> readLines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream f(path);
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

TEST(VehicleRuntime, RunsModulesInTheDocumentedOrderAndRates) {
  Rig rig(outDir("order"));
  rig.log.calls.clear();
  CountingStep step(50);  // 50 ticks at 50 Hz = 1 s
  const StepResult r = rig.rt->run(step, 10.0);
  EXPECT_EQ(r.state, StepState::Success);
  EXPECT_EQ(step.ticks, 50);
  // 1 s at 1 kHz: platform every tick, estimator 100 Hz, reference 50 Hz,
  // control 200 Hz (the step succeeds in the tick at t = 0.98 s).
  EXPECT_EQ(rig.log.count('P'), 981);
  EXPECT_EQ(rig.log.count('E'), 99);
  EXPECT_EQ(rig.log.count('R'), 50);
  EXPECT_EQ(rig.log.count('S'), 197);
  EXPECT_EQ(rig.log.count('C'), 197);
  // Order within the first tick: platform, estimator, reference, control.
  std::string first;
  for (const auto& [c, t] : rig.log.calls)
    if (t == 0.0) first += c;
  EXPECT_EQ(first, "PERSC");
}

TEST(VehicleRuntime, WritesFlightTruthAndEventLogs) {
  const std::string dir = outDir("logs");
  {
    Rig rig(dir);
    CountingStep step(25);
    (void)rig.rt->run(step, 10.0);
    rig.rt->flushLogs();
  }
  const auto flight = readLines(dir + "/flight.csv");
  ASSERT_GT(flight.size(), 1u);
  for (const char* col : {"t_s,", ",state,", ",pd_x,", ",pr_x,", ",fx,", ",bias_x,", ",sp_ax,",
                          ",w1,", ",ndt_good_stable,", ",ndt_thickness_mm,", ",roll,"}) {
    EXPECT_NE(flight[0].find(col), std::string::npos) << col;
  }
  // The 25th step tick is at t = 0.48 s: rows at 200 Hz for t = 0 .. 0.48 s.
  EXPECT_EQ(flight.size() - 1, 97u);
  const auto truth = readLines(dir + "/truth.csv");
  EXPECT_EQ(truth.size(), flight.size());
  EXPECT_NE(truth[0].find("magnet_attached"), std::string::npos);
  const auto events = readLines(dir + "/events.jsonl");
  std::set<std::string> kinds;
  for (const auto& l : events) kinds.insert(nlohmann::json::parse(l).at("kind").get<std::string>());
  EXPECT_TRUE(kinds.count("start") && kinds.count("state") && kinds.count("step"));
}

TEST(VehicleRuntime, NoTruthFileWithoutGroundTruth) {
  const std::string dir = outDir("no_truth");
  {
    Rig rig(dir, /*truth=*/false);
    rig.rt->idle(0.1);
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/flight.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/truth.csv"));
}

TEST(VehicleRuntime, TimeoutGuardAndStopHaltTheStep) {
  Rig rig(outDir("halt"));
  {
    CountingStep step(-1);
    const StepResult r = rig.rt->run(step, 0.5);
    EXPECT_EQ(r.state, StepState::Failure);
    EXPECT_EQ(r.status.reason().rfind("timeout", 0), 0u) << r.status.reason();
    EXPECT_EQ(r.status.code(), StatusCode::Timeout);
    EXPECT_EQ(step.halts, 1);
    EXPECT_NEAR(step.ticks, 25, 1);
  }
  {
    const double t0 = rig.rt->now_s();
    rig.rt->addGuard("geofence", [t0](const MissionContext& c) -> Status {
      if (c.now_s() - t0 > 0.2) return Status::aborted("outside the box");
      return {};
    });
    CountingStep step(-1);
    const StepResult r = rig.rt->run(step, 10.0);
    EXPECT_EQ(r.status.reason(), "guard geofence: outside the box");
    EXPECT_EQ(r.status.code(), StatusCode::Aborted);  // the guard's code
    EXPECT_EQ(step.halts, 1);
  }
}

TEST(VehicleRuntime, StopRequestHaltsSafely) {
  Rig rig(outDir("stop"));
  CountingStep step(-1);
  int polls = 0;
  const StepResult r = rig.rt->run(step, 10.0, [&] { return ++polls > 100; });
  EXPECT_EQ(r.status.reason(), "stopped");
  EXPECT_EQ(r.status.code(), StatusCode::Cancelled);
  EXPECT_EQ(step.halts, 1);
}

TEST(BuiltinSteps, AreRegisteredWithTimeoutsAndUnits) {
  plugin::Registry reg;
  mission::registerBuiltinSteps(reg);
  for (const char* name : {"Approach", "PrepareContact", "MoveForward", "Contact", "Measure",
                           "Detach", "Hover", "Wait", "ReturnHome", "Land"}) {
    const auto* info = reg.find<MissionStep>(name);
    ASSERT_NE(info, nullptr) << name;
    bool has_timeout = false;
    for (const auto& d : info->params) {
      has_timeout = has_timeout || d.name == "timeout_s";
      if (d.type == ParamType::Double) {
        // Units in the names: every numeric attribute ends with its unit.
        const auto u = d.name.substr(d.name.rfind('_') + 1);
        EXPECT_TRUE(std::set<std::string>({"s", "m", "n", "mps", "mps2", "deg", "dps", "ml", "npm", "mpns", "mm"}).count(u))
            << name << "." << d.name;
        EXPECT_FALSE(d.help.empty());
      }
    }
    EXPECT_TRUE(has_timeout) << name;
  }
}

TEST(BuiltinSteps, FullInspectionOnAKinematicVehicle) {
  Rig rig(outDir("kinematic"));
  rig.rt->setCurrentTarget(&rig.target);
  EXPECT_EQ(rig.run("Approach").state, StepState::Success);
  // Standoff: tip 0.5 m off x = 2, facing +x.
  EXPECT_NEAR(rig.rt->telemetry().pose.position.x() + 0.25, 1.5, 0.05);
  EXPECT_EQ(rig.run("PrepareContact").state, StepState::Success);
  EXPECT_EQ(rig.ctrl->bias_begin, 1);
  EXPECT_EQ(rig.ctrl->bias_end, 1);
  EXPECT_TRUE(rig.ctrl->state().admittance_enabled);
  // The kinematic vehicle's probe is rigid (no mount spring in series).
  ParamSet rigid;
  rigid.set("mount_stiffness_npm", 0.0);
  // Its wall is a 30 N/m spring, as soft as the admittance: the tip is
  // already f / 30 m into it when the contact is detected, which a re-based
  // goal (made for walls far stiffer than the admittance) would add to the
  // depth. The depth from the target, as the paper's.
  rigid.set("rebase_on_contact", false);
  const StepResult mf = rig.run("MoveForward", rigid);
  ASSERT_EQ(mf.state, StepState::Success) << mf.status.reason();
  // Goal depth force_n / K = 2 / 30 m beyond the surface: the wall spring
  // (30 N/m) then pushes 2 N.
  EXPECT_NEAR(-rig.ctrl->state().force_estimate_world.x(), 2.0, 0.05);
  const StepResult ms = rig.run("Measure");
  ASSERT_EQ(ms.state, StepState::Success) << ms.status.reason();
  EXPECT_EQ(rig.plat->couplant, 1);
  // The detach twist ends back at the standoff with the yaw restored.
  rig.ctrl->wall_x_m = 1e9;  // a kinematic vehicle has no magnet: release at once
  const StepResult dt = rig.run("Detach");
  ASSERT_EQ(dt.state, StepState::Success) << dt.status.reason();
  EXPECT_NEAR(rig.rt->telemetry().pose.position.x() + 0.25, 1.5, 0.1);
  EXPECT_FALSE(rig.ctrl->state().admittance_enabled);
  const mission::TargetSummary s = rig.rt->takeTargetSummary();
  EXPECT_TRUE(s.measured);
  EXPECT_DOUBLE_EQ(s.thickness_mm, 3.0);
  EXPECT_NEAR(s.force_mean_n, 2.0, 0.05);
  EXPECT_LT(s.force_std_n, 0.05);
  EXPECT_LT(s.contact_yz_error_m, 1e-3);
  EXPECT_GT(s.good_stable_fraction, 0.8);
  EXPECT_DOUBLE_EQ(s.thickness_truth_mm, 3.0);
  EXPECT_EQ(rig.run("ReturnHome").state, StepState::Success);
  EXPECT_NEAR((rig.rt->telemetry().pose.position - rig.rt->homePose().position).norm(), 0.0, 0.1);
}

/// Refuses every plan (as OMPL does for a start inside its inflated
/// margin); the map is one vertical pillar of radius r at (x, y).
class PillarPlanner final : public ApproachPlanner {
 public:
  PillarPlanner(double x, double y, double r) : x_(x), y_(y), r_(r) {}
  void setMap(std::shared_ptr<const WorldMap>) override {}
  PlanResult plan(const Pose&, const Pose&, const Deadline&) override {
    PlanResult r;
    r.status = Status::invalidStart("start in collision");
    return r;
  }
  double clearance(const Eigen::Vector3d& p, double max_m) const override {
    return std::clamp(std::hypot(p.x() - x_, p.y() - y_) - r_, 0.0, max_m);
  }

 private:
  double x_, y_, r_;
};

// Issue 13's ladder: home on a planned path only. With no plan the straight
// line is flown only where the map keeps the cage clear along all of it;
// else the step holds and fails (the Land after it lands in place).
TEST(BuiltinSteps, ReturnHomeWithoutAPlanFliesOnlyAStraightLineTheMapShowsClear) {
  ParamSet no_planner;
  no_planner.set("use_planner", false);
  // Home (0.5, 0, 1.4); the Approach ends near (1.25, 0, 1.4). The pillar on
  // the line home, beside it, or just behind the start (closer than the
  // clearance wanted, as a vehicle just off a pipe is: it may move away).
  struct Case {
    const char* name;
    double x, y;
    bool blocked;
  };
  for (const Case& k : {Case{"on the line home", 0.9, 0.0, true}, Case{"beside it", 0.9, 1.0, false},
                        Case{"just behind the start", 1.45, 0.0, false}}) {
    SCOPED_TRACE(k.name);
    const bool blocked = k.blocked;
    Rig rig(outDir(std::string("home_") + (blocked ? "blocked" : "clear") + std::to_string(k.x)), true,
            2.0, std::make_unique<PillarPlanner>(k.x, k.y, 0.05));
    rig.rt->setCurrentTarget(&rig.target);
    ASSERT_EQ(rig.run("Approach", no_planner).state, StepState::Success);
    const Eigen::Vector3d before = rig.rt->telemetry().pose.position;
    ASSERT_GT((before - rig.rt->homePose().position).norm(), 0.5);
    const StepResult r = rig.run("ReturnHome");
    const Eigen::Vector3d after = rig.rt->telemetry().pose.position;
    if (blocked) {
      ASSERT_EQ(r.state, StepState::Failure);
      EXPECT_NE(r.status.reason().find("no_path_home"), std::string::npos) << r.status.reason();
      EXPECT_LT((after - before).norm(), 0.05);  // held where it was
    } else {
      ASSERT_EQ(r.state, StepState::Success) << r.status.reason();
      EXPECT_LT((after - rig.rt->homePose().position).norm(), 0.1);
    }
  }
}

// A force estimate over threshold_n that is no contact (a gust, near-wall
// turbulence: the fake's estimate carries 1.5 N toward the vehicle from the
// start, the tip 0.5 m off the wall): with a range sensor along the probe the
// contact waits until the sensor sees the wall within range_confirm_m of the
// tip; without one the force alone is taken as contact where it stands.
TEST(BuiltinSteps, ARangeSensorRefutesAForceThatIsNoContact) {
  for (const bool ranged : {true, false}) {
    SCOPED_TRACE(ranged);
    Rig rig(outDir(ranged ? "refute_ranged" : "refute_force_only"));
    if (ranged) rig.plat->range_wall_x = 2.0;
    rig.rt->setCurrentTarget(&rig.target);
    ASSERT_EQ(rig.run("Approach").state, StepState::Success);
    ASSERT_EQ(rig.run("PrepareContact").state, StepState::Success);
    rig.ctrl->extra_force = {-1.5, 0.0, 0.0};
    ParamSet p;
    p.set("mount_stiffness_npm", 0.0);
    p.set("rebase_on_contact", false);
    (void)rig.run("MoveForward", p);
    const auto cp = mission::detail::blackboardValue<Eigen::Vector3d>(*rig.rt, mission::bb::kContactPoint);
    ASSERT_TRUE(cp.has_value());
    rig.rt->flushLogs();
    bool refuted = false;
    for (const std::string& l : readLines(rig.rt->config().out_dir + "/events.jsonl")) {
      refuted = refuted || l.find("\"contact_refuted\"") != std::string::npos;
    }
    EXPECT_EQ(refuted, ranged);
    if (ranged) {
      // Within range_confirm_m (3 cm) and a tick's travel of the wall.
      EXPECT_GT(cp->x(), 2.0 - 0.03 - 0.005);
    } else {
      EXPECT_LT(cp->x(), 1.6);  // taken as contact about where it stood
    }
  }
}

// The nearest return ahead of the tip, along the probe, from the body frame
// alone; nothing from a stale frame or one without returns.
TEST(Maneuvers, RangeGapAheadOfTheTip) {
  VehicleInfo v;  // tip at (0.25, 0, 0)
  RangeFrame f;
  f.t_s = 10.0;
  f.zones = 2;
  f.origin_body = {0.1, 0.0, 0.05};
  f.direction_body[0] = Eigen::Vector3d::UnitX();
  f.direction_body[1] = Eigen::Vector3d(1.0, 0.3, 0.0).normalized();
  f.range_m[0] = 0.25;  // a wall 0.1 m ahead of the tip
  f.range_m[1] = std::nan("");
  auto g = mission::detail::rangeGapAhead(f, v, 10.05, 0.1);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(*g, 0.1, 1e-12);
  f.range_m[1] = 0.12 * std::sqrt(1.09);  // a nearer return off axis: 0.03 m behind the tip
  g = mission::detail::rangeGapAhead(f, v, 10.05, 0.1);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(*g, -0.03, 1e-12);
  EXPECT_FALSE(mission::detail::rangeGapAhead(f, v, 10.2, 0.1).has_value());  // stale
  f.range_m[0] = f.range_m[1] = std::nan("");
  EXPECT_FALSE(mission::detail::rangeGapAhead(f, v, 10.05, 0.1).has_value());  // no return
}

// A tip slid off a pipe's crest: the range sensor looks past the pipe at
// once. Two new frames in a row beyond the gap fire; a frame seen again is
// not new, one at the surface starts the count over, none at all is a gap.
TEST(Maneuvers, SurfaceWatchSeesTheProbeSlidOff) {
  VehicleInfo v;  // tip at (0.25, 0, 0)
  v.range_zones = 1;
  RangeFrame f;
  f.zones = 1;
  f.origin_body = {0.1, 0.0, 0.0};
  f.direction_body[0] = Eigen::Vector3d::UnitX();
  mission::detail::SurfaceWatch w;
  w.start();
  auto frame = [&](double t, double gap) {
    f.t_s = t;
    f.range_m[0] = std::isfinite(gap) ? 0.15 + gap : std::nan("");
    return w.update(f, v, t + 0.01, 0.03, 2);
  };
  EXPECT_FALSE(frame(1.0, 0.0));    // pressed
  EXPECT_FALSE(frame(1.033, 0.05)); // one frame past the crest
  EXPECT_FALSE(w.update(f, v, 1.05, 0.03, 2));  // the same frame again
  EXPECT_NEAR(w.gap_m(), 0.05, 1e-12);
  EXPECT_FALSE(frame(1.066, 0.01)); // back on the surface: the count starts over
  EXPECT_FALSE(frame(1.1, 0.05));
  EXPECT_TRUE(frame(1.133, std::nan("")));  // nothing at all: gone
  EXPECT_FALSE(std::isfinite(w.gap_m()));
  w.start();
  EXPECT_FALSE(frame(1.166, 0.05));
  f.t_s = 1.2;
  EXPECT_FALSE(w.update(f, v, 1.5, 0.03, 2));  // a new frame, but 0.3 s old: neither counts nor resets
  EXPECT_TRUE(frame(1.233, 0.05));             // the second gap seen
  w.start();
  v.range_zones = 0;  // no range sensor: never
  EXPECT_FALSE(frame(1.3, 0.05));
  EXPECT_FALSE(frame(1.333, 0.05));
}

TEST(BuiltinSteps, NoWallMeansNoContactAndABackOff) {
  Rig rig(outDir("nowall"), true, /*wall_x=*/1e9);
  rig.rt->setCurrentTarget(&rig.target);
  ASSERT_EQ(rig.run("Approach").state, StepState::Success);
  ASSERT_EQ(rig.run("PrepareContact").state, StepState::Success);
  const StepResult r = rig.run("MoveForward");
  EXPECT_EQ(r.state, StepState::Failure);
  EXPECT_EQ(r.status.reason().rfind("no_contact", 0), 0u) << r.status.reason();
  // Backed off: the probe tip at the standoff again.
  EXPECT_NEAR(rig.rt->telemetry().pose.position.x() + 0.25, 1.5, 0.1);
}

// A MoveForward stopped before its contact (the supervisor's abort, the
// user's stop) backs straight out: the detach twist swings the cage about a
// free probe sideways (campaign seed 1093: into the rods beside the duct).
TEST(BuiltinSteps, MoveForwardHaltedBeforeContactBacksOffStraight) {
  Rig rig(outDir("halt_free"), true, /*wall_x=*/1e9);
  rig.rt->setCurrentTarget(&rig.target);
  ASSERT_EQ(rig.run("Approach").state, StepState::Success);
  ASSERT_EQ(rig.run("PrepareContact").state, StepState::Success);
  const double yaw0 = rig.rt->telemetry().pose.yaw_rad();
  auto step = rig.reg.create<MissionStep>("MoveForward", ParamSet{});
  const double t0 = rig.rt->now_s();
  const StepResult r = rig.rt->run(*step, 120.0, [&] { return rig.rt->now_s() - t0 > 3.0; });
  EXPECT_EQ(r.state, StepState::Failure);
  rig.rt->flushLogs();
  // The back-off the runtime flew after the halt, from flight.csv.
  const auto rows = flightAfter(rig.rt->config().out_dir, t0 + 3.0, {"py", "yaw"});
  ASSERT_GT(rows.size(), 100u);
  double max_yaw_dev = 0.0, max_side = 0.0;
  for (const auto& v : rows) {
    max_yaw_dev = std::max(max_yaw_dev, std::abs(std::remainder(v[1] - yaw0, 2 * M_PI)));
    max_side = std::max(max_side, std::abs(v[0]));
  }
  EXPECT_LT(max_yaw_dev, 0.02);
  EXPECT_LT(max_side, 0.01);
  // Straight out with the admittance off: on, it would seek the force it
  // never found, its reference back toward the surface (the lunge of a probe
  // slid over a pipe's crest, plant campaign seed 3).
  EXPECT_FALSE(rig.ctrl->state().admittance_enabled);
}

// A Detach halted in its twist (an oscillation fault 1.3 s in, a stop) flies
// the twist on and then out to the standoff: holding where it was left the
// probe on the wall, and the landing in place dragged it down the wall
// (campaign seed 3117: the cage on the duct's edge at 18 N).
TEST(BuiltinSteps, DetachHaltedInItsTwistStillLeavesTheSurface) {
  for (const bool halted : {false, true}) {
    SCOPED_TRACE(halted ? "halted 1 s in" : "not halted");
    Rig rig(outDir(halted ? "detach_halted" : "detach_free"));
    rig.rt->setCurrentTarget(&rig.target);
    ASSERT_EQ(rig.run("Approach").state, StepState::Success);
    ASSERT_EQ(rig.run("PrepareContact").state, StepState::Success);
    ASSERT_EQ(rig.run("MoveForward").state, StepState::Success);
    // The probe tip's distance in front of the target's plane.
    const auto tipOff = [&rig] {
      const Pose& pose = rig.rt->telemetry().pose;
      const Eigen::Vector3d tip = pose.position + pose.orientation * rig.rt->vehicle().probe_tip_body;
      return rig.target.normal.normalized().dot(tip - rig.target.position);
    };
    ASSERT_LT(tipOff(), 0.02);  // on the wall
    auto step = rig.reg.create<MissionStep>("Detach", ParamSet{});
    const double t0 = rig.rt->now_s();
    const StepResult r =
        rig.rt->run(*step, 120.0, [&] { return halted && rig.rt->now_s() - t0 > 1.0; });
    EXPECT_EQ(r.state, halted ? StepState::Failure : StepState::Success) << r.status.reason();
    // Off the wall at the standoff (0.5 m) either way; the old halt held the
    // tip within centimetres of it.
    EXPECT_GT(tipOff(), 0.4);
  }
}

// A turbulent contact drops single A-scans while the wall reads the same on
// both sides (paper campaign seeds 1-200: 10 targets timed out in Measure, 6
// of them with every reading 3.000 mm but none without a break for hold_s).
// Measure bridges a dropout up to max_gap_s; a longer one, or a reading of
// another thickness, starts the stable run again.
TEST(BuiltinSteps, MeasureBridgesShortDropoutsAndRestartsAfterLongOnesOrAnotherWall) {
  struct Case {
    const char* what;
    std::vector<std::pair<double, double>> lost;  ///< from Measure's start, s
    double other_wall_from_s;                     ///< readings 3.1 mm from here
    double max_gap_s;                             ///< < 0: the default
    double min_s, max_s;                          ///< Measure's duration
    int bridged;                                  ///< dropouts in the ndt_gaps event
  };
  // hold_s 3; the fake sensor is stable 3 readings (60 ms) after a dropout.
  const std::vector<Case> cases = {
      {"two 0.1 s dropouts, bridged", {{1.0, 1.1}, {2.0, 2.1}}, 1e9, -1.0, 3.0, 3.3, 2},
      {"the same, strict (max_gap_s 0)", {{1.0, 1.1}, {2.0, 2.1}}, 1e9, 0.0, 5.1, 5.4, 0},
      {"a 0.6 s dropout restarts", {{1.0, 1.6}}, 1e9, -1.0, 4.6, 4.9, 0},
      {"another thickness restarts", {}, 1.5, -1.0, 4.5, 4.8, 0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Rig rig(outDir("measure_gaps"));
    rig.rt->setCurrentTarget(&rig.target);
    ASSERT_EQ(rig.run("Approach").state, StepState::Success);
    ASSERT_EQ(rig.run("PrepareContact").state, StepState::Success);
    ASSERT_EQ(rig.run("MoveForward").state, StepState::Success);
    const double t0 = rig.rt->now_s();
    rig.plat->reading_at = [&c, t0](double t) -> std::optional<double> {
      for (const auto& [a, b] : c.lost) {
        if (t - t0 >= a && t - t0 < b) return std::nullopt;
      }
      return t - t0 >= c.other_wall_from_s ? 3.1 : 3.0;
    };
    ParamSet p;
    p.set("hold_s", 3.0);
    if (c.max_gap_s >= 0.0) p.set("max_gap_s", c.max_gap_s);
    const StepResult r = rig.run("Measure", p);
    ASSERT_EQ(r.state, StepState::Success) << r.status.reason();
    const double took = rig.rt->now_s() - t0;
    EXPECT_GE(took, c.min_s);
    EXPECT_LE(took, c.max_s);
    const double expected = c.other_wall_from_s < 1e9 ? 3.1 : 3.0;
    EXPECT_NEAR(rig.rt->takeTargetSummary().thickness_mm, expected, 1e-6);
    rig.rt->flushLogs();
    int bridged = 0;
    for (const std::string& l : readLines(rig.rt->config().out_dir + "/events.jsonl")) {
      if (l.find("\"ndt_gaps\"") == std::string::npos) continue;
      bridged = std::atoi(l.substr(l.find(" with ") + 6).c_str());
    }
    EXPECT_EQ(bridged, c.bridged);
  }
}

/// Calls `each` every tick for `ticks` ticks, then succeeds.
class EachTick final : public MissionStep {
 public:
  EachTick(int ticks, std::function<void(MissionContext&)> each) : n_(ticks), each_(std::move(each)) {}
  void start(MissionContext&) override {}
  StepResult tick(MissionContext& ctx) override {
    each_(ctx);
    return ++k_ >= n_ ? StepResult::success() : StepResult::running();
  }

 private:
  int n_, k_ = 0;
  std::function<void(MissionContext&)> each_;
};

// A probe found free while the vehicle is already sent well out (a contact
// runaway's unload: the hold point 0.5 m off the surface, the body still at
// it) is not held at the odometry: that brought the reference back 0.5 m
// toward the surface while the body moved out briskly, and the swing back
// put the cage on a rod (paper campaign seed 7151, 30 N).
TEST(BuiltinSteps, AProbeFreedWhileSentWellOutIsNotPulledBack) {
  Rig rig(outDir("release_sent_out"));
  rig.rt->setCurrentTarget(&rig.target);
  ASSERT_EQ(rig.run("Approach").state, StepState::Success);
  ASSERT_EQ(rig.run("PrepareContact").state, StepState::Success);
  ASSERT_EQ(rig.run("MoveForward").state, StepState::Success);
  MissionContext& ctx = *rig.rt;
  mission::detail::ReleaseWatch watch(ctx, &rig.target);  // armed: on the surface
  const Eigen::Vector3d n = rig.target.normal.normalized();
  const Eigen::Vector3d body = ctx.telemetry().pose.position;
  // The unload's hold point 0.5 m out, then a back-off trajectory on out.
  ReferenceState h;
  h.position = body + 0.5 * n;
  h.yaw_rad = ctx.controller().state().nominal.yaw_rad;
  ctx.controller().hold(h);
  ASSERT_FALSE(mission::detail::flyTo(ctx, h.position + 0.1 * n, h.yaw_rad, {}));
  // The body lags 15 cm out (its tip, pressed into the fake's soft wall
  // before, 5 cm off the target's surface), no force along it: free.
  rig.plat->pinned_at = body + 0.15 * n;
  double nominal_ahead = 0.0;
  EachTick step(10, [&](MissionContext& c) {
    watch.update(c);
    nominal_ahead = n.dot(c.controller().state().nominal.position - c.telemetry().pose.position);
  });
  ASSERT_EQ(rig.rt->run(step, 5.0).state, StepState::Success);
  EXPECT_GT(nominal_ahead, 0.25);  // still headed out, not back at the body
}

TEST(BuiltinSteps, ExcessiveForceBacksOff) {
  Rig rig(outDir("force"));
  rig.rt->setCurrentTarget(&rig.target);
  ASSERT_EQ(rig.run("Approach").state, StepState::Success);
  ASSERT_EQ(rig.run("PrepareContact").state, StepState::Success);
  ParamSet p;
  p.set("force_n", 6.0);
  p.set("max_force_n", 3.0);
  const StepResult r = rig.run("MoveForward", p);
  EXPECT_EQ(r.status.reason().rfind("force_limit", 0), 0u) << r.status.reason();
  EXPECT_NEAR(rig.ctrl->state().force_estimate_world.x(), 0.0, 1e-9);  // off the wall
  EXPECT_GT(rig.rt->takeTargetSummary().max_force_n, 3.0);
}

TEST(BuiltinSteps, StepsWithoutATargetFailCleanly) {
  Rig rig(outDir("notarget"));
  for (const char* e : {"Approach", "MoveForward", "Measure", "Detach"}) {
    const StepResult r = rig.run(e);
    EXPECT_EQ(r.state, StepState::Failure) << e;
    EXPECT_EQ(r.status.reason().rfind("no_target", 0), 0u) << r.status.reason();
  }
}

}  // namespace
}  // namespace aerondt::test
