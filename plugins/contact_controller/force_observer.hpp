// Acceleration-based external force observer, the paper's Eq. (2):
//   d/dt f_hat = -L f_hat + L (m a + m g e3 - f_rot),
// with a = R a_imu - g e3 (IMU specific force rotated by the odometry
// attitude) and f_rot = R c_f sum |w_i| w_i z_Pi (measured rotor speeds), so
// the input is simply R (m a_imu - f_rot_body). A first-order low-pass
// (cutoff wc) follows, then the bias identified during Prepare Contact is
// subtracted and implausible estimates are saturated.
//
// Discretization: exact zero-order hold per axis, f+ = e^{-L dt} f + (1 -
// e^{-L dt}) u, which is unconditionally stable and keeps the unit DC gain and
// the time constant 1/L at any step (forward Euler would need L dt << 1).
#pragma once

#include "aerondt/core/types.hpp"

#include <Eigen/Core>

#include <array>

namespace aerondt::contact_controller {

struct ObserverConfig {
  Eigen::Vector3d gain = Eigen::Vector3d::Constant(7.5);  ///< L, 1/s (Table I)
  double cutoff_radps = 31.42;                            ///< wc (Table I)
  double dt_s = 0.01;                                     ///< 100 Hz
  double mass_kg = 2.3;
  double thrust_coefficient = 0.0;                        ///< c_f, N/(rad/s)^2
  std::array<Eigen::Vector3d, 4> rotor_axis_body{
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
      Eigen::Vector3d::UnitZ()};
  double saturation_n = 20.0;  ///< |f_hat| above this is implausible: clamped
  /// The rotor force from the commanded collective thrust (setCommandedThrust)
  /// through a first-order lag, instead of the measured rotor speeds: for a
  /// link that reports them slowly or not at all (VehicleInfo::rotor_speed_rate_hz).
  bool commanded_thrust = false;
  double thrust_lag_s = 0.04;  ///< the inner loop's latency and the motors' lag
};

class ForceObserver {
 public:
  ForceObserver() { configure(ObserverConfig{}); }
  /// Not a hot method; precomputes the discrete factors.
  void configure(const ObserverConfig& cfg);
  /// Changes L and wc on the fly (contact_observer_gain): the states are
  /// kept, so the estimate does not jump.
  void setBandwidth(const Eigen::Vector3d& gain, double cutoff_radps);
  /// Forgets the estimate (not the bias).
  void reset();
  /// Takes the external force as zero now: the filters restart at the bias,
  /// so the estimate is 0 and follows new forces with the usual lag.
  void forget();
  /// One observer step of dt. <= 1 us, no allocation; non-finite input is skipped,
  /// and without a thrust coefficient (c_f <= 0) the estimate stays at -bias (0).
  void update(const Telemetry& tel);
  /// The collective thrust (N, along body z) the controller last commanded;
  /// used with ObserverConfig::commanded_thrust.
  void setCommandedThrust(double collective_n) { commanded_n_ = collective_n; }

  /// Starts averaging the (low-passed) estimate; restarts if already running.
  void beginBias();
  /// Stores the average as the bias; no-op if nothing was averaged.
  void endBias();
  void setBias(const Eigen::Vector3d& b) { bias_ = b; }

  /// Low-passed estimate with the bias removed and saturated, world frame, N.
  [[nodiscard]] const Eigen::Vector3d& estimate() const { return estimate_; }
  /// Low-passed estimate before bias removal.
  [[nodiscard]] const Eigen::Vector3d& filtered() const { return filtered_; }
  [[nodiscard]] const Eigen::Vector3d& bias() const { return bias_; }
  [[nodiscard]] bool estimatingBias() const { return bias_active_; }
  [[nodiscard]] const ObserverConfig& config() const { return cfg_; }
  /// Rotor thrust in the world frame from the last update, N.
  [[nodiscard]] const Eigen::Vector3d& thrustWorld() const { return thrust_world_; }

 private:
  void discretize();  ///< alpha_, beta_ from cfg_ (gain, cutoff, dt)
  ObserverConfig cfg_;
  Eigen::Vector3d alpha_ = Eigen::Vector3d::Zero();  // e^{-L dt}
  double beta_ = 0.0;                                 // e^{-wc dt}
  Eigen::Vector3d observer_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d filtered_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d estimate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d thrust_world_ = Eigen::Vector3d::Zero();
  double commanded_n_ = 0.0;  ///< setCommandedThrust
  double lagged_n_ = -1.0;    ///< it through the lag (< 0: not started)
  long bias_count_ = 0;
  bool bias_active_ = false;
};

/// Body-frame rotor force c_f sum |w_i| w_i z_Pi (the paper's quadratic model).
[[nodiscard]] Eigen::Vector3d rotorForceBody(double thrust_coefficient,
                                             const std::array<double, 4>& rotor_speed_radps,
                                             const std::array<Eigen::Vector3d, 4>& axes);

}  // namespace aerondt::contact_controller
