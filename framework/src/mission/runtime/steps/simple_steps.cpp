// Hover (hold the current nominal position for duration_s), Wait (let time
// pass, the controller keeps whatever it follows), ReturnHome (to the pose at
// start) and Land (descend to ground_z_m).
#include "step_base.hpp"
#include "steps.hpp"

#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/mission/builtin_steps.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aerondt::mission::detail {

namespace {

class Hover final : public StepBase {
 public:
  Hover(const ParamSet& p, bool hold) : StepBase(hold ? "Hover" : "Wait", p, false), hold_(hold) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    if (hold_) holdHere(ctx);
    return std::nullopt;
  }
  StepResult onTick(MissionContext& ctx) override {
    return elapsed_s(ctx) >= params().real("duration_s") ? StepResult::success()
                                                          : StepResult::running();
  }
  bool hold_;
};

class ReturnHome final : public StepBase {
 public:
  explicit ReturnHome(const ParamSet& p) : StepBase("ReturnHome", p, false) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    auto& b = ctx.blackboard();
    auto pit = b.find(bb::kHomePosition);
    if (pit == b.end() || !std::holds_alternative<Eigen::Vector3d>(pit->second)) {
      return std::string("no_home: the runtime recorded no home pose");
    }
    home_ = std::get<Eigen::Vector3d>(pit->second);
    auto yit = b.find(bb::kHomeYawRad);
    home_yaw_ = (yit != b.end() && std::holds_alternative<double>(yit->second))
                    ? std::get<double>(yit->second)
                    : ctx.controller().state().nominal.yaw_rad;
    ctx.controller().enableAdmittance(false);
    const MoveLimits lim{params().real("max_vel_mps"), params().real("max_acc_mps2")};
    if (ApproachPlanner* planner = ctx.planner(); planner && params().flag("use_planner")) {
      const PlanResult r = planner->plan(ctx.telemetry().pose, Pose::fromYaw(home_, home_yaw_),
                                         Deadline::in(params().real("planning_time_s")));
      if (r.ok() && !r.trajectory.empty()) {
        ctx.controller().setTrajectory(r.trajectory, ctx.now_s());
        return std::nullopt;
      }
      // No planned path: the straight line only where the map shows it clear
      // (the planner refuses a start inside its inflated margin, which a
      // vehicle just off a pipe or hovering low over the floor is); else
      // hold here and fail, and the Land after it lands in place. Never a
      // straight line through the plant.
      const double need = ctx.vehicle().cage_radius_m + params().real("straight_clearance_m");
      const Eigen::Vector3d from = ctx.controller().state().nominal.position;
      if (auto blocked = straightBlocked(*planner, from, home_, need)) {
        holdHere(ctx);
        return "no_path_home: planner " + r.status.toString() +
               fmt::format("; the straight line home ({:.2f}, {:.2f}, {:.2f}) -> ({:.2f}, {:.2f}, {:.2f}) ",
                           from.x(), from.y(), from.z(), home_.x(), home_.y(), home_.z()) +
               *blocked + ": holding, then landing in place";
      }
      ctx.event("warning", "ReturnHome: planner " + r.status.toString() +
                               fmt::format("; the straight line home keeps {:.2f} m from the map: flying it", need));
    }
    return flyTo(ctx, home_, home_yaw_, lim);
  }
  /// Where the segment a -> b comes closer to the planner's map than it may
  /// (sampled at half a 10 cm voxel), or nullopt when it keeps clear: never
  /// more than kSlackM (the grid's step) below the best clearance so far,
  /// capped at `need`. Once clear the cage so never meets the map; a start
  /// already closer (a vehicle just off a pipe, or taken off after a battery
  /// swap beside what a scan put 0.12 m from home) may leave, and moving away
  /// cannot meet anything the start did not already touch.
  static std::optional<std::string> straightBlocked(const ApproachPlanner& planner,
                                                    const Eigen::Vector3d& a,
                                                    const Eigen::Vector3d& b, double need) {
    constexpr double kSlackM = 0.1;  // a 10 cm voxel: the distance steps with the grid
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.05)));
    double floor_m = std::min(need, planner.clearance(a, need)) - kSlackM;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / n);
      const double c = planner.clearance(p, need);
      if (!(c >= floor_m)) {
        return fmt::format("comes within {:.2f} m (< {:.2f} m) of the map at ({:.2f}, {:.2f}, {:.2f})",
                           c, need, p.x(), p.y(), p.z());
      }
      floor_m = std::max(floor_m, std::min(need, c) - kSlackM);  // never closer again
    }
    return std::nullopt;
  }
  StepResult onTick(MissionContext& ctx) override {
    const double err = (ctx.telemetry().pose.position - home_).norm();
    return arrived(ctx, params().real("position_tol_m"), 0.1) && err < params().real("position_tol_m")
               ? StepResult::success()
               : StepResult::running();
  }
  [[nodiscard]] std::string timeoutReason() const override { return "home_timeout"; }
  Eigen::Vector3d home_ = Eigen::Vector3d::Zero();
  double home_yaw_ = 0.0;
};

