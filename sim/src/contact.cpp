#include "aerondt/sim/contact.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kFrictionVelocityEps = 0.01;  // m/s, regularisation of cage friction

double series(double a, double b) { return a * b / (a + b); }
}  // namespace

ContactModel::ContactModel(const VehicleParams& p) : p_(p) {}

void ContactModel::detach() {
  s_.magnet_attached = false;
  attached_primitive_ = -1;
  anchored_ = false;
  magnet_armed_ = false;  // re-attaches only once the probe has left the surface
}

void ContactModel::compute(const World& world, const BodyState& x, double dt) {
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  s_.force_world.setZero();
  s_.torque_body.setZero();
  cage(world, x, R);
  probe(world, x, R, dt);
}

void ContactModel::cage(const World& world, const BodyState& x, const Eigen::Matrix3d& R) {
  s_.cage_collision = false;
  s_.cage_primitive = -1;
  s_.cage_force_world.setZero();
  s_.cage_on_floor = false;
  bool only_floor = true;
  const double rc = p_.cage_radius_m;
  const Eigen::Vector3d w_world = R * x.w;
  for (std::size_t i = 0; i < world.primitives.size(); ++i) {
    const Primitive& pr = world.primitives[i];
    if (!pr.enabled) continue;
    if (pr.shape != Shape::Plane && (x.p - pr.center).norm() > pr.bound_radius_m + rc) continue;
    Eigen::Vector3d n;
    const double d = pr.signedDistance(x.p, &n);
    const double pen = rc - d;
    if (pen <= 0.0) continue;
    const Eigen::Vector3d r = -rc * n;  // contact point relative to the CoM
    const Eigen::Vector3d v_pt = x.v + w_world.cross(r);
    const double vn = v_pt.dot(n);
    const double k = series(p_.cage_stiffness_npm, pr.material.stiffness_npm);
    const double c = p_.cage_damping_nspm + pr.material.damping_nspm;
    const double fn = std::max(0.0, k * pen - c * vn);
    const Eigen::Vector3d vt = v_pt - vn * n;
    const Eigen::Vector3d ft =
        -pr.material.friction * fn * vt / std::sqrt(vt.squaredNorm() + kFrictionVelocityEps * kFrictionVelocityEps);
    const Eigen::Vector3d f = fn * n + ft;
    s_.force_world += f;
    s_.cage_force_world += f;
    s_.torque_body += R.transpose() * r.cross(f);
    s_.cage_collision = true;
    s_.cage_primitive = static_cast<int>(i);
    // Landing is touching the floor on purpose; a tilted plane is structure.
    only_floor = only_floor && pr.shape == Shape::Plane && pr.normal.z() > 0.9;
  }
  s_.cage_on_floor = s_.cage_collision && only_floor;
}

