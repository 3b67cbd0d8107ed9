// Approach (paper state 2): fly to the pre-contact waypoint, the probe tip
// standoff_m off the target along its normal, body +x facing the surface.
// Through the mission's ApproachPlanner when there is one, else a straight
// minimum-snap move at the Table I limits.
#include "step_base.hpp"
#include "steps.hpp"

#include "aerondt/core/deadline.hpp"
#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/trajectory/min_snap.hpp"

#include <cmath>

namespace aerondt::mission::detail {

namespace {

class Approach final : public StepBase {
 public:
  explicit Approach(const ParamSet& p) : StepBase("Approach", p, false) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    const Target* t = target();
    if (!t) return "no_target: Approach needs a current target";
    settled_since_.reset();
    v_filt_.reset();
    // Free flight: the compliant reference is only wanted near the surface.
    ctx.controller().enableAdmittance(false);
    const double yaw0 = ctx.controller().state().nominal.yaw_rad;
    goal_ = standoffPose(*t, standoff_m_, ctx.vehicle(), yaw0);
    const MoveLimits lim{params().real("max_vel_mps"), params().real("max_acc_mps2")};
    ApproachPlanner* planner = ctx.planner();
    if (planner && params().flag("use_planner")) {
      const PlanResult r = planner->plan(ctx.telemetry().pose, goal_,
                                         Deadline::in(params().real("planning_time_s")));
      if (!r.ok()) {
        return std::string("planner_failed: ") + toString(r.status.code()) +
               (r.status.reason().empty() ? "" : " (" + r.status.reason() + ")");
      }
      if (!r.trajectory.empty()) {
        ctx.controller().setTrajectory(r.trajectory, ctx.now_s());
        ctx.event("plan", "planned approach, " + std::to_string(r.length_m) + " m" +
                              (r.note.empty() ? "" : " (" + r.note + ")"));
        return std::nullopt;
      }
      if (r.waypoints.size() >= 2) {  // path without timing: time it here
        std::vector<trajectory::Waypoint> wps;
        for (const auto& w : r.waypoints) wps.push_back({w, goal_.yaw_rad(), std::nullopt});
        wps.front().position = ctx.controller().state().nominal.position;
        wps.front().yaw_rad = yaw0;
        trajectory::MinSnapOptions opt;
        opt.max_vel_mps = lim.max_vel_mps;
        opt.max_acc_mps2 = lim.max_acc_mps2;
        const auto ms = trajectory::generateMinSnap(wps, opt);
        if (!ms.ok()) return "trajectory_failed: " + ms.status.reason();
        ctx.controller().setTrajectory(ms.trajectory, ctx.now_s());
        return std::nullopt;
      }
    }
    return flyTo(ctx, goal_.position, goal_.yaw_rad(), lim);
  }

  StepResult onTick(MissionContext& ctx) override {
    const Telemetry& tel = ctx.telemetry();
    // Settled is judged on a low-passed velocity: the odometry's velocity
    // noise alone (x3 on a poorer estimator) exceeds speed_tol_mps on many
    // samples of a vehicle at rest, and a raw-sample test never holds for
    // settle_s.
    const double tau = params().real("speed_filter_s");
    const Eigen::Vector3d& v = tel.twist.linear_world;
    if (!v_filt_ || !v_filt_->allFinite()) {
      v_filt_ = v;
    } else {
      const double dt = std::clamp(ctx.now_s() - last_t_, 0.0, 0.1);
      *v_filt_ += (tau > 0.0 ? dt / (tau + dt) : 1.0) * (v - *v_filt_);
    }
    last_t_ = ctx.now_s();
    const double pos_err = (tel.pose.position - goal_.position).norm();
    const double yaw_err = std::abs(std::remainder(tel.pose.yaw_rad() - goal_.yaw_rad(), 2 * M_PI));
    const bool ok = ctx.controller().state().trajectory_finished &&
                    pos_err < params().real("position_tol_m") &&
                    yaw_err < deg2rad(params().real("yaw_tol_deg")) &&
                    v_filt_->norm() < params().real("speed_tol_mps");
    if (!ok) {
      settled_since_.reset();
      return StepResult::running();
    }
    if (!settled_since_) settled_since_ = ctx.now_s();
    if (ctx.now_s() - *settled_since_ >= params().real("settle_s")) return StepResult::success();
    return StepResult::running();
  }

  [[nodiscard]] std::string timeoutReason() const override { return "approach_timeout"; }

  Pose goal_;
  std::optional<double> settled_since_;
  std::optional<Eigen::Vector3d> v_filt_;
  double last_t_ = 0.0;
};

}  // namespace

std::vector<ParamDecl> approachParams() {
  return {
      ParamDecl::real("standoff_m", 0.5, "m", "probe tip distance from the surface along the normal (paper: 0.5 m)", 0.1, 5.0),
      ParamDecl::real("max_vel_mps", 0.5, "m/s", "trajectory speed limit (Table I)", 0.05, 3.0),
      ParamDecl::real("max_acc_mps2", 0.25, "m/s^2", "trajectory acceleration limit (Table I)", 0.05, 5.0),
      ParamDecl::real("position_tol_m", 0.05, "m", "arrival tolerance of the body position", 0.005, 1.0),
      ParamDecl::real("yaw_tol_deg", 5.0, "deg", "arrival tolerance of the yaw", 0.5, 90.0),
      ParamDecl::real("speed_tol_mps", 0.05, "m/s", "settled when slower than this", 0.005, 1.0),
      ParamDecl::real("settle_s", 0.5, "s", "time within tolerance before success", 0.0, 10.0),
      ParamDecl::real("speed_filter_s", 0.3, "s", "time constant of the low-pass on the odometry velocity that speed_tol_mps is judged on (0 = raw samples)", 0.0, 5.0),
      ParamDecl::flag("use_planner", true, "plan through the mission's ApproachPlanner if it has one"),
      ParamDecl::real("planning_time_s", 5.0, "s", "planner compute-time limit", 0.1, 120.0),
      ParamDecl::real("timeout_s", 60.0, "s", "fails with approach_timeout after this", 1.0, 3600.0),
  };
}

std::unique_ptr<MissionStep> makeApproach(const ParamSet& p) { return std::make_unique<Approach>(p); }

}  // namespace aerondt::mission::detail
