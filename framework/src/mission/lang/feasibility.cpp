// checkFeasible: the cage's swept volume near a target (contact pose with the
// probe compressed, approach corridor, detach swing) against the map less the
// target's own surface, and against that surface's model (feasibility.hpp).
#include "aerondt/mission/feasibility.hpp"

#include "../runtime/maneuvers.hpp"

#include <fmt/format.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace aerondt::mission {
namespace {

using detail::bodyForTip;
using Eigen::Vector3d;

constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// The target's own surface: its tangent plane, or its cylinder.
struct SurfaceModel {
  bool cylinder = false;
  Vector3d p, n, centre, axis;
  double radius = 0.0;

  explicit SurfaceModel(const Target& t) : p(t.position), n(t.normal.normalized()) {
    cylinder = t.surface == SurfaceType::Cylinder && t.radius_m > 0.0 && t.axis.allFinite() &&
               t.axis.norm() > 1e-9;
    if (cylinder) {
      radius = t.radius_m;
      axis = t.axis.normalized();
      // The axis through the point along the normal's radial part: a normal
      // tilted toward the axis (a map's normal error) would otherwise put the
      // centre of a 4 m tank 0.7 m off per 10 deg, and a body along that
      // normal inside the model (the envelope's normal errors refused every
      // tank target of some draws before the flight).
      Vector3d radial = n - n.dot(axis) * axis;
      if (radial.norm() > 1e-6) {
        centre = p - radius * radial.normalized();
      } else {
        cylinder = false;  // a normal along the axis: only its tangent plane is known
      }
    }
  }
  /// Signed distance outside the surface (negative: inside the solid).
  [[nodiscard]] double outside(const Vector3d& q) const {
    if (!cylinder) return n.dot(q - p);
    const Vector3d d = q - centre;
    return (d - d.dot(axis) * axis).norm() - radius;
  }
  [[nodiscard]] std::string name() const {
    return cylinder ? fmt::format("the target's own surface (cylinder of radius {:.2f} m)", radius)
                    : std::string("the target's own surface (its tangent plane)");
  }
};

struct Blocked {
  Vector3d centre;
  bool unknown = false;
};

/// A phase of the maneuver: the cage centres it passes through.
struct Phase {
  std::string what;
  std::vector<Vector3d> centres;
};

void addSegment(Phase& ph, const Vector3d& a, const Vector3d& b, double step) {
  const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int i = ph.centres.empty() ? 0 : 1; i <= k; ++i)
    ph.centres.push_back(a + (b - a) * (static_cast<double>(i) / k));
}

/// Blocked voxels (occupied, or unknown when so configured) in `box` that are
/// not the target's own surface.
std::vector<Blocked> blockedVoxels(const octomap::OcTree& tree, const Eigen::AlignedBox3d& box,
                                   const SurfaceModel& model, const FeasibilityOptions& o) {
  const double res = tree.getResolution();
  const double own = 0.5 * kSqrt3 * res + o.surface_band_m;
  std::vector<Blocked> out;
  const Eigen::Vector3i lo = (box.min() / res).array().floor().cast<int>().matrix();
  const Eigen::Vector3i hi = (box.max() / res).array().floor().cast<int>().matrix();
  for (int ix = lo.x(); ix <= hi.x(); ++ix)
    for (int iy = lo.y(); iy <= hi.y(); ++iy)
      for (int iz = lo.z(); iz <= hi.z(); ++iz) {
        const Vector3d c = (Eigen::Vector3d(ix, iy, iz).array() + 0.5) * res;
        if (model.outside(c) < own) continue;
        octomap::OcTreeKey key;
        const octomap::OcTreeNode* node = nullptr;
        if (tree.coordToKeyChecked(octomap::point3d(float(c.x()), float(c.y()), float(c.z())), key))
          node = tree.search(key);
        if (node == nullptr) {
          if (o.unknown_is_occupied) out.push_back({c, true});
        } else if (tree.isNodeOccupied(node)) {
          out.push_back({c, false});
        }
      }
  return out;
}

double boxDistance(const Vector3d& q, const Vector3d& centre, double half) {
  return ((q - centre).cwiseAbs().array() - half).max(0.0).matrix().norm();
}

std::string clearancePhrase(double d) {
  return d >= 0.0 ? fmt::format("{:.3f} m from", d) : fmt::format("{:.3f} m into", -d);
}

