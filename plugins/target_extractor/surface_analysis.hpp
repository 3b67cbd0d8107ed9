// Surface understanding of a scan: a voxel-subsampled cloud with outward
// normals and curvature, split into smooth segments and fitted with planes and
// cylinders. PCL stays inside surface_analysis.cpp; this header is PCL-free.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/map/world_map.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace aerondt::target_extractor {

struct SurfaceParams {
  double sample_voxel_m = 0.04;       ///< subsampling before normals
  double normal_radius_m = 0.12;      ///< neighbourhood of normal estimation
  double smoothness_rad = 0.12;       ///< region growing: max normal change
  double region_curvature = 0.05;     ///< region growing: seeds below this
  int min_segment_points = 40;
  double plane_distance_m = 0.015;    ///< RANSAC inlier band
  double cylinder_distance_m = 0.015;
  double min_fit_radius_m = 0.02;     ///< cylinder RANSAC radius limits
  double max_fit_radius_m = 6.0;
  /// Sensor noise (see SensorNoise): estimated from the scan's planes, or off.
  bool estimate_noise = true;
  double max_noise_m = 0.03;          ///< cap on the estimated noise at any range
};

/// Scan noise along the surface normal as a function of range from the
/// sensor: sigma(r)^2 = a + b r^4 (a LiDAR's constant ranging noise, a
/// structured-light or stereo depth camera's noise growing with range
/// squared), fitted to the flattest quarter of plane neighbourhoods per range
/// band (see SurfaceAnalysis::estimateNoise).
struct SensorNoise {
  double a_m2 = 0.0;
  double b_per_m2 = 0.0;
  double cap_m = 0.03;
  int samples = 0;  ///< neighbourhoods it was fitted to (0: not estimated)
  [[nodiscard]] double sigma(double range_m) const;
};

/// Least-squares plane of the scan's own (not subsampled) points near a place.
struct LocalFit {
  bool ok = false;
  std::size_t points = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< on the side of the given outward
  double offset = 0.0;   ///< normal.dot(x) = offset
  double rms_m = 0.0;    ///< RMS distance of the points from the plane
  double spread_m = 0.0; ///< standard deviation across the thinner in-plane direction
  double variation = 0.0; ///< surface variation l0 / (l0 + l1 + l2)
  double range_m = 0.0;  ///< mean distance of the points from their sensor origins
};

/// A fitted surface primitive with its outward side.
struct SurfaceModel {
  SurfaceType type = SurfaceType::Plane;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< plane: outward normal
  double offset = 0.0;                                ///< plane: normal.dot(x) = offset
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  ///< cylinder
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       ///< cylinder, unit
  double radius_m = 0.0;                                 ///< cylinder
  bool concave = false;  ///< cylinder seen from inside (duct, tank): outward = toward axis
  int segment = -1;
  std::size_t inliers = 0;

  /// Closest point of the surface to p and the outward normal there.
  void project(const Eigen::Vector3d& p, Eigen::Vector3d& on, Eigen::Vector3d& n) const;
  /// Unsigned distance from p to the surface.
  [[nodiscard]] double distance(const Eigen::Vector3d& p) const;
};

struct SurfacePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< estimated, oriented outward
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   ///< sensor origin it was seen from
  float curvature = 0.0f;  ///< surface variation l0 / (l0 + l1 + l2)
  int segment = -1;        ///< smooth region, -1 none
  int model = -1;          ///< index in models(), -1 unclassified
  bool has_normal = false; ///< enough neighbours for a normal
};

/// Least-squares plane of points `idx` (PCA): unit normal on the side of
/// `outward`, offset, RMS distance of the points from it and, if asked, the
/// spread across its thinner in-plane direction (about 0 for points on a
/// line, such as one ring of a sparse scan). False for fewer than 3 points or
/// a line.
[[nodiscard]] bool fitPlane(const std::vector<SurfacePoint>& pts, const std::vector<int>& idx,
                            const Eigen::Vector3d& outward, Eigen::Vector3d& normal, double& offset,
                            double& rms, double* spread = nullptr);

class SurfaceAnalysis {
 public:
  /// Returns null and sets `error` on failure (empty cloud, deadline).
  [[nodiscard]] static std::unique_ptr<SurfaceAnalysis> build(const WorldMap& map,
                                                              const SurfaceParams& params,
                                                              const Deadline& deadline,
                                                              const ProgressFn& progress,
                                                              std::string& error);
  ~SurfaceAnalysis();
  SurfaceAnalysis(const SurfaceAnalysis&) = delete;
  SurfaceAnalysis& operator=(const SurfaceAnalysis&) = delete;

  [[nodiscard]] const std::vector<SurfacePoint>& points() const { return points_; }
  [[nodiscard]] const std::vector<SurfaceModel>& models() const { return models_; }
  [[nodiscard]] int segmentCount() const { return segments_; }
  /// Plane models merged into a coplanar neighbour, points added to planes by
  /// growing over unassigned neighbours, planes fitted to flat leftovers.
  [[nodiscard]] int mergedModels() const { return merged_; }
  [[nodiscard]] std::size_t grownPoints() const { return grown_; }
  [[nodiscard]] int localPlanes() const { return local_planes_; }

  /// The least-squares plane of the map's cloud points within r of p (all of
  /// them, not the subsample), normal on the side of `outward`.
  /// With `band` > 0, only the points within band of the plane of `near`
  /// (a fit of the same place at a smaller radius) count: a wide disc keeps
  /// off the desk below the wall.
  [[nodiscard]] LocalFit fitScan(const Eigen::Vector3d& p, double r, const Eigen::Vector3d& outward,
                                 const LocalFit* near = nullptr, double band = 0.0) const;
  /// The map's cloud points within r of p.
  [[nodiscard]] std::vector<Eigen::Vector3d> scanPoints(const Eigen::Vector3d& p, double r) const;
  [[nodiscard]] const SensorNoise& noise() const { return noise_; }

  /// Indices of points within r of p (unsorted).
  [[nodiscard]] std::vector<int> radius(const Eigen::Vector3d& p, double r) const;
  /// Nearest point index, -1 if the cloud is empty.
  [[nodiscard]] int nearest(const Eigen::Vector3d& p) const;
  /// True if any point lies within r of the segment a-b.
  [[nodiscard]] bool anyNearSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    double r) const;

 private:
  SurfaceAnalysis();
  /// After RANSAC: coplanar fragments merged, planes grown, flat leftovers fitted.
  void refine(const SurfaceParams& params);
  /// Fits noise_ to scan-point plane fits around points of plane models.
  void estimateNoise(const SurfaceParams& params);
  struct Index;
  std::unique_ptr<Index> index_;
  std::vector<SurfacePoint> points_;
  std::vector<SurfaceModel> models_;
  int segments_ = 0;
  int merged_ = 0;
  std::size_t grown_ = 0;
  int local_planes_ = 0;
  SensorNoise noise_;
};

}  // namespace aerondt::target_extractor
