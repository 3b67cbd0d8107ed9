// Core value types shared by every part of aerondt: poses, twists, wrenches,
// vehicle telemetry, the acceleration + yaw-rate setpoint the paper's vehicle
// accepts, and inspection targets. Frames follow the paper: world z up, body
// Front-Left-Up. SI units everywhere.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace aerondt {

inline constexpr double kGravity = 9.80665;  // m/s^2

/// Position and orientation of a frame in the world (T_world_body).
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  [[nodiscard]] double yaw_rad() const;
  [[nodiscard]] static Pose fromYaw(const Eigen::Vector3d& p, double yaw_rad);
  [[nodiscard]] Eigen::Vector3d transform(const Eigen::Vector3d& p_body) const {
    return position + orientation * p_body;
  }
};

/// Linear velocity in world, angular velocity in body frame.
struct Twist {
  Eigen::Vector3d linear_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_body = Eigen::Vector3d::Zero();
};

/// Force and torque; the frame is named by the holder.
struct Wrench {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();
};

/// One frame of a multi-zone time-of-flight range sensor looking along the
/// probe (ST VL53L5CX class: 4x4 zones over 45 deg): per zone the distance
/// along the zone's centre ray from the sensor, NaN where the zone had no
/// return (out of range, nothing there). What a platform without one leaves
/// empty (zones = 0; VehicleInfo::range_zones says which it is).
struct RangeFrame {
  static constexpr int kMaxZones = 16;
  double t_s = -1.0;  ///< when the frame was taken; < 0: no frame yet
  int zones = 0;      ///< valid entries of the arrays below
  Eigen::Vector3d origin_body = Eigen::Vector3d::Zero();  ///< sensor, body frame
  std::array<Eigen::Vector3d, kMaxZones> direction_body{};  ///< unit rays, body frame
  std::array<double, kMaxZones> range_m{};                  ///< NaN: no return
};

/// What the vehicle reports, as a real flight stack would: odometry (SLAM),
/// IMU and measured rotor speeds. Never contains ground truth.
struct Telemetry {
  double t_s = 0.0;                 ///< time stamp of the newest sample
  Pose pose;                        ///< odometry estimate, T_world_body
  Twist twist;                      ///< odometry velocity
  /// Accelerometer reading (specific force, body frame, m/s^2): at hover it is
  /// about (0, 0, +g). World acceleration = R * a_imu - g e3.
  Eigen::Vector3d imu_specific_force_body = Eigen::Vector3d::Zero();
  std::array<double, 4> rotor_speed_radps{};  ///< measured, signed about rotor z
  double battery_fraction = 1.0;               ///< 0..1
  RangeFrame range;                            ///< newest range frame (if any)
};

/// The only command interface of the paper's vehicle. `thrust_acceleration`
/// is Eq. (5): desired acceleration + g e3 - f_ext/m, in the world frame; the
/// inner loop tilts the thrust along it and scales thrust to its norm.
struct Setpoint {
  double t_s = 0.0;
  Eigen::Vector3d thrust_acceleration_world = Eigen::Vector3d(0, 0, kGravity);
  double yaw_rate_radps = 0.0;
};

/// Static description of the vehicle a Platform offers to controllers.
struct VehicleInfo {
  std::string name;
  bool simulated = false;
  double mass_kg = 2.3;
  double thrust_coefficient = 0.0;              ///< c_f, N/(rad/s)^2 (nominal)
  std::array<Eigen::Vector3d, 4> rotor_axis_body{
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
      Eigen::Vector3d::UnitZ()};
  Eigen::Vector3d probe_tip_body = Eigen::Vector3d(0.25, 0, 0);  ///< probe tip, body frame, m
  double cage_radius_m = 0.2;
  double max_tilt_rad = 0.6;
  /// The inner loop's roll/pitch response to a thrust-direction command, as a
  /// second-order system (the FC vendor's figure or an identification).
  double attitude_bandwidth_radps = 14.0;  ///< natural frequency
  double attitude_damping = 0.8;           ///< damping ratio
  /// Range sensor along the probe (Telemetry::range): its zone count (0: the
  /// platform has none) and its maximum range.
  int range_zones = 0;
  double range_max_m = 0.0;
  /// Rate the measured rotor speeds (Telemetry::rotor_speed_radps) arrive
  /// at: < 0 with every sample (the default), 0 none (an autopilot link
  /// without ESC telemetry), > 0 this rate. A contact controller estimates
  /// the force from the IMU and the commanded thrust when they are too slow.
  double rotor_speed_rate_hz = -1.0;
};

/// Simulator-only truth, logged for evaluation and never given to control.
struct GroundTruth {
  double t_s = 0.0;
  Pose pose;
  Twist twist;
  Eigen::Vector3d contact_force_world_n = Eigen::Vector3d::Zero();  ///< on the vehicle
  bool probe_in_contact = false;
  bool magnet_attached = false;
  bool cage_collision = false;          ///< cage touching anything
  Eigen::Vector3d cage_force_world_n = Eigen::Vector3d::Zero();  ///< the cage's part of contact_force_world_n
  bool cage_on_floor = false;           ///< what the cage touches is only the floor (a landing)
  double thickness_truth_mm = 0.0;      ///< wall under the probe, 0 if none
  Eigen::Vector3d probe_tip_world = Eigen::Vector3d::Zero();
};

enum class SurfaceType { Unknown, Plane, Cylinder };
[[nodiscard]] const char* toString(SurfaceType s);

/// A point to inspect: where, which way the surface faces, and what it is.
struct Target {
  std::string id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< on the surface, world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();   ///< outward unit normal
  SurfaceType surface = SurfaceType::Unknown;
  double radius_m = 0.0;                               ///< cylinders only
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();      ///< cylinders only
  std::string source = "inline";                       ///< inline|file|extractor|cml|aruco
  std::map<std::string, std::string> metadata;
};

/// Candidate that was not accepted, with the reason a user can act on.
struct RejectedCandidate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  std::string reason;  ///< short stable code, e.g. "curvature", "standoff_blocked"
  std::string detail;
};

}  // namespace aerondt