class Land final : public StepBase {
 public:
  explicit Land(const ParamSet& p) : StepBase("Land", p, false) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    ctx.controller().enableAdmittance(false);
    const ReferenceState& nom = ctx.controller().state().nominal;
    // The cage bottom touches the ground when the body is one cage radius
    // above it; the descent aims kBelowGroundM below that, so it ends on the
    // ground: aiming at the touching height, "arrived" within 5 cm of it
    // counted as landed while the vehicle still hovered there, and the
    // disarm after it dropped the vehicle (a sortie landing: 61 N).
    goal_ = nom.position;
    goal_.z() = params().real("ground_z_m") + ctx.vehicle().cage_radius_m - kBelowGroundM;
    slow_since_.reset();
    return flyTo(ctx, goal_, nom.yaw_rad, {params().real("descent_mps"), 0.25});
  }
  StepResult onTick(MissionContext& ctx) override {
    const Telemetry& tel = ctx.telemetry();
    if (arrived(ctx, 0.05, 0.05)) return done(ctx);
    // Touched down on something above the expected ground: stopped while the
    // nominal is still below the vehicle.
    const bool below = ctx.controller().state().nominal.position.z() < tel.pose.position.z() - 0.05;
    if (below && std::abs(tel.twist.linear_world.z()) < 0.02) {
      if (!slow_since_) slow_since_ = ctx.now_s();
      if (ctx.now_s() - *slow_since_ > 1.0) return done(ctx);
    } else {
      slow_since_.reset();
    }
    return StepResult::running();
  }
  StepResult done(MissionContext& ctx) {
    ReferenceState h;
    h.position = ctx.telemetry().pose.position;
    h.yaw_rad = ctx.telemetry().pose.yaw_rad();
    ctx.controller().hold(h);  // do not keep pushing into the ground
    return StepResult::success();
  }
  [[nodiscard]] std::string timeoutReason() const override { return "land_timeout"; }
  static constexpr double kBelowGroundM = 0.1;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  std::optional<double> slow_since_;
};

}  // namespace

std::vector<ParamDecl> hoverParams() {
  return {
      ParamDecl::real("duration_s", 2.0, "s", "how long", 0.0, 3600.0),
      ParamDecl::real("timeout_s", 3600.0, "s", "upper bound", 1.0, 36000.0),
  };
}
std::unique_ptr<MissionStep> makeHover(const ParamSet& p) { return std::make_unique<Hover>(p, true); }
std::unique_ptr<MissionStep> makeWait(const ParamSet& p) { return std::make_unique<Hover>(p, false); }

std::vector<ParamDecl> returnHomeParams() {
  return {
      ParamDecl::real("max_vel_mps", 0.5, "m/s", "trajectory speed limit (Table I)", 0.05, 3.0),
      ParamDecl::real("max_acc_mps2", 0.25, "m/s^2", "trajectory acceleration limit (Table I)", 0.05, 5.0),
      ParamDecl::real("position_tol_m", 0.1, "m", "arrival tolerance", 0.01, 2.0),
      ParamDecl::flag("use_planner", true, "plan through the mission's ApproachPlanner if it has one"),
      ParamDecl::real("planning_time_s", 5.0, "s", "planner compute-time limit", 0.1, 120.0),
      ParamDecl::real("straight_clearance_m", 0.10, "m",
                      "when the planner finds no path: the straight line home is flown only if it keeps "
                      "the cage this far from the map along all its length (else hold, fail no_path_home, land in place)",
                      0.0, 2.0),
      ParamDecl::real("timeout_s", 300.0, "s", "fails with home_timeout after this", 1.0, 36000.0),
  };
}
std::unique_ptr<MissionStep> makeReturnHome(const ParamSet& p) {
  return std::make_unique<ReturnHome>(p);
}

std::vector<ParamDecl> landParams() {
  return {
      ParamDecl::real("ground_z_m", 0.0, "m", "height of the ground below the vehicle", -100.0, 100.0),
      ParamDecl::real("descent_mps", 0.3, "m/s", "descent speed limit", 0.05, 2.0),
      ParamDecl::real("timeout_s", 120.0, "s", "fails with land_timeout after this", 1.0, 3600.0),
  };
}
std::unique_ptr<MissionStep> makeLand(const ParamSet& p) { return std::make_unique<Land>(p); }

}  // namespace aerondt::mission::detail
