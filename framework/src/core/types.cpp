#include "aerondt/core/types.hpp"

#include <cmath>

namespace aerondt {

double Pose::yaw_rad() const {
  const Eigen::Quaterniond& q = orientation;
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

Pose Pose::fromYaw(const Eigen::Vector3d& p, double yaw_rad) {
  Pose out;
  out.position = p;
  out.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return out;
}

const char* toString(SurfaceType s) {
  switch (s) {
    case SurfaceType::Plane: return "plane";
    case SurfaceType::Cylinder: return "cylinder";
    case SurfaceType::Unknown: break;
  }
  return "unknown";
}

}  // namespace aerondt
