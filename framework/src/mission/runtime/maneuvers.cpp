#include "maneuvers.hpp"

#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/trajectory/min_snap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace aerondt::mission::detail {

namespace {

Eigen::Matrix3d yawRotation(double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

/// Goal yaw unwrapped to the nearest equivalent of `from`, so min-snap turns the short way.
double unwrapNear(double from, double to) { return from + std::remainder(to - from, 2.0 * M_PI); }

std::optional<std::string> fly(MissionContext& ctx, std::vector<trajectory::Waypoint> wps,
                               const MoveLimits& limits) {
  trajectory::MinSnapOptions opt;
  opt.max_vel_mps = limits.max_vel_mps;
  opt.max_acc_mps2 = limits.max_acc_mps2;
  const trajectory::MinSnapResult r = trajectory::generateMinSnap(wps, opt);
  if (!r.ok() || r.trajectory.empty()) {
    return "trajectory_failed: " + (r.ok() ? std::string("empty trajectory") : r.status.reason());
  }
  ctx.controller().setTrajectory(r.trajectory, ctx.now_s());
  return std::nullopt;
}

trajectory::Waypoint startWaypoint(MissionContext& ctx) {
  const ReferenceState& nom = ctx.controller().state().nominal;
  trajectory::Waypoint w;
  w.position = nom.position;
  w.yaw_rad = nom.yaw_rad;
  // A move that starts while the previous one still runs keeps its velocity,
  // so the nominal stays continuous (no step in p_d fed to the admittance).
  if (!ctx.controller().state().trajectory_finished && nom.velocity.norm() > 1e-3) {
    w.velocity = nom.velocity;
  }
  return w;
}

}  // namespace

double facingYaw(const Eigen::Vector3d& normal, double fallback_yaw_rad) {
  const Eigen::Vector2d h(-normal.x(), -normal.y());
  if (h.norm() < 0.2) return fallback_yaw_rad;  // within ~78 deg of vertical: cannot face it
  return std::atan2(h.y(), h.x());
}

Eigen::Vector3d bodyForTip(const Eigen::Vector3d& tip_world, double yaw_rad, const VehicleInfo& v) {
  return tip_world - yawRotation(yaw_rad) * v.probe_tip_body;
}

Eigen::Vector3d tipFromPose(const Pose& pose, const VehicleInfo& v) {
  return pose.transform(v.probe_tip_body);
}

std::optional<double> rangeGapAhead(const RangeFrame& f, const VehicleInfo& v, double now_s,
                                    double max_age_s) {
  const double tn = v.probe_tip_body.norm();
  if (f.zones <= 0 || f.t_s < 0.0 || !(now_s - f.t_s <= max_age_s) || !(tn > 1e-6)) return std::nullopt;
  const Eigen::Vector3d axis = v.probe_tip_body / tn;
  std::optional<double> gap;
  const int n = std::min(f.zones, RangeFrame::kMaxZones);
  for (int i = 0; i < n; ++i) {
    const double r = f.range_m[static_cast<std::size_t>(i)];
    if (!std::isfinite(r)) continue;
    const Eigen::Vector3d hit = f.origin_body + r * f.direction_body[static_cast<std::size_t>(i)];
    const double d = (hit - v.probe_tip_body).dot(axis);
    if (std::isfinite(d) && (!gap || d < *gap)) gap = d;
  }
  return gap;
}

bool SurfaceWatch::update(const RangeFrame& f, const VehicleInfo& v, double now_s, double gap_m,
                          int frames) {
  if (!(gap_m > 0.0) || v.range_zones <= 0 || f.zones <= 0 || !(f.t_s > last_t_s_) ||
      !(now_s - f.t_s <= kSurfaceWatchMaxAgeS)) {
    return false;
  }
  last_t_s_ = f.t_s;
  const std::optional<double> gap = rangeGapAhead(f, v, now_s, kSurfaceWatchMaxAgeS);
  gap_m_ = gap ? *gap : std::numeric_limits<double>::infinity();
  count_ = gap_m_ > gap_m ? count_ + 1 : 0;
  return count_ >= frames;
}

std::optional<std::string> probeSlidOff(MissionContext& ctx, const Target& t, SurfaceWatch& watch,
                                        double limit_m) {
  if (t.surface != SurfaceType::Cylinder ||
      !watch.update(ctx.telemetry().range, ctx.vehicle(), ctx.now_s(), limit_m, kRangeLostFrames)) {
    return std::nullopt;
  }
  const double gap_m = watch.gap_m();
  const std::string seen = std::isfinite(gap_m) ? fmt::format("the nearest surface {:.3f} m ahead of the probe tip", gap_m)
                                                : std::string("no surface at all");
  return fmt::format("contact_lost: the range sensor sees {} ({} frames in a row more than range_lost_m {:.3f} m: "
                     "the probe slid off)", seen, kRangeLostFrames, limit_m);
}

ParamDecl rangeLostParam() {
  return ParamDecl::real("range_lost_m", 0.03, "m", "not in the paper: on a cylinder target (a pipe, a tank), with a range sensor along the probe (VehicleInfo::range_zones), contact_lost when two frames in a row see the nearest surface more than this ahead of the probe tip (or nothing): a tip that slid over a small pipe's crest or lifted off in turbulence ends the press as a contact loss, which a procedure may retry, before it turns into a runaway or a cage strike that ends the flight (plant envelope, ten seed sets 1-901: 2647 instead of 2608 of 4400 targets, 13 unsafe runs either way); a slide over the 200 mm pipe's crest shows only once the pipe leaves the sensor's lower zones, ~0.2 s after the tip left it. Not on a plane: in the paper mission, without retries, it made 17 lift-offs contact losses (seeds 1-200: 136 instead of 146 targets); 0: off", 0.0, 1.0);
}

Eigen::Vector3d nominalTip(MissionContext& ctx) {
  const ReferenceState& nom = ctx.controller().state().nominal;
  return tipFromPose(Pose::fromYaw(nom.position, nom.yaw_rad), ctx.vehicle());
}

Pose standoffPose(const Target& t, double standoff_m, const VehicleInfo& v,
                  double fallback_yaw_rad) {
  const double yaw = facingYaw(t.normal, fallback_yaw_rad);
  const Eigen::Vector3d tip = t.position + standoff_m * t.normal.normalized();
  return Pose::fromYaw(bodyForTip(tip, yaw, v), yaw);
}

double tipDistance(const Target& t, const Eigen::Vector3d& tip_world) {
  return t.normal.normalized().dot(tip_world - t.position);
}

double tangentError(const Target& t, const Eigen::Vector3d& tip_world) {
  const Eigen::Vector3d n = t.normal.normalized();
  const Eigen::Vector3d d = tip_world - t.position;
  return (d - n.dot(d) * n).norm();
}

Eigen::Vector3d sideDirection(const Eigen::Vector3d& normal) {
  Eigen::Vector3d s = Eigen::Vector3d::UnitZ().cross(-normal);  // left of the facing direction
  if (s.norm() < 1e-6) return Eigen::Vector3d::UnitY();
  return s.normalized();
}

double forceAlongNormal(MissionContext& ctx, const Target& t) {
  return ctx.controller().state().force_estimate_world.dot(t.normal.normalized());
}

std::optional<std::string> flyTo(MissionContext& ctx, const Eigen::Vector3d& goal,
                                 double goal_yaw_rad, const MoveLimits& limits) {
  trajectory::Waypoint a = startWaypoint(ctx);
  trajectory::Waypoint b;
  b.position = goal;
  b.yaw_rad = unwrapNear(a.yaw_rad, goal_yaw_rad);
  if ((b.position - a.position).norm() < 1e-4 && std::abs(b.yaw_rad - a.yaw_rad) < 1e-4) {
    holdHere(ctx);
    return std::nullopt;
  }
  return fly(ctx, {a, b}, limits);
}

std::optional<std::string> flyVia(MissionContext& ctx, const Eigen::Vector3d& via,
                                  double via_yaw_rad, const Eigen::Vector3d& goal,
                                  double goal_yaw_rad, const MoveLimits& limits) {
  trajectory::Waypoint a = startWaypoint(ctx);
  trajectory::Waypoint m;
  m.position = via;
  m.yaw_rad = unwrapNear(a.yaw_rad, via_yaw_rad);
  trajectory::Waypoint b;
  b.position = goal;
  b.yaw_rad = unwrapNear(m.yaw_rad, goal_yaw_rad);
  return fly(ctx, {a, m, b}, limits);
}

void holdHere(MissionContext& ctx) {
  const ReferenceState& nom = ctx.controller().state().nominal;
  ReferenceState h;
  h.position = nom.position;
  h.yaw_rad = nom.yaw_rad;
  const Pose& odom = ctx.telemetry().pose;
  if ((odom.position - nom.position).norm() > 0.3) {  // nominal meaningless: hold where we are
    h.position = odom.position;
    h.yaw_rad = odom.yaw_rad();
  }
  ctx.controller().hold(h);
}

void holdAtOdometry(MissionContext& ctx) {
  ReferenceState h;
  h.position = ctx.telemetry().pose.position;
  h.yaw_rad = ctx.telemetry().pose.yaw_rad();
  ctx.controller().hold(h);
}

void waitFor(MissionContext& ctx, double s, const std::function<void()>& advance,
             const std::function<bool()>& give_up) {
  const double t0 = ctx.now_s();
  while (ctx.now_s() - t0 < s && !give_up()) advance();
}

double detachTwistLimitRad(const VehicleInfo& v, double clearance_m) {
  // With the tip held on a flat surface and the body turned by theta about
  // it, the body centre is reach * cos(theta) off the surface.
  const double reach = v.probe_tip_body.head<2>().norm();
  const double need = v.cage_radius_m + clearance_m;
  if (!(reach > need)) return 0.0;
  return std::acos(need / reach);
}

std::optional<std::string> flyDetach(MissionContext& ctx, const Target& t,
                                     const DetachShape& shape, const MoveLimits& limits) {
  const Eigen::Vector3d n = t.normal.normalized();
  const VehicleInfo& v = ctx.vehicle();
  const ReferenceState& nom = ctx.controller().state().nominal;
  const double yaw0 = nom.yaw_rad;
  const double sign = shape.yaw_deg >= 0.0 ? 1.0 : -1.0;
  // Where the probe sits: the odometry tip projected onto the surface plane.
  const Eigen::Vector3d tip_odom = tipFromPose(ctx.telemetry().pose, v);
  const Eigen::Vector3d tip_s = tip_odom - tipDistance(t, tip_odom) * n;
  const double twist = sign * std::min(std::abs(deg2rad(shape.yaw_deg)),
                                       detachTwistLimitRad(v, shape.cage_clearance_m));
  trajectory::Waypoint a = startWaypoint(ctx);
  std::vector<trajectory::Waypoint> wps{a};
  // 1) Unload into a gentle pull: the tip target pull_m off the surface (the
  //    magnet holds the hood; once it lets go the probe lifts clear at once
  //    instead of touching down again, and the release shows as distance).
  const Eigen::Vector3d held = tip_s + shape.pull_m * n;
  wps.push_back({bodyForTip(held, yaw0, v), unwrapNear(a.yaw_rad, yaw0), std::nullopt});
  // 2) The twist as a swing of the body about the held tip: the probe is
  //    not dragged sideways (stick friction would take the moment and block
  //    the yaw), the yaw-rigid hood is pried off its edge instead.
  //    Waypoints every 7.5 deg keep the polynomial within a millimetre of
  //    the arc.
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(twist) / deg2rad(7.5))));
  for (int k = 1; k <= steps; ++k) {
    const double yaw = yaw0 + twist * k / steps;
    wps.push_back({bodyForTip(held, yaw, v), unwrapNear(wps.back().yaw_rad, yaw), std::nullopt});
  }
  // 3) If the hood still holds: pull along the probe axis (through the body
  //    centre, no yaw moment) plus side_m along the surface in the sense of
  //    the yaw, at the lower twisted release force.
  const double yaw2 = yaw0 + twist;
  const Eigen::Vector3d axis = yawRotation(yaw2) * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d side = sign * shape.side_m * sideDirection(n);
  wps.push_back({bodyForTip(held, yaw2, v) - shape.back_m * axis + side, wps.back().yaw_rad,
                 std::nullopt});
  if (shape.to_standoff) {
    const Pose goal = standoffPose(t, shape.standoff_m, v, yaw0);
    wps.push_back({goal.position, unwrapNear(wps.back().yaw_rad, goal.yaw_rad()), std::nullopt});
  }
  trajectory::MinSnapOptions opt;
  opt.max_vel_mps = limits.max_vel_mps;
  opt.max_acc_mps2 = limits.max_acc_mps2;
  opt.max_yaw_rate_radps = shape.max_yaw_rate_radps;
  const trajectory::MinSnapResult r = trajectory::generateMinSnap(wps, opt);
  if (!r.ok() || r.trajectory.empty()) return "trajectory_failed: " + r.status.reason();
  ctx.controller().setTrajectory(r.trajectory, ctx.now_s());
  return std::nullopt;
}

