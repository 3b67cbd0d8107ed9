// What the safety supervisor sees: only signals a real vehicle has in flight
// (odometry, attitude and body rates, the accelerometer, measured rotor
// speeds, the controller's force estimate, what was commanded and the
// reference it follows, the mission phase). Never the simulator's ground
// truth: the supervisor must work the same on hardware.
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/mission/vehicle_runtime.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace aerondt::mission::supervisor {

struct Sample {
  double t_s = 0.0;                     ///< runtime clock
  const Telemetry* tel = nullptr;       ///< newest telemetry (never null when fed)
  Eigen::Vector3d thrust_cmd_world = Eigen::Vector3d::Zero();  ///< last setpoint, m/s^2
  Eigen::Vector3d force_est_world = Eigen::Vector3d::Zero();   ///< controller estimate, N
  Eigen::Vector3d p_reference = Eigen::Vector3d::Zero();       ///< p_r (after admittance)
  Eigen::Vector3d p_nominal = Eigen::Vector3d::Zero();         ///< p_d (trajectory)
  double nominal_yaw_rad = 0.0;
  InspectionState state = InspectionState::Idle;
  bool backing_off = false;             ///< the step flies its own back-off (a "backoff" event)
  bool has_target = false;              ///< target_position/normal valid
  Eigen::Vector3d target_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_normal = Eigen::Vector3d::UnitX();    ///< unit, outward
  double force_limit_n = 8.0;           ///< the mission's MaxForce (its default if none)
};

/// Angle (rad) between the body's z axis and the world's vertical.
[[nodiscard]] inline double tiltRad(const Telemetry& tel) {
  const Eigen::Vector3d z = tel.pose.orientation * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

/// True in the phases where the probe is meant to press on the surface.
[[nodiscard]] inline bool contactWanted(InspectionState s) {
  return s == InspectionState::PrepareContact || s == InspectionState::MoveForward ||
         s == InspectionState::Measure;
}

/// True where the probe is meant to press: a contact phase, not its step's
/// own back-off after a failure.
[[nodiscard]] inline bool contactWanted(const Sample& s) {
  return contactWanted(s.state) && !s.backing_off;
}

}  // namespace aerondt::mission::supervisor
