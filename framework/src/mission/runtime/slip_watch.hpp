// Slip watch: how far the probe tip has slid along the surface since it
// touched. A pressed probe stays put (magnet or friction); on a curved or
// slippery surface, or seated off the spot a cylinder's curvature allows, it
// slides, and a tip running down a pipe's flank brings the cage onto the
// pipe. The estimate is the odometry tip, low-passed (tau 0.5 s) so that
// odometry noise and the pressing wobble (about 1-2 cm peak) stay out; the
// steps fail with "slipped" once it exceeds their max_slip_m. With a seat
// (the target), a slide counts only as far as the tip is from the nearer of
// where it touched and the seat: a probe that touched low and is dragged up
// toward its target by the height loop is coming to its spot, not sliding
// off it (paper campaign seeds 1-200: 12 of 22 "slipped" tips had slid
// toward the target, ending 1-2 cm from it).
#pragma once

#include "aerondt/core/types.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>

namespace aerondt::mission::detail {

class SlipWatch {
 public:
  static constexpr double kTimeConstantS = 0.5;
  /// Starts at the tip where it touched; `normal` is the target's.
  void start(const Eigen::Vector3d& contact_tip, const Eigen::Vector3d& normal, double t_s);
  /// Tangential distance (m) of the low-passed tip from the contact point.
  double update(const Eigen::Vector3d& tip, double t_s);
  /// The spot the probe is meant to sit on (kept across start()).
  void seatAt(const Eigen::Vector3d& seat) {
    seat_ = seat.allFinite() ? std::optional<Eigen::Vector3d>(seat) : std::nullopt;
  }
  /// One tick of a press, measured only while it is continuous: a force
  /// below `lost_n` lifts it (0 returned: a probe that bounced off and
  /// touched again elsewhere has not slid); back above `touch_n` it restarts
  /// where the tip is now and retouched() is true for that tick.
  double press(const Eigen::Vector3d& tip, double t_s, double force_n, double lost_n,
               double touch_n);
  [[nodiscard]] bool retouched() const { return retouched_; }
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] double slip_m() const { return slip_m_; }

 private:
  bool active_ = false;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d lp_ = Eigen::Vector3d::Zero();
  double t_s_ = 0.0;
  double slip_m_ = 0.0;
  std::optional<Eigen::Vector3d> seat_;
  bool lifted_ = false;
  bool retouched_ = false;
};

/// The steps' failure reason for a slide of `slip_m`.
[[nodiscard]] std::string slippedReason(double slip_m);

}  // namespace aerondt::mission::detail