Target seatedTarget(const Target& t, double pitch_rad) {
  if (t.surface != SurfaceType::Cylinder || !(t.radius_m > 0.0) || !t.axis.allFinite() ||
      t.axis.norm() < 1e-9 || !std::isfinite(pitch_rad) || pitch_rad == 0.0) {
    return t;
  }
  const Eigen::Vector3d n = t.normal.normalized();
  Eigen::Vector3d h = n - n.z() * Eigen::Vector3d::UnitZ();
  if (h.norm() < 1e-6) return t;  // a normal straight up or down: no pitch to match
  h.normalize();
  const Eigen::Vector3d k = h.cross(Eigen::Vector3d::UnitZ());  // turning n about k lifts it
  const Eigen::Vector3d a = t.axis.normalized();
  Eigen::Vector3d want = Eigen::AngleAxisd(pitch_rad, k) * n;
  want -= want.dot(a) * a;  // only the cross-section of the cylinder can turn
  if (want.norm() < 1e-6) return t;
  want.normalize();
  const Eigen::Vector3d centre = t.position - t.radius_m * n;
  Target s = t;
  s.position = centre + t.radius_m * want;
  s.normal = want;
  return s;
}

std::optional<double> regulatedContactForceN(MissionContext& ctx) {
  return blackboardReal(ctx, kBbContactForce);
}

