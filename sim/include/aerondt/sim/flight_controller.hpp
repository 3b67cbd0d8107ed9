// The vehicle's own inner loop, like a commercial flight controller: it takes
// Setpoint {thrust acceleration (world), yaw rate} after a transport latency,
// tilts the thrust along the command within a tilt limit with finite-bandwidth
// attitude dynamics (PID on SO(3)), scales collective thrust with its own mass
// and c_f estimates, and mixes to rotor speed commands with saturation. It is
// deliberately imperfect (latency, bandwidth, c_f error). No allocation.
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/sim/dynamics.hpp"

#include <array>

namespace aerondt::sim {

class FlightController {
 public:
  explicit FlightController(const VehicleParams& p);

  /// A new setpoint received at time t_s (takes effect after the latency).
  void receive(const Setpoint& sp, double t_s);
  /// Rotor speed commands for the body state at time t_s (call every step).
  [[nodiscard]] std::array<double, 4> update(double t_s, double dt, const BodyState& x);
  /// Resets the yaw reference (e.g. after a teleport in a test).
  void resetYaw(double yaw_rad) { yaw_ref_ = yaw_rad; }
  [[nodiscard]] const Setpoint& active() const { return active_; }
  [[nodiscard]] bool saturated() const { return saturated_; }
  /// Desired attitude of the last update (for tests).
  [[nodiscard]] const Eigen::Matrix3d& desiredAttitude() const { return R_des_; }

 private:
  struct Pending {
    Setpoint sp;
    double arrival_s;
  };
  static constexpr int kQueue = 256;

  VehicleParams p_;
  std::array<Pending, kQueue> queue_{};
  int head_ = 0, size_ = 0;
  Setpoint active_;
  double yaw_ref_ = 0.0;
  bool yaw_init_ = false;
  bool saturated_ = false;
  Eigen::Matrix4d mix_inv_;
  double cf_est_;
  Eigen::Matrix3d R_des_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d e_int_ = Eigen::Vector3d::Zero();  ///< integral of the attitude error
};

}  // namespace aerondt::sim
