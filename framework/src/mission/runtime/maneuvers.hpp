// Geometry and trajectories shared by the inspection steps and the runtime's
// safe stop: where the vehicle must be to face a target at a standoff, the
// straight minimum-snap moves between poses, the detach twist and the back-off
// to the standoff. Two kinds of function live here: the geometry helpers
// (facingYaw ... sideDirection) are pure functions of their arguments; the
// functions taking a MissionContext (forceAlongNormal, flyTo, flyVia,
// holdHere, flyDetach, flyBackoff, arrived, the force trim) read its telemetry
// and command its controller, so they act on the vehicle.
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/mission_step.hpp"
#include "aerondt/trajectory/reference.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <variant>

namespace aerondt::mission::detail {

/// Yaw that points body +x against the horizontal part of the outward
/// normal; `fallback_yaw_rad` when the normal is (nearly) vertical.
[[nodiscard]] double facingYaw(const Eigen::Vector3d& normal, double fallback_yaw_rad);

/// Body position that puts the probe tip at `tip_world` with the given yaw.
[[nodiscard]] Eigen::Vector3d bodyForTip(const Eigen::Vector3d& tip_world, double yaw_rad,
                                         const VehicleInfo& v);

/// Probe tip in the world from the odometry pose.
[[nodiscard]] Eigen::Vector3d tipFromPose(const Pose& pose, const VehicleInfo& v);
/// Where the probe tip would be at the controller's nominal reference (p_d, yaw_d).
[[nodiscard]] Eigen::Vector3d nominalTip(MissionContext& ctx);

/// How far ahead of the probe tip, along the probe, the nearest return of the
/// range sensor along the probe lies (body frame only, so odometry errors do
/// not enter; negative: a surface nearer than the tip, a compressed mount).
/// Empty without a frame newer than `max_age_s` at `now_s` or with no zone
/// returning.
[[nodiscard]] std::optional<double> rangeGapAhead(const RangeFrame& f, const VehicleInfo& v,
                                                  double now_s, double max_age_s);

/// The surface gone from under a pressed probe, as the range sensor along it
/// sees it: `frames` new frames in a row whose nearest return lies more than
/// `gap_m` ahead of the tip. A tip that creeps up a small pipe's flank and
/// over its crest, or lifts off in turbulence, ends the press as
/// contact_lost (which a procedure may retry) instead of going on into a
/// runaway or a cage strike, faults that end the flight. It sees the loss only once the pipe leaves the zones
/// below the probe axis (plant seed 113: 0.24 s after the tip left the
/// 200 mm pipe, too late for a body already lunging at 0.25 m/s), still
/// ahead of the force's 0.3 s debounce. A frame with no return at all counts
/// as a gap; one older than kSurfaceWatchMaxAgeS or seen before does not count.
inline constexpr double kSurfaceWatchMaxAgeS = 0.1;
class SurfaceWatch {
 public:
  void start() {
    count_ = 0;
    last_t_s_ = -1.0;
    gap_m_ = 0.0;
  }
  /// True once the surface has been seen gone for `frames` frames in a row.
  bool update(const RangeFrame& f, const VehicleInfo& v, double now_s, double gap_m, int frames);
  [[nodiscard]] double gap_m() const { return gap_m_; }  ///< the last frame's (inf: no return)