/// `t` moved along its normal onto the map's surface: the first occupied
/// voxel on the normal through it, within `err` either side. A target list
/// 10 cm off the scanned pipe put the pressed contact pose's cage inside the
/// pipe's front voxels, past the own-surface band: a quarter of the plant's
/// targets over the envelope were refused, though PrepareContact senses the
/// surface and moves the target onto it. The map's face is up to a voxel
/// nearer than the surface (a scan point just in front of it fills the voxel
/// before): a target `err` behind the surface can be err + res behind the
/// face (plant, 10 cm voxels: a target 6 cm inside a pipe was 16.5 cm behind
/// its face, refused, and 15 of the run's 22 targets with it). A target
/// behind the face is moved out onto it however little: the model there owns
/// the face's voxels, which a model 6 cm deeper had left to the cage as
/// foreign (10 of 22 refused). In front of the face it is unchanged within
/// `band` (the map's own misfit); with no such voxel, unchanged.
Target onMapSurface(const octomap::OcTree& tree, const Target& t, double err, double band) {
  if (!(err > 0.0)) return t;
  const double res = tree.getResolution();
  const double reach = err + res;
  const Vector3d n = t.normal.normalized();
  const Vector3d o = t.position + (reach + res) * n;
  octomap::point3d hit;
  if (!tree.castRay(octomap::point3d(float(o.x()), float(o.y()), float(o.z())),
                    octomap::point3d(float(-n.x()), float(-n.y()), float(-n.z())), hit, true,
                    2.0 * (reach + res))) {
    return t;
  }
  // The voxel's face toward the ray: half its extent along the normal.
  const double face = 0.5 * res * n.cwiseAbs().sum();
  const double along = n.dot(Vector3d(hit.x(), hit.y(), hit.z()) - t.position) + face;
  if (std::abs(along) > reach || (along <= 0.0 && -along <= band)) return t;
  Target m = t;
  m.position += along * n;
  return m;
}

}  // namespace

Status checkFeasible(const WorldMap& map, const Target& planned, const VehicleInfo& v,
                     const ContactManeuver& mv, const FeasibilityOptions& o) {
  if (!map.octree) return {};
  const octomap::OcTree& tree = *map.octree;
  const double res = tree.getResolution();
  const Target t = onMapSurface(tree, planned, o.target_error_m, 0.5 * kSqrt3 * res + o.surface_band_m);
  const double r = v.cage_radius_m;
  const double step = std::min(0.02, 0.5 * res);
  const SurfaceModel model(t);
  const Vector3d n = model.n;
  const double yaw0 = detail::facingYaw(n, 0.0);

  VehicleInfo pressed = v;
  if (v.probe_tip_body.norm() > 1e-9)
    pressed.probe_tip_body -= o.probe_compression_m * v.probe_tip_body.normalized();
  const Vector3d contact = bodyForTip(t.position, yaw0, pressed);
  const Vector3d standoff = detail::standoffPose(t, mv.standoff_m, v, yaw0).position;

  std::vector<Phase> phases;
  phases.push_back({fmt::format("at the contact pose (probe compressed {:.3f} m)",
                                o.probe_compression_m), {contact}});
  Phase corridor{fmt::format("on the approach corridor (standoff {:.2f} m to contact)",
                             mv.standoff_m), {}};
  addSegment(corridor, standoff, contact, step);
  phases.push_back(std::move(corridor));
  if (mv.detach) {
    const double sign = mv.detach_yaw_deg >= 0.0 ? 1.0 : -1.0;
    const double twist = sign * std::min(std::abs(detail::deg2rad(mv.detach_yaw_deg)),
                                         detail::detachTwistLimitRad(v, mv.detach_cage_clearance_m));
    const Vector3d held = t.position + mv.detach_pull_m * n;
    Phase swing{fmt::format("in the detach swing ({:.1f} deg about the probe tip, back {:.2f} m, "
                            "side {:.2f} m)", twist * kRadToDeg, mv.detach_back_m, mv.detach_side_m),
                {}};
    addSegment(swing, contact, bodyForTip(held, yaw0, v), step);
    const int k = std::max(1, static_cast<int>(std::ceil(std::abs(twist) * kRadToDeg)));
    for (int i = 1; i <= k; ++i) {
      const Vector3d a = swing.centres.back();
      addSegment(swing, a, bodyForTip(held, yaw0 + twist * i / k, v), step);
    }
    const double yaw2 = yaw0 + twist;
    const Vector3d back = bodyForTip(held, yaw2, v) -
                          mv.detach_back_m * Vector3d(std::cos(yaw2), std::sin(yaw2), 0.0) +
                          sign * mv.detach_side_m * detail::sideDirection(n);
    addSegment(swing, swing.centres.back(), back, step);
    addSegment(swing, back, detail::standoffPose(t, mv.detach_standoff_m, v, yaw0).position, step);
    phases.push_back(std::move(swing));
  }

  Eigen::AlignedBox3d box;
  for (const auto& ph : phases)
    for (const auto& c : ph.centres) box.extend(c);
  const double reach = r + o.cage_margin_m + res;
  box = Eigen::AlignedBox3d(box.min().array() - reach, box.max().array() + reach);
  const std::vector<Blocked> blocked = blockedVoxels(tree, box, model, o);

  for (const auto& ph : phases) {
    for (const auto& c : ph.centres) {
      double worst = model.outside(c) - r;
      std::string what = model.name();
      for (const auto& b : blocked) {
        const double d = boxDistance(c, b.centre, 0.5 * res) - r;
        if (d < worst) {
          worst = d;
          what = fmt::format("{} space at ({:.2f} {:.2f} {:.2f})",
                             b.unknown ? "unknown" : "occupied", b.centre.x(), b.centre.y(),
                             b.centre.z());
        }
      }
      if (worst < o.cage_margin_m) {
        return Status::invalidGoal(fmt::format(
            "infeasible: cage {} is {} {} (body at {:.2f} {:.2f} {:.2f}; the cage, radius {:.2f} m, "
            "needs {:.3f} m)",
            ph.what, clearancePhrase(worst), what, c.x(), c.y(), c.z(), r, o.cage_margin_m));
      }
    }
  }
  return {};
}

}  // namespace aerondt::mission
