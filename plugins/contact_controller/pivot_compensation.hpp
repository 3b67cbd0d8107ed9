// Pivot compensation: the collective lift a vehicle pinned at its probe tip
// needs to turn as the inner loop intends.
//
// Pressed on a wall and held there (by the magnetic hood, or by friction under
// the push), the vehicle is pinned at the probe tip: its pitch and its height
// are one degree of freedom, the rotation about the tip. That pendulum has
// the inertia J + m r^2 (0.025 + 2.3 * 0.27^2 = 0.19 kg m^2 for the Elios 3
// class, 7.7 times the free-flight pitch inertia the inner loop is tuned
// for), so the inner loop turns it ~2.8x slower and any vertical force
// (turbulence, the collective itself) rocks it about the tip. The rocking is
// what the force estimate shows: at rest the estimated normal force is minus
// the thrust's horizontal part, T sin(pitch), and 10 mrad of pitch are 0.23 N.
//
// The inner loop's attitude law is known (a second-order response, natural
// frequency wn and damping zeta: VehicleInfo or the controller's parameters),
// so its intended angular acceleration toward the commanded thrust direction
// is
//   alpha = -wn^2 e_R - 2 zeta wn omega       (roll and pitch; yaw excluded)
// and a body pinned at r_tip must accelerate its centre by a = -R (alpha x
// r_tip) for it. The compensation adds the vertical part of that to the
// commanded acceleration: the collective lifts the body along the arc, the
// inner loop only has to turn its own inertia, as in free flight. The
// horizontal part (along the probe, 9 % of it at a 5 deg press) is left out:
// along the probe the pin is the compliant mount, not a rigid pivot, and
// feeding it closes a loop through the contact force.
//
// Engaged only while the probe presses: the estimated push along the probe
// axis ramps the gain from 0 at engage_force_n to 1 at engage_force_n +
// engage_ramp_n (in free flight the body is not pinned and the term would
// only bounce it), and released for the rest of the press once the tip
// (odometry, 0.25 s low-pass) has slid release_slip_m across the probe axis:
// a sliding tip is no pivot, and lifting the body along an arc about it
// walks it further (a probe seated below a small pipe's crest, beyond the
// hood's self-alignment, runs down the flank). High-passed at highpass_hz: a
// steady attitude error in contact is the inner loop's integral holding a
// steady moment, not an acceleration. Gain 0 is Eq. (5) exactly.
#pragma once

#include <Eigen/Core>

namespace aerondt::contact_controller {

struct PivotConfig {
  double gain = 1.0;                 ///< 0 = off
  double bandwidth_radps = 14.0;     ///< inner loop's roll/pitch natural frequency
  double damping = 0.8;              ///< and damping ratio
  double highpass_hz = 0.2;          ///< removes the steady part
  double engage_force_n = 0.5;       ///< push along the probe where the ramp starts
  double engage_ramp_n = 1.0;        ///< full gain this much above it
  double release_slip_m = 0.015;     ///< off once the tip slid this far (until the push ends)
  double dt_s = 0.005;               ///< update period (the PD's)
  double max_accel_mps2 = 0.0;       ///< bound on the output; 0 = none
};

class PivotCompensator {
 public:
  static constexpr double kTipTimeConstantS = 0.25;  ///< low-pass of the watched tip
  void configure(const PivotConfig& cfg);
  void reset();

  /// One PD tick. `attitude`: measured body-to-world rotation; `omega_body`:
  /// measured body rates; `thrust_cmd_world`: the thrust acceleration last
  /// commanded (where the inner loop is turning to); `tip_body`: the probe
  /// tip; `push_n`: estimated force the probe presses with (along the probe,
  /// positive pressing). Returns the acceleration to add (world, z only).
  Eigen::Vector3d update(const Eigen::Matrix3d& attitude, const Eigen::Vector3d& omega_body,
                         const Eigen::Vector3d& thrust_cmd_world, const Eigen::Vector3d& tip_body,
                         double push_n, const Eigen::Vector3d& position_world);

  /// The body acceleration a tip-pinned vehicle needs for the inner loop's
  /// intended turn (before gating and filtering), world frame.
  [[nodiscard]] Eigen::Vector3d pinnedAcceleration(const Eigen::Matrix3d& attitude,
                                                   const Eigen::Vector3d& omega_body,
                                                   const Eigen::Vector3d& thrust_cmd_world,
                                                   const Eigen::Vector3d& tip_body) const;
  [[nodiscard]] double engagement() const { return engagement_; }

  [[nodiscard]] const PivotConfig& config() const { return cfg_; }

 private:
  PivotConfig cfg_;
  double hp_k_ = 0.0;      // high-pass step, from highpass_hz and dt_s
  double tip_k_ = 0.0;     // tip low-pass step
  double a_lp_ = 0.0;      // low-pass state of the vertical acceleration
  bool primed_ = false;
  double engagement_ = 0.0;
  bool pinned_ = true;     // false once the tip slid while pressed
  bool tracking_ = false;  // the tip is being watched (pressing)
  Eigen::Vector3d tip0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_lp_ = Eigen::Vector3d::Zero();
};

}  // namespace aerondt::contact_controller