 private:
  int count_ = 0;
  double last_t_s_ = -1.0;
  double gap_m_ = 0.0;
};

/// SurfaceWatch frames in a row the steps take for a probe slid off.
inline constexpr int kRangeLostFrames = 2;
/// MoveForward (after contact) and Measure on a cylinder target: the
/// contact_lost reason once `watch` has seen the surface gone for
/// kRangeLostFrames frames (`limit_m`: their range_lost_m), else nothing.
[[nodiscard]] std::optional<std::string> probeSlidOff(MissionContext& ctx, const Target& t,
                                                      SurfaceWatch& watch, double limit_m);
/// The range_lost_m parameter of those two steps.
[[nodiscard]] ParamDecl rangeLostParam();

/// Pose of the body with the probe tip `standoff_m` off the target along its
/// normal, facing it.
[[nodiscard]] Pose standoffPose(const Target& t, double standoff_m, const VehicleInfo& v,
                                double fallback_yaw_rad);

/// Signed distance of the probe tip in front of the target's surface plane.
[[nodiscard]] double tipDistance(const Target& t, const Eigen::Vector3d& tip_world);

/// Error of the probe tip from the target in the surface tangent plane.
[[nodiscard]] double tangentError(const Target& t, const Eigen::Vector3d& tip_world);

/// Unit horizontal tangent of the surface, "to the left" when facing it.
[[nodiscard]] Eigen::Vector3d sideDirection(const Eigen::Vector3d& normal);

/// Estimated external force along the target normal (positive: the wall
/// pushes the vehicle away, i.e. the probe presses on it).
[[nodiscard]] double forceAlongNormal(MissionContext& ctx, const Target& t);

struct MoveLimits {
  double max_vel_mps = 0.5;   ///< Table I
  double max_acc_mps2 = 0.25; ///< Table I
};

/// Straight rest-to-rest minimum-snap move from the current nominal state to
/// `goal` (position and yaw), handed to the controller. Returns a reason on failure.
[[nodiscard]] std::optional<std::string> flyTo(MissionContext& ctx, const Eigen::Vector3d& goal,
                                               double goal_yaw_rad, const MoveLimits& limits);
/// Same through an intermediate waypoint.
[[nodiscard]] std::optional<std::string> flyVia(MissionContext& ctx, const Eigen::Vector3d& via,
                                                double via_yaw_rad, const Eigen::Vector3d& goal,
                                                double goal_yaw_rad, const MoveLimits& limits);

/// Holds the current nominal position (or the odometry if the nominal is far off).
void holdHere(MissionContext& ctx);
/// Holds where the odometry says the vehicle is (the supervisor's responses:
/// the nominal may be what the vehicle could not follow).
void holdAtOdometry(MissionContext& ctx);
/// Lets `s` seconds pass one `advance` (base tick) at a time, or until
/// `give_up` says stop.
void waitFor(MissionContext& ctx, double s, const std::function<void()>& advance,
             const std::function<bool()>& give_up);

/// The detach twist (paper, Section "Inspection algorithm": a 60 deg yaw
/// while moving backward and laterally releases the magnetic hood most
/// easily). Flown as: unload into a gentle pull (tip target pull_m off the
/// surface), the yaw as a swing of the body about the held probe tip (which
/// pries the yaw-rigid hood off its edge), limited so the cage keeps
/// cage_clearance_m off a flat surface
/// (detachTwistLimitRad), then a pull along the probe axis by back_m plus
/// side_m along the surface (in the sense of the yaw), then (to_standoff)
/// back to the standoff.
struct DetachShape {
  double yaw_deg = 60.0;
  double pull_m = 0.05;  ///< tip target off the surface from the unload on
  double back_m = 0.25;
  double side_m = 0.0;
  double standoff_m = 0.5;
  double max_yaw_rate_radps = 0.25;
  double cage_clearance_m = 0.03;
  bool to_standoff = true;  ///< false: end after the pull (the caller flies back)
};
/// Watches a back-off flown with the detach twist (a swing of the body about
/// the held tip). Once the probe has let go, the rest of the swing flown free
/// carries the cage sideways about the tip (0.18 m for the paper's 36 deg:
/// into the rods beside the duct, 9-14 N); so, as the Detach step does at the
/// release: from rest where it is, straight out along the normal to the
/// standoff. Let go: the tip 3 cm off the surface and the force estimate
/// along the normal under 1 N (Detach's release_distance_m and release_n).
/// Armed for a tip within kArm_m of the surface by the odometry, not only a
/// pressed one: a contact that bounces (a slow inner loop rocking on the
/// probe) is halted with the tip an instant off the wall, or the odometry
/// 5-10 cm off, and the twist then swung the body about a free tip for 10-15
/// s beside it (campaign seeds 4072, 7096: the cage on the wall at 23-33
/// N); a MoveForward that found no contact backs off with the twist in case
/// the hood grabbed the probe unnoticed, and swung on for 8 s after it let
/// go (seed 5024: the cage on a rod).
class ReleaseWatch {
 public:
  static constexpr double kArm_m = 0.15;
  ReleaseWatch() = default;
  ReleaseWatch(MissionContext& ctx, const Target* t, double standoff_m = 0.5);
  /// Call every tick of the back-off.
  void update(MissionContext& ctx);

