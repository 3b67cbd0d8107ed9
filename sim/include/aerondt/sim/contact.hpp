// Contact of the vehicle with the world:
//  - cage: a sphere (radius cage_radius_m) against every enabled primitive,
//    spring-damper normal force (cage stiffness in series with the surface's)
//    and velocity-regularised Coulomb friction;
//  - probe: the tip on a compliant mount along body +x (spring, damper,
//    limited stroke, then a hard stop), stick-slip Coulomb friction through
//    a tangential anchor spring;
//  - magnetic hood (ferromagnetic surfaces only): pulls the tip in within
//    magnet_range_m, attaches on touch and then holds in tension. It releases
//    when  pull + lateral_factor * |tangential load|  >=  F_release(twist),
//    F_release = F_straight - (F_straight - F_twisted) * min(|twist| / twist_full, 1),
//    twist = change of the vehicle's heading (yaw) since attaching: a yaw
//    while backing off pries the hood's edge off the surface; roll/pitch (the
//    tilt needed to push or pull) are absorbed by the mount's gimbal.
//    With the defaults (11 N straight, 4 N at 60 deg) a straight pull needs
//    11 N while a 60 deg yaw while backing off releases at about 4 N.
//    The mount is rigid in yaw, so a twist also bends the hood face against
//    the wall: a prying moment M = k_pry twist + c_pry yaw rate acts on the
//    vehicle (it resists the twist), and the hood lets go when
//      peel / F_release(twist) + |M| / M_release  >=  1.
//    M_release (0.22 N m) is the 11 N hold about a 2 cm hood edge, so a
//    twist of ~10 deg about the probe tip pries the hood off with little
//    pull, within a quadrotor's yaw authority; a yaw about the body centre
//    instead loads the probe tip sideways (stick friction takes the moment).
//    The hood attracts and attaches only with its face flush, within the
//    gimbal's probe_self_align_deg, and a released hood attaches again only
//    after the tip has left the surface (gap > magnet_range_m).
// compute() never allocates.
#pragma once

#include "aerondt/sim/dynamics.hpp"
#include "aerondt/sim/world.hpp"

namespace aerondt::sim {

struct ContactState {
  // Totals on the vehicle.
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_body = Eigen::Vector3d::Zero();
  bool cage_collision = false;
  int cage_primitive = -1;
  Eigen::Vector3d cage_force_world = Eigen::Vector3d::Zero();  ///< the cage's part of force_world
  bool cage_on_floor = false;  ///< every primitive the cage touches is a floor (an upward plane)
  // Probe.
  bool probe_contact = false;
  int probe_primitive = -1;          ///< surface under/near the tip
  Eigen::Vector3d probe_normal = Eigen::Vector3d::Zero();  ///< outward, world
  Eigen::Vector3d tip_world = Eigen::Vector3d::Zero();     ///< uncompressed tip
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  ///< on the surface
  double gap_m = 1e9;                ///< tip to surface (negative: compressed)
  double compression_m = 0.0;        ///< mount compression (negative: extension)
  double mount_force_n = 0.0;        ///< + pushes the vehicle away from the wall
  double tangential_force_n = 0.0;
  double misalignment_rad = 0.0;     ///< probe axis vs -normal
  // Magnet.
  bool magnet_attached = false;
  double magnet_force_n = 0.0;       ///< attraction before touch / clamp while attached
  double twist_rad = 0.0;
  double release_force_n = 0.0;      ///< current release threshold
  double peel_load_n = 0.0;          ///< current pull + lateral share
  double pry_moment_nm = 0.0;        ///< current prying moment on the hood
};

class ContactModel {
 public:
  explicit ContactModel(const VehicleParams& p);
  /// Contact forces for the body state; updates the stateful parts (friction
  /// anchor, magnet attachment). `dt` is the step the result is held over.
  void compute(const World& world, const BodyState& x, double dt);
  [[nodiscard]] const ContactState& state() const { return s_; }
  /// Drops the magnet (e.g. the surface vanished).
  void detach();

 private:
  void cage(const World& world, const BodyState& x, const Eigen::Matrix3d& R);
  void probe(const World& world, const BodyState& x, const Eigen::Matrix3d& R, double dt);

  VehicleParams p_;
  ContactState s_;
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();  ///< stick point on the surface
  bool anchored_ = false;
  Eigen::Vector3d twist_ref_ = Eigen::Vector3d::UnitX();  ///< probe axis at attach, world
  int attached_primitive_ = -1;
  bool magnet_armed_ = true;  ///< false after a release until the tip leaves the surface
};

}  // namespace aerondt::sim
