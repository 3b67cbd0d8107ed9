// Signed distances and ray casts of the three primitive shapes, and the
// world-level nearest/first-hit queries built on them. No allocation.
#include "aerondt/sim/world.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::sim {

const char* toString(Shape s) {
  switch (s) {
    case Shape::Plane: return "plane";
    case Shape::Box: return "box";
    case Shape::Cylinder: return "cylinder";
  }
  return "?";
}

namespace {

Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d t = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(t).normalized();
}

double boxDistance(const Primitive& b, const Eigen::Vector3d& p, Eigen::Vector3d* n) {
  const Eigen::Vector3d q = b.rotation.transpose() * (p - b.center);
  const Eigen::Vector3d d = q.cwiseAbs() - b.half_extents;
  const Eigen::Vector3d outside = d.cwiseMax(0.0);
  const double out_len = outside.norm();
  if (out_len > 0.0) {
    Eigen::Vector3d nl(std::copysign(outside.x(), q.x()), std::copysign(outside.y(), q.y()),
                       std::copysign(outside.z(), q.z()));
    if (n) *n = b.rotation * (nl / out_len);
    return out_len;
  }
  int axis = 0;
  if (d.y() > d(axis)) axis = 1;
  if (d.z() > d(axis)) axis = 2;
  if (n) {
    Eigen::Vector3d nl = Eigen::Vector3d::Zero();
    nl(axis) = q(axis) >= 0 ? 1.0 : -1.0;
    *n = b.rotation * nl;
  }
  return d(axis);
}

double cylinderDistance(const Primitive& c, const Eigen::Vector3d& p, Eigen::Vector3d* n) {
  const Eigen::Vector3d rel = p - c.center;
  const double h = rel.dot(c.axis);
  const Eigen::Vector3d radial = rel - h * c.axis;
  const double rho = radial.norm();
  const Eigen::Vector3d r_hat = rho > 1e-12 ? Eigen::Vector3d(radial / rho) : anyPerpendicular(c.axis);
  const double dr = rho - c.radius_m;
  const double dh = std::abs(h) - c.half_length_m;
  const Eigen::Vector3d a_hat = h >= 0 ? c.axis : Eigen::Vector3d(-c.axis);
  if (dr > 0 && dh > 0) {
    const double dist = std::sqrt(dr * dr + dh * dh);
    if (n) *n = (dr * r_hat + dh * a_hat) / dist;
    return dist;
  }
  if (dr > dh) {
    if (n) *n = r_hat;
    return dr;
  }
  if (n) *n = a_hat;
  return dh;
}

bool boxRay(const Primitive& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
            double t_max, double* t, Eigen::Vector3d* n) {
  const Eigen::Vector3d ol = b.rotation.transpose() * (o - b.center);
  const Eigen::Vector3d dl = b.rotation.transpose() * d;
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  int axis = -1;
  double sign = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dl(i)) < 1e-15) {
      if (std::abs(ol(i)) > b.half_extents(i)) return false;
      continue;
    }
    const double inv = 1.0 / dl(i);
    double ta = (-b.half_extents(i) - ol(i)) * inv;
    double tb = (b.half_extents(i) - ol(i)) * inv;
    double s = -1.0;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = i;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (axis < 0 || t0 <= t_min || t0 >= t_max) return false;
  *t = t0;
  Eigen::Vector3d nl = Eigen::Vector3d::Zero();
  nl(axis) = sign;
  *n = b.rotation * nl;
  return true;
}

bool cylinderRay(const Primitive& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 double t_min, double t_max, double* t, Eigen::Vector3d* n) {
  const Eigen::Vector3d rel = o - c.center;
  const double oh = rel.dot(c.axis);
  const double dh = d.dot(c.axis);
  const Eigen::Vector3d op = rel - oh * c.axis;
  const Eigen::Vector3d dp = d - dh * c.axis;
  double best = t_max;
  bool found = false;
  const double a = dp.squaredNorm();
  if (a > 1e-15) {
    const double b = op.dot(dp);
    const double cc = op.squaredNorm() - c.radius_m * c.radius_m;
    const double disc = b * b - a * cc;
    if (disc >= 0) {
      const double tt = (-b - std::sqrt(disc)) / a;
      if (tt > t_min && tt < best && std::abs(oh + tt * dh) <= c.half_length_m) {
        best = tt;
        found = true;
        *n = (op + tt * dp) / c.radius_m;
      }
    }
  }
  if (std::abs(dh) > 1e-15) {
    for (double side : {-1.0, 1.0}) {
      const double tt = (side * c.half_length_m - oh) / dh;
      if (tt > t_min && tt < best && dh * side < 0 &&
          (op + tt * dp).squaredNorm() <= c.radius_m * c.radius_m) {
        best = tt;
        found = true;
        *n = side * c.axis;
      }
    }
  }
  if (found) *t = best;
  return found;
}

}  // namespace

double Primitive::signedDistance(const Eigen::Vector3d& p, Eigen::Vector3d* n) const {
  switch (shape) {
    case Shape::Plane:
      if (n) *n = normal;
      return (p - center).dot(normal);
    case Shape::Box: return boxDistance(*this, p, n);
    case Shape::Cylinder: return cylinderDistance(*this, p, n);
  }
  return std::numeric_limits<double>::infinity();
}

bool Primitive::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                        double t_max, double* t, Eigen::Vector3d* n) const {
  switch (shape) {
    case Shape::Plane: {
      const double denom = d.dot(normal);
      if (denom >= -1e-15) return false;  // only the front face is visible
      const double tt = (center - o).dot(normal) / denom;
      if (tt <= t_min || tt >= t_max) return false;
      *t = tt;
      *n = normal;
      return true;
    }
    case Shape::Box: return boxRay(*this, o, d, t_min, t_max, t, n);
    case Shape::Cylinder: return cylinderRay(*this, o, d, t_min, t_max, t, n);
  }
  return false;
}

bool World::setEnabled(const std::string& primitive_name, bool enabled) {
  const int i = indexOf(primitive_name);
  if (i < 0) return false;
  primitives[static_cast<std::size_t>(i)].enabled = enabled;
  return true;
}

int World::indexOf(const std::string& primitive_name) const {
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    if (primitives[i].name == primitive_name) return static_cast<int>(i);
  }
  return -1;
}

Closest World::closest(const Eigen::Vector3d& p, double max_distance) const {
  Closest c;
  c.distance = max_distance;
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const Primitive& pr = primitives[i];
    if (!pr.enabled) continue;
    if (pr.shape != Shape::Plane && (p - pr.center).norm() - pr.bound_radius_m > c.distance) continue;
    Eigen::Vector3d n;
    const double d = pr.signedDistance(p, &n);
    if (d < c.distance) {
      c.distance = d;
      c.normal = n;
      c.primitive = static_cast<int>(i);
    }
  }
  return c;
}

Hit World::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max) const {
  Hit h;
  h.t = t_max;
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const Primitive& pr = primitives[i];
    if (!pr.enabled) continue;
    double t;
    Eigen::Vector3d n;
    if (pr.raycast(origin, dir, 1e-9, h.t, &t, &n)) {
      h.t = t;
      h.normal = n;
      h.primitive = static_cast<int>(i);
    }
  }
  if (h.primitive >= 0) h.point = origin + h.t * dir;
  return h;
}

}  // namespace aerondt::sim
