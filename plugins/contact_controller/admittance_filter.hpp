// Admittance filter, the paper's Eq. (4), per world axis:
//   M dd + D d' + K d = f_hat,   d = p_r - p_d   (paper: e = p_d - p_r = -d)
// The paper writes e = p_d - p_r driven by the interaction force; with f_hat
// the force ON the vehicle (Eq. 2), that literal sign would move the
// reference INTO a wall that pushes back (positive feedback). Driving e with
// the force the vehicle exerts on the environment (-f_hat), equivalently d
// with f_hat, gives the compliant behaviour the paper describes: a wall
// reaction F yields p_r = p_d - F/K, so a goal placed F/K behind the surface
// settles at contact with force F.
//
// Discretization: exact zero-order hold of the linear system, x = (d, d'),
// x+ = Phi x + Gamma f with Phi = exp(A dt), Gamma = int_0^dt exp(A s) ds B,
// computed once with the matrix exponential of the augmented 3x3 matrix. For
// a force held over each 20 ms step (the observer updates at 100 Hz, so at
// most two samples per step) it is exact: same poles exp(lambda dt) (inside
// the unit circle for any dt since M, D, K > 0), same DC gain 1/K, no
// frequency warping. Forward Euler at 50 Hz with Table I's z axis (lambda =
// -7.5 +- 12.1i) would be only marginally damped (|1 + lambda dt| = 0.88
// against the true 0.86) and biases the step response; Tustin warps the
// frequency. The cost is a 2x2 multiply per axis per step.
#pragma once

#include <Eigen/Core>

namespace aerondt::contact_controller {

struct AdmittanceConfig {
  Eigen::Vector3d mass_kg = Eigen::Vector3d::Constant(0.5);        ///< M (Table I)
  Eigen::Vector3d damping_nspm = Eigen::Vector3d::Constant(7.5);   ///< D
  Eigen::Vector3d stiffness_npm = Eigen::Vector3d(30, 30, 100);    ///< K
  double dt_s = 0.02;                                              ///< 50 Hz
  double max_offset_m = 0.5;  ///< |d| per axis never exceeds this (safety)
};

class AdmittanceFilter {
 public:
  AdmittanceFilter() { configure(AdmittanceConfig{}); }
  /// Not a hot method (matrix exponential).
  void configure(const AdmittanceConfig& cfg);
  void reset();
  /// One step of dt with the force held constant over it. No allocation.
  void update(const Eigen::Vector3d& force_n);

  /// Offset of the compliant reference from the nominal one, and its rates.
  [[nodiscard]] const Eigen::Vector3d& offset() const { return d_; }
  [[nodiscard]] const Eigen::Vector3d& offsetRate() const { return d_dot_; }
  [[nodiscard]] const Eigen::Vector3d& offsetAcceleration() const { return d_ddot_; }
  [[nodiscard]] const AdmittanceConfig& config() const { return cfg_; }

 private:
  AdmittanceConfig cfg_;
  Eigen::Matrix2d phi_[3];
  Eigen::Vector2d gamma_[3];
  Eigen::Vector3d d_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_dot_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_ddot_ = Eigen::Vector3d::Zero();
};

}  // namespace aerondt::contact_controller
