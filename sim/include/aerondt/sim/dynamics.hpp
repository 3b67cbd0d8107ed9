// 6-DOF rigid body with four rotors: quadratic thrust c_f w^2, first-order
// motor lag (separate up/down time constants), speed limits, rotor yaw
// moments, gravity and air drag. RK4 over the body state; the motor lag is
// integrated exactly. step() never allocates.
#pragma once

#include "aerondt/sim/vehicle_params.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace aerondt::sim {

struct BodyState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();            ///< world
  Eigen::Vector3d v = Eigen::Vector3d::Zero();            ///< world
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< R_world_body
  Eigen::Vector3d w = Eigen::Vector3d::Zero();            ///< body
};

class VehicleDynamics {
 public:
  /// `mass_kg` is the true mass (vehicle + any added payload).
  VehicleDynamics(const VehicleParams& p, double mass_kg);

  /// Advances dt: motors toward `rotor_cmd_radps`, then the body under the
  /// rotor forces, drag (air velocity `wind_world`), gravity and an external
  /// wrench held over the step (force world, torque body).
  void step(double dt, const std::array<double, 4>& rotor_cmd_radps,
            const Eigen::Vector3d& wind_world, const Eigen::Vector3d& f_ext_world,
            const Eigen::Vector3d& tau_ext_body);

  [[nodiscard]] const BodyState& state() const { return x_; }
  void setState(const BodyState& s) { x_ = s; }
  [[nodiscard]] const std::array<double, 4>& rotorSpeeds() const { return omega_; }
  void setRotorSpeeds(const std::array<double, 4>& w) { omega_ = w; }
  /// Mean acceleration over the last step (world, includes gravity).
  [[nodiscard]] const Eigen::Vector3d& lastAcceleration() const { return accel_; }
  [[nodiscard]] double mass() const { return mass_; }
  [[nodiscard]] double totalThrust() const;
  /// Rotor positions in the body frame and spin directions (+1 CCW from above).
  [[nodiscard]] static Eigen::Vector3d rotorPosition(const VehicleParams& p, int i);
  [[nodiscard]] static double rotorDirection(int i) { return (i % 2 == 0) ? 1.0 : -1.0; }

 private:
  struct Deriv {
    Eigen::Vector3d dp, dv, dw;
    Eigen::Quaterniond dq;
  };
  Deriv derivative(const BodyState& s, const Eigen::Vector3d& wind, const Eigen::Vector3d& f_ext,
                   const Eigen::Vector3d& tau_body) const;

  VehicleParams p_;
  double mass_;
  Eigen::Vector3d inertia_;
  std::array<Eigen::Vector3d, 4> rotor_pos_;
  BodyState x_;
  std::array<double, 4> omega_{};
  double thrust_ = 0.0;                              ///< held over the step
  Eigen::Vector3d rotor_torque_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_ = Eigen::Vector3d::Zero();
};

}  // namespace aerondt::sim