double pressPitchRad(double force_n, const VehicleInfo& v) {
  if (!(force_n > 0.0) || !(v.mass_kg > 0.0)) return 0.0;
  return std::atan(force_n / (v.mass_kg * kGravity));
}

std::optional<std::string> flyBackoff(MissionContext& ctx, const Target& t, double standoff_m,
                                      bool twist) {
  const MoveLimits limits{};
  // Unloading after a runaway about the probe (MissionContext::unloading):
  // straight out, never the twist, which swings the body about the tip.
  if (twist && !ctx.unloading()) {
    DetachShape shape;
    shape.standoff_m = standoff_m;
    return flyDetach(ctx, t, shape, limits);
  }
  // Straight out: the probe is not held (it slid, never touched, or lost
  // the surface). The admittance would go on seeking the force it lost,
  // its reference back toward the surface, and the estimate's compensation
  // would push as if the surface still pushed back: the lunge that put the
  // cage on a 200 mm pipe after the probe slid over its crest (plant
  // campaign seed 3, 19 N). The admittance's offset is released smoothly.
  ctx.controller().enableAdmittance(false);
  ctx.controller().forgetForceEstimate();
  const ReferenceState& nom = ctx.controller().state().nominal;
  const double dist = tipDistance(t, nominalTip(ctx));
  if (dist >= standoff_m) {
    // Already out (an unload's hold point, VehicleRuntime::unloadProbe):
    // hold it, not the odometry (holdHere's fallback when the vehicle is
    // far from its nominal), which is where the vehicle turns on the probe.
    ReferenceState h;
    h.position = nom.position;
    h.yaw_rad = nom.yaw_rad;
    ctx.controller().hold(h);
    return std::nullopt;
  }
  const Eigen::Vector3d goal = nom.position + (standoff_m - dist) * t.normal.normalized();
  return flyTo(ctx, goal, nom.yaw_rad, limits);
}

