#include "slip_watch.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::mission::detail {

void SlipWatch::start(const Eigen::Vector3d& contact_tip, const Eigen::Vector3d& normal, double t_s) {
  active_ = contact_tip.allFinite() && normal.allFinite() && normal.norm() > 1e-9;
  origin_ = contact_tip;
  normal_ = active_ ? Eigen::Vector3d(normal.normalized()) : normal;  // a restart stays inactive
  lp_ = contact_tip;
  t_s_ = t_s;
  slip_m_ = 0.0;
  lifted_ = false;
  retouched_ = false;
}

double SlipWatch::update(const Eigen::Vector3d& tip, double t_s) {
  if (!active_ || !tip.allFinite() || !std::isfinite(t_s)) return slip_m_;
  const double dt = std::clamp(t_s - t_s_, 0.0, 0.5);
  t_s_ = t_s;
  lp_ += (1.0 - std::exp(-dt / kTimeConstantS)) * (tip - lp_);
  const auto along = [this](const Eigen::Vector3d& from) {
    const Eigen::Vector3d d = lp_ - from;
    return (d - normal_.dot(d) * normal_).norm();
  };
  slip_m_ = along(origin_);
  if (seat_) slip_m_ = std::min(slip_m_, along(*seat_));
  return slip_m_;
}

double SlipWatch::press(const Eigen::Vector3d& tip, double t_s, double force_n, double lost_n,
                        double touch_n) {
  retouched_ = false;
  if (force_n < lost_n) {
    lifted_ = true;
  } else if (lifted_ && force_n > touch_n) {
    start(tip, normal_, t_s);
    retouched_ = true;
  }
  return lifted_ ? 0.0 : update(tip, t_s);
}

std::string slippedReason(double slip_m) {
  return "slipped: the probe slid " + std::to_string(slip_m) +
         " m along the surface from where it touched (and is as far from its target)";
}

}  // namespace aerondt::mission::detail
