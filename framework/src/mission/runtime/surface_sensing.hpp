// Surface-relative contact (issue 17, item 4): the range sensor along the
// probe (Telemetry::range, a multi-zone time-of-flight sensor) sees the surface
// the vehicle is about to touch. PrepareContact collects its returns in the
// odometry (world) frame while the vehicle holds at the standoff, fits a plane
// and moves the target onto it, so an error of the map (the target 0.15 m off
// along its normal, the normal 10 deg off) is absorbed before MoveForward.
#pragma once

#include "aerondt/core/types.hpp"

#include <string>
#include <vector>

namespace aerondt::mission::detail {

struct SurfaceFit {
  bool valid = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< centroid of the inliers
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit, towards the sensor
  double rms_m = 0.0;                                ///< inlier residual
  int returns = 0;                                   ///< points collected
  int inliers = 0;
  std::string why;  ///< why not valid
};

/// Collects range returns and fits the surface plane: a consensus over the
/// zones (every three zone means propose a plane; the one most zones agree
/// with within 2 cm wins: returns from a wall behind an edge are outvoted),
/// then least squares on the returns within 3 cm of it.
class SurfaceSensing {
 public:
  void reset();
  /// Adds a frame's returns once (frames are recognised by their time).
  /// `pose`: the odometry when the frame is read; points farther than
  /// `max_range_m` from the sensor are ignored.
  void add(const RangeFrame& frame, const Pose& pose, double max_range_m);
  /// The plane through the returns within `radius_m` of `expected` (the
  /// planned target: returns from behind or beside the structure are not it).
  [[nodiscard]] SurfaceFit fit(const Eigen::Vector3d& expected, double radius_m) const;
  [[nodiscard]] int frames() const { return frames_; }

 private:
  struct Return {
    int zone;
    Eigen::Vector3d p;
  };
  std::vector<Return> points_;
  Eigen::Vector3d sensor_ = Eigen::Vector3d::Zero();
  double last_t_s_ = -1.0;
  int frames_ = 0;
};

}  // namespace aerondt::mission::detail