 private:
  std::optional<Target> target_;
  Eigen::Vector3d sat_ = Eigen::Vector3d::Zero();
  double standoff_m_ = 0.5;
};

/// Largest twist about the probe tip that keeps the cage `clearance_m` off a
/// flat surface the tip is held on: acos((cage radius + clearance) / reach).
[[nodiscard]] double detachTwistLimitRad(const VehicleInfo& v, double clearance_m);
[[nodiscard]] std::optional<std::string> flyDetach(MissionContext& ctx, const Target& t,
                                                   const DetachShape& shape,
                                                   const MoveLimits& limits);

/// Where to seat the probe on a target: on a cylinder, the point whose normal
/// lies along the probe axis while pressing, i.e. the target's normal turned
/// up by `pitch_rad` (pressing pitches the vehicle nose down) and projected
/// onto the cylinder's cross-section; the target itself on other surfaces.
/// On a 200 mm pipe that is ~1 cm above the crest for a 2 N push, and it
/// doubles the margin of the probe gimbal's self-alignment against position
/// error across the pipe.
[[nodiscard]] Target seatedTarget(const Target& t, double pitch_rad);
/// The nose-down pitch that pressing with `force_n` takes (m g tan = F).
[[nodiscard]] double pressPitchRad(double force_n, const VehicleInfo& v);

/// Safe back-off to the standoff along the normal: with the detach twist if
/// the probe may still be attached (`twist`), straight otherwise.
[[nodiscard]] std::optional<std::string> flyBackoff(MissionContext& ctx, const Target& t,
                                                    double standoff_m, bool twist);

/// True when the nominal trajectory is finished and the odometry is within
/// `tol_m` of the nominal p_d end point and slower than `speed_mps`.
[[nodiscard]] bool arrived(MissionContext& ctx, double tol_m, double speed_mps);

/// Slow outer force-regulation loop (an extension of the paper's "depth from
/// the desired force"): the depth placed from F / K_series is only right for
/// the modelled stiffnesses; friction under the hood and the pitch the vehicle
/// needs to push leave a steady offset. This integrator trims the nominal
/// hold point along the normal so the estimated normal force converges to
/// the desired one, far below the admittance bandwidth (crossover
/// gain_mps_per_ns * K_series ~ 1 rad/s against the admittance's 7.7 rad/s),
/// so the admittance stays the fast compliant layer. The trim is bounded.
class ForceTrim {
 public:
  /// Starts trimming around the current nominal position and yaw.
  void start(MissionContext& ctx, double force_n, double gain_mps_per_ns, double max_trim_m);
  /// One tick: integrates the force error and holds the trimmed nominal.
  void update(MissionContext& ctx, const Target& t);
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] double trim_m() const { return trim_m_; }

 private:
  bool active_ = false;
  double force_n_ = 0.0;
  double gain_ = 0.0;
  double max_trim_m_ = 0.0;
  double trim_m_ = 0.0;
  double last_t_s_ = 0.0;
  Eigen::Vector3d base_ = Eigen::Vector3d::Zero();
  double yaw_rad_ = 0.0;
};

/// Blackboard key: the contact force MoveForward regulated (double, N), so
/// Measure keeps regulating it.
inline constexpr const char* kBbContactForce = "contact.force_n";
/// The contact force MoveForward last regulated (kBbContactForce), if any.
[[nodiscard]] std::optional<double> regulatedContactForceN(MissionContext& ctx);
/// Blackboard key: the force the mission's MoveForward asks for (its
/// force_n, double, N), whatever it regulated for the last target; the
/// pressing pitch PrepareContact plans with.
inline constexpr const char* kBbNominalForce = "contact.nominal_force_n";
/// Blackboard key: the force PrepareContact chose for this target's press
/// (double, N) when the sensed surface is tilted more than the probe meets
/// at the nominal force: MoveForward regulates it instead of its force_n.
/// Erased at every PrepareContact's start.
inline constexpr const char* kBbPressForce = "contact.press_force_n";
/// The value under `key` on the blackboard, if it holds a T there.
template <class T>
[[nodiscard]] std::optional<T> blackboardValue(MissionContext& ctx, const char* key) {
  auto it = ctx.blackboard().find(key);
  if (it != ctx.blackboard().end() && std::holds_alternative<T>(it->second)) {
    return std::get<T>(it->second);
  }
  return std::nullopt;
}
/// A double on the blackboard, if it holds one under `key`.
[[nodiscard]] inline std::optional<double> blackboardReal(MissionContext& ctx, const char* key) {
  return blackboardValue<double>(ctx, key);
}

[[nodiscard]] constexpr double deg2rad(double d) { return d * 3.14159265358979323846 / 180.0; }
/// Angle between two unit vectors, degrees.
[[nodiscard]] inline double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

}  // namespace aerondt::mission::detail