void ContactModel::probe(const World& world, const BodyState& x, const Eigen::Matrix3d& R,
                         double dt) {
  (void)dt;  // quasi-static mount: no internal state integrated
  const Eigen::Vector3d tip_b(p_.probe_tip_x_m, p_.probe_tip_y_m, p_.probe_tip_z_m);
  const Eigen::Vector3d r = R * tip_b;
  const Eigen::Vector3d tip = x.p + r;
  const Eigen::Vector3d axis = R.col(0);
  const Eigen::Vector3d v_tip = x.v + (R * x.w).cross(r);
  s_.tip_world = tip;
  s_.magnet_force_n = 0.0;
  s_.mount_force_n = 0.0;
  s_.tangential_force_n = 0.0;
  s_.peel_load_n = 0.0;
  s_.release_force_n = 0.0;
  s_.pry_moment_nm = 0.0;

  if (s_.magnet_attached) {
    const Primitive& pa = world.primitives[static_cast<std::size_t>(attached_primitive_)];
    if (!pa.enabled) detach();
  }
  // The surface under the tip: the attached one, else the nearest.
  int idx = attached_primitive_;
  Eigen::Vector3d n;
  double gap;
  if (idx >= 0) {
    gap = world.primitives[static_cast<std::size_t>(idx)].signedDistance(tip, &n);
  } else {
    const Closest c = world.closest(tip, p_.magnet_range_m + 0.5);
    idx = c.primitive;
    gap = c.distance;
    n = c.normal;
  }
  s_.probe_primitive = idx;
  if (idx < 0) {
    s_.probe_contact = false;
    s_.gap_m = 1e9;
    anchored_ = false;
    return;
  }
  const Primitive& pr = world.primitives[static_cast<std::size_t>(idx)];
  s_.gap_m = gap;
  s_.probe_normal = n;
  s_.contact_point = tip - gap * n;
  s_.misalignment_rad = std::acos(std::clamp(-axis.dot(n), -1.0, 1.0));

  // Magnet attraction before touch, attachment on touch.
  const bool magnetic = pr.material.ferromagnetic && p_.magnet_attract_n > 0.0;
  if (gap > p_.magnet_range_m) magnet_armed_ = true;
  if (!s_.magnet_attached && magnet_armed_ && magnetic && gap < p_.magnet_range_m &&
      s_.misalignment_rad < p_.probe_self_align_deg * kDeg) {  // flush within the gimbal's range
    if (gap <= 0.0) {
      s_.magnet_attached = true;
      attached_primitive_ = idx;
      twist_ref_ = axis;
    } else {
      const double u = 1.0 - gap / p_.magnet_range_m;
      s_.magnet_force_n = p_.magnet_attract_n * u * u;
      const Eigen::Vector3d f = -s_.magnet_force_n * n;
      s_.force_world += f;
      s_.torque_body += R.transpose() * r.cross(f);
    }
  }

  const double s = -gap;  // mount compression
  s_.compression_m = s;
  if (!s_.magnet_attached && s <= 0.0) {
    s_.probe_contact = false;
    anchored_ = false;
    return;
  }
  s_.probe_contact = true;
  // Mount: a preloaded spring resting on a forward stop. It compresses
  // linearly within the stroke, then hits the rear hard stop; it cannot
  // extend, so a pull (magnet holding the hood) goes straight through the
  // forward stop.
  const double stroke = p_.probe_stroke_m;
  const double s_dot = -v_tip.dot(n);
  double fm;
  if (s < 0.0) {
    fm = p_.probe_stop_stiffness_npm * s + p_.probe_stop_damping_nspm * s_dot;
  } else {
    fm = p_.probe_stiffness_npm * std::min(s, stroke) + p_.probe_damping_nspm * s_dot;
    if (s > stroke) {
      fm += series(p_.probe_stop_stiffness_npm, pr.material.stiffness_npm) * (s - stroke) +
            p_.probe_stop_damping_nspm * s_dot;
    }
  }
  if (!s_.magnet_attached) fm = std::max(0.0, fm);
  s_.mount_force_n = fm;

  // Tangential stick-slip through an anchor on the surface.
  const double clamp = s_.magnet_attached ? p_.magnet_attract_n : 0.0;
  s_.magnet_force_n = std::max(s_.magnet_force_n, clamp);
  const Eigen::Vector3d surf = tip - gap * n;
  if (!anchored_) {
    anchor_ = surf;
    anchored_ = true;
  }
  Eigen::Vector3d dtan = surf - anchor_;
  dtan -= dtan.dot(n) * n;
  const Eigen::Vector3d vt = v_tip - v_tip.dot(n) * n;
  // Light tangential damping (2 % of the stiffness per m/s) keeps the stick
  // phase from ringing at the 1 kHz step.
  Eigen::Vector3d ft = -p_.probe_tangential_stiffness_npm * (dtan + 0.02 * vt);
  const double f_limit = pr.material.friction * std::max(0.0, fm + clamp);
  const double ft_norm = ft.norm();
  if (ft_norm > f_limit) {
    // Slip: move the anchor so the spring force sits on the friction cone.
    const double keep = ft_norm > 1e-12 ? f_limit / ft_norm : 0.0;
    anchor_ = surf - keep * dtan;
    ft *= keep;
  }
  s_.tangential_force_n = ft.norm();
  const Eigen::Vector3d f = fm * n + ft;
  s_.force_world += f;
  s_.torque_body += R.transpose() * r.cross(f);

  if (s_.magnet_attached) {
    // Twist = change of the vehicle's heading since attaching: a yaw pries
    // the hood's edge off the surface, while roll/pitch (the tilt needed to
    // pull or push) are taken up by the mount's gimbal.
    const double twist_signed = std::remainder(std::atan2(axis.y(), axis.x()) -
                                                   std::atan2(twist_ref_.y(), twist_ref_.x()),
                                               2.0 * M_PI);
    const double twist = std::abs(twist_signed);
    s_.twist_rad = twist;
    // Prying: the yaw-rigid hood face resists the twist with a moment.
    const double yaw_rate = (R * x.w).z();
    const double m_pry =
        p_.magnet_pry_stiffness_nmprad * twist_signed + p_.magnet_pry_damping_nmsprad * yaw_rate;
    s_.pry_moment_nm = std::abs(m_pry);
    s_.torque_body += R.transpose() * Eigen::Vector3d(0.0, 0.0, -m_pry);
    const double frac = std::min(1.0, twist / (p_.magnet_twist_full_deg * kDeg));
    s_.release_force_n = p_.magnet_release_straight_n -
                         (p_.magnet_release_straight_n - p_.magnet_release_twisted_n) * frac;
    s_.peel_load_n = std::max(0.0, -fm) + p_.magnet_lateral_factor * s_.tangential_force_n;
    if (s_.peel_load_n / s_.release_force_n + s_.pry_moment_nm / p_.magnet_release_moment_nm >= 1.0) {
      detach();
    }
  } else {
    s_.twist_rad = 0.0;
  }
}

}  // namespace aerondt::sim