ReleaseWatch::ReleaseWatch(MissionContext& ctx, const Target* t, double standoff_m)
    : standoff_m_(standoff_m) {
  if (t == nullptr) return;
  const Eigen::Vector3d tip = tipFromPose(ctx.telemetry().pose, ctx.vehicle());
  const double d = tipDistance(*t, tip);
  if (d < kArm_m) {  // on the surface, or just off it
    target_ = *t;
    sat_ = tip - d * t->normal.normalized();  // where it sits (or would) on the surface
  }
}

void ReleaseWatch::update(MissionContext& ctx) {
  if (!target_) return;
  const Eigen::Vector3d n = target_->normal.normalized();
  const Eigen::Vector3d tip = tipFromPose(ctx.telemetry().pose, ctx.vehicle());
  const ControllerState& c = ctx.controller().state();
  // Free: 3 cm off the surface with no push or pull along the normal (a held
  // hood pulls; the estimate's other axes carry the model error of an
  // oscillating vehicle).
  if (n.dot(tip - sat_) < 0.03 || std::abs(n.dot(c.force_estimate_world)) > 1.0) return;
  const Target t = *target_;
  target_.reset();
  if (c.trajectory_finished) return;  // nothing left of the swing
  // Already sent well out (an unload's hold point, 0.5 m off: the runaway
  // response): that is where to go. Holding at the odometry brought the
  // reference back 0.5 m toward the surface while the body moved out
  // briskly, and the swing back put the cage on a rod at 30 N (paper
  // campaign seed 7151).
  if (n.dot(nominalTip(ctx) - tip) > kArm_m) return;
  ctx.controller().forgetForceEstimate();
  holdAtOdometry(ctx);
  // Out to the target's standoff, the corridor the approach came in on: the
  // swing carried the body sideways (0.14 m for 25 deg), and straight out
  // along the normal from there passed the rods beside the duct face 0.18 m
  // off (campaign seed 4032: the cage on rod_right at 10 N). The cage is a
  // sphere about the body: the yaw back to facing cannot touch anything.
  const Pose goal = standoffPose(t, standoff_m_, ctx.vehicle(), ctx.telemetry().pose.yaw_rad());
  if (auto err = flyTo(ctx, goal.position, goal.yaw_rad(), MoveLimits{})) {
    ctx.event("warning", "back-off after the release: " + *err);
    return;
  }
  ctx.event("released", "probe free during the back-off: straight out to the target's standoff from here");
}

