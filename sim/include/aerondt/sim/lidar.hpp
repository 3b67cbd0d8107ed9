// Simulated LiDAR survey: ray casts the world from its scan poses (uniform
// directions over each pose's vertical field of view, seeded jitter), adds
// range noise and dropouts (random, and at grazing incidence), and writes a
// binary PCD with x y z vp_x vp_y vp_z (pcl::PointWithViewpoint fields: the
// sensor origin of every point) and VIEWPOINT of the first pose.
// Deterministic for a given seed.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/sim/world.hpp"

#include <string>
#include <vector>

namespace aerondt::sim {

struct ScanOptions {
  unsigned seed = 1;
  long points = 150000;          ///< approximate number of returned points
  double range_noise_m = 0.004;  ///< 1-sigma
  double dropout = 0.02;         ///< random loss fraction
  double min_range_m = 0.3;
  double max_range_m = 40.0;
  double grazing_cos = 0.06;     ///< returns below this incidence cosine are lost
};

/// Throws std::invalid_argument saying which option is wrong and what is expected.
void validate(const ScanOptions& o);

struct ScanPoint {
  float x, y, z, vp_x, vp_y, vp_z;
};

struct ScanResult {
  std::vector<ScanPoint> points;
  Eigen::Vector3d first_viewpoint = Eigen::Vector3d::Zero();
  Eigen::Quaterniond first_orientation = Eigen::Quaterniond::Identity();
  long rays = 0;
  bool completed = true;         ///< false if the deadline expired
};

/// The world must have at least one <scan_pose>; throws std::invalid_argument otherwise.
[[nodiscard]] ScanResult scanWorld(const World& world, const ScanOptions& opts,
                                   const Deadline& deadline = Deadline::never(),
                                   const ProgressFn& progress = {});
/// Binary PCD v0.7; throws std::runtime_error naming the path on failure.
void writePcd(const ScanResult& scan, const std::string& path);

}  // namespace aerondt::sim
