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

/// A cylinder of known radius and axis direction fitted to the returns: where
/// its axis really is.
struct CylinderFit {
  bool valid = false;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  ///< fitted axis - expected axis, across it
  double rms_m = 0.0;                               ///< inlier residual about the fitted surface
  int returns = 0;
  int inliers = 0;  ///< zone means on the fitted surface
  bool across_observed = true;  ///< false: the returns fixed the depth only (one row across the pipe)
  std::string why;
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
  /// `group` (0 to kGroups - 1) keeps frames taken from another pose apart:
  /// a zone's returns are averaged within a group only (a vertical sweep
  /// across a pipe would otherwise average points round its face).
  void add(const RangeFrame& frame, const Pose& pose, double max_range_m, int group = 0);
  static constexpr int kGroups = 3;
  /// The plane through the returns within `radius_m` of `expected` (the
  /// planned target: returns from behind or beside the structure are not it).
  [[nodiscard]] SurfaceFit fit(const Eigen::Vector3d& expected, double radius_m) const;
  /// The cylinder of `radius_m` along `axis` through the zone means of the
  /// returns within `search_m` of `expected` (a target on it), starting from
  /// the axis through `expected_center`: Gauss-Newton on the distance of
  /// each zone mean from the axis, with the zone means more than 2 cm off
  /// dropped; a direction the returns do not fix stays where it was believed.
  [[nodiscard]] CylinderFit fitCylinder(const Eigen::Vector3d& expected, const Eigen::Vector3d& expected_center,
                                        const Eigen::Vector3d& axis, double radius_m, double search_m) const;
  [[nodiscard]] int frames() const { return frames_; }

 private:
  struct Return {
    int zone;
    Eigen::Vector3d p;
  };
  /// Zone means of the returns within `radius_m` of `expected`.
  [[nodiscard]] std::vector<Eigen::Vector3d> zoneMeans(const Eigen::Vector3d& expected, double radius_m) const;
  std::vector<Return> points_;
  Eigen::Vector3d sensor_ = Eigen::Vector3d::Zero();
  double last_t_s_ = -1.0;
  int frames_ = 0;
};

}  // namespace aerondt::mission::detail