void ForceTrim::start(MissionContext& ctx, double force_n, double gain_mps_per_ns,
                      double max_trim_m) {
  const ReferenceState& nom = ctx.controller().state().nominal;
  base_ = nom.position;
  yaw_rad_ = nom.yaw_rad;
  force_n_ = force_n;
  gain_ = gain_mps_per_ns;
  max_trim_m_ = max_trim_m;
  trim_m_ = 0.0;
  last_t_s_ = ctx.now_s();
  active_ = gain_mps_per_ns > 0.0 && force_n > 0.0;
}

void ForceTrim::update(MissionContext& ctx, const Target& t) {
  if (!active_) return;
  const double now = ctx.now_s();
  const double dt = std::clamp(now - last_t_s_, 0.0, 0.1);
  last_t_s_ = now;
  const double f = forceAlongNormal(ctx, t);
  if (!std::isfinite(f)) return;
  // Too little push: move the hold point deeper (against the normal).
  trim_m_ = std::clamp(trim_m_ + gain_ * (force_n_ - f) * dt, -max_trim_m_, max_trim_m_);
  ReferenceState h;
  h.position = base_ - trim_m_ * t.normal.normalized();
  h.yaw_rad = yaw_rad_;
  ctx.controller().hold(h);
}

bool arrived(MissionContext& ctx, double tol_m, double speed_mps) {
  const ControllerState& s = ctx.controller().state();
  if (!s.trajectory_finished) return false;
  const Telemetry& tel = ctx.telemetry();
  // Against the nominal p_d, not p_r: a probe still held by the magnet keeps
  // p_r (and the vehicle) near the wall while p_d has left.
  return (tel.pose.position - s.nominal.position).norm() < tol_m &&
         tel.twist.linear_world.norm() < speed_mps;
}

}  // namespace aerondt::mission::detail
