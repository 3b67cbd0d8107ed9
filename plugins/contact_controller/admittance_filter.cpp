#include "admittance_filter.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>

namespace aerondt::contact_controller {

void AdmittanceFilter::configure(const AdmittanceConfig& cfg) {
  cfg_ = cfg;
  for (int i = 0; i < 3; ++i) {
    const double m = cfg_.mass_kg(i), c = cfg_.damping_nspm(i), k = cfg_.stiffness_npm(i);
    Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
    aug(0, 1) = 1.0;
    aug(1, 0) = -k / m;
    aug(1, 1) = -c / m;
    aug(1, 2) = 1.0 / m;
    const Eigen::Matrix3d e = (aug * cfg_.dt_s).exp();
    phi_[i] = e.topLeftCorner<2, 2>();
    gamma_[i] = e.block<2, 1>(0, 2);
  }
  reset();
}

void AdmittanceFilter::reset() {
  d_.setZero();
  d_dot_.setZero();
  d_ddot_.setZero();
}

void AdmittanceFilter::update(const Eigen::Vector3d& f) {
  if (!f.allFinite()) return;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector2d x(d_(i), d_dot_(i));
    x = phi_[i] * x + gamma_[i] * f(i);
    // Safety: the reference never strays further than max_offset from the
    // nominal; at the bound the rate pointing outward is removed.
    if (std::abs(x(0)) > cfg_.max_offset_m) {
      x(0) = std::copysign(cfg_.max_offset_m, x(0));
      if (x(1) * x(0) > 0.0) x(1) = 0.0;
    }
    d_(i) = x(0);
    d_dot_(i) = x(1);
    d_ddot_(i) =
        (f(i) - cfg_.damping_nspm(i) * x(1) - cfg_.stiffness_npm(i) * x(0)) / cfg_.mass_kg(i);
  }
}

}  // namespace aerondt::contact_controller
