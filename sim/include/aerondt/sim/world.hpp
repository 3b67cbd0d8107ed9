// The simulated world: primitives (planes, boxes, cylinders) with materials,
// disturbances, fiducial markers, LiDAR scan poses and inspection hints.
// Geometry queries (signed distance, ray cast) serve contact, camera and
// LiDAR; they never allocate. Load one with loadWorld (world_loader.hpp).
#pragma once

#include "aerondt/sim/vehicle_params.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace aerondt::sim {

struct Material {
  std::string name;
  double wall_thickness_m = 0.006;
  double speed_of_sound_mps = 5920.0;
  double attenuation_np_per_m = 1.5;  ///< acoustic amplitude attenuation
  bool ferromagnetic = true;
  double stiffness_npm = 20000.0;     ///< surface contact stiffness
  double damping_nspm = 80.0;
  double friction = 0.4;              ///< Coulomb coefficient
  double albedo = 0.6;                ///< camera gray level 0..1
};

enum class Shape { Plane, Box, Cylinder };
[[nodiscard]] const char* toString(Shape s);

struct Primitive {
  std::string name;
  Shape shape = Shape::Plane;
  int line = 0;                        ///< line in the world file
  Material material;
  double wall_thickness_m = 0.0;       ///< resolved: override or material's
  bool hollow = false;                 ///< pipe/duct: wall of wall_thickness_m
  double vanish_after_contact_s = -1;  ///< < 0: never
  bool enabled = true;
  // Plane: point + normal. Box: center, half extents, rotation. Cylinder:
  // center (mid-axis), axis (unit), radius, half length.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< box: R_world_box
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius_m = 0.0;
  double half_length_m = 0.0;
  double bound_radius_m = std::numeric_limits<double>::infinity();  ///< broadphase

  /// Signed distance of `p` to the surface (negative inside) and the outward
  /// unit normal of the closest surface point.
  [[nodiscard]] double signedDistance(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const;
  /// Ray (origin, unit dir) hit distance in (t_min, t_max) with the outward
  /// normal there, or false.
  [[nodiscard]] bool raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                             double t_max, double* t, Eigen::Vector3d* normal) const;
};

struct Marker {
  std::string dictionary = "DICT_4X4_50";
  int id = 0;
  double size_m = 0.1;                 ///< outer black border side
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_world_marker = Eigen::Matrix3d::Identity();  ///< x right, y up, z = normal
  int line = 0;
};

struct ScanPose {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;
  double v_fov_min_deg = -60.0;
  double v_fov_max_deg = 60.0;
  double weight = 1.0;                 ///< share of the point budget
};

struct InspectionPoint {
  std::string id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  std::string primitive;               ///< nearest primitive (filled by the loader)
};

struct Disturbance {
  Eigen::Vector3d wind_mps = Eigen::Vector3d::Zero();
  double gust_speed_std_mps = 0.0;
  double gust_time_constant_s = 2.0;
  double turbulence_force_std_n = 0.0;  ///< at the wall
  double turbulence_decay_length_m = 0.5;
  double turbulence_time_constant_s = 0.2;
};

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int primitive = -1;
};

struct Closest {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int primitive = -1;
};

class World {
 public:
  std::string name;
  std::string file;                    ///< source path ("" if from a string)
  std::vector<Material> materials;
  std::vector<Primitive> primitives;
  std::vector<Marker> markers;
  std::vector<ScanPose> scan_poses;
  std::vector<InspectionPoint> inspection_points;
  Disturbance disturbance;
  VehicleParams vehicle;               ///< resolved: defaults, file, overrides
  std::string vehicle_file;            ///< resolved path, "" if defaults only
  Eigen::Vector3d start_position = Eigen::Vector3d(0, 0, 1);
  double start_yaw_deg = 0.0;

  /// Enables or disables a primitive by name; false if there is none.
  bool setEnabled(const std::string& primitive_name, bool enabled);
  [[nodiscard]] int indexOf(const std::string& primitive_name) const;

  /// Nearest enabled primitive's signed distance from p (within max_distance).
  [[nodiscard]] Closest closest(const Eigen::Vector3d& p,
                                double max_distance = std::numeric_limits<double>::infinity()) const;
  /// First enabled primitive along the ray.
  [[nodiscard]] Hit raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                            double t_max = std::numeric_limits<double>::infinity()) const;
};

}  // namespace aerondt::sim
