// The paper's physical-interaction controller as an InteractionController:
// force observer (100 Hz) -> admittance filter on the nominal trajectory
// (50 Hz) -> PD with force feed-forward (200 Hz). Mode::PdBaseline is the
// manual-pilot-like comparison: same PD, no admittance, no force feedback;
// its observer still runs so the contact force can be logged.
//
// Reference composition: p_r = p_d + d, v_r = v_d + d' (d from the admittance
// filter), a_r = a_d. Adding d'' to a_r as well (parameter
// admittance_accel_feedforward) makes the vehicle emulate the 0.5 kg virtual
// mass, which needs force feedback faster than the observer's 1/L = 0.13 s:
// against the simulated probe mount (250 N/m) that loop rings at ~0.4 Hz and
// its linearization has a pole pair at +0.02 +- 15i (see the closed-loop test).
//
// From the first press on (admittance on, the push along the probe above
// pivot_engage_force) the observer the controller feeds back runs at
// contact_observer_gain (1/L 0.04 s instead of 0.13 s: less lag for the
// mount's 7-15 rad/s ring to be pumped through); state() reports the
// paper's observer throughout (reportObserver), which the steps and the
// supervisor read.
//
// In contact (admittance on, probe pressing) the pivot compensation
// (pivot_compensation.hpp) adds the collective lift a body pinned at its
// probe tip needs for the turn the inner loop intends.
//
// Commands may arrive in any order: setTrajectory/hold replace the nominal
// reference at once (the compliant reference is recomposed immediately, so a
// PD tick before the next 50 Hz update already tracks it); enableAdmittance
// (true) starts the offset from zero, (false) releases it smoothly: the offset
// at that moment decays to zero with time constant admittance_release_tau
// (0 = at once), so p_r -> p_d without a jump toward a wall; bias
// estimation can begin/end at any time, a second begin restarts it. Before any
// command the controller holds the first pose it sees in telemetry.
#pragma once

#include "controller_params.hpp"

#include <optional>
#include <vector>

#include "aerondt/interfaces/interaction_controller.hpp"

namespace aerondt::contact_controller {

/// Look-ahead of the keep-out plane (setKeepOut): a body that would reach it
/// within this time at its closing speed has the plane moved out by what it
/// would be beyond it then, so it brakes before it (a probe that slips off a
/// 200 mm pipe sends the body on at ~0.2 m/s: the PD, kv ~3 1/s, overshoots
/// a plain bound by ~2.5 cm, most of the room to the cage). Moving the plane
/// out by the closing speed times this whatever the room (4 cm while
/// pressing) pulled pressing bodies back: 106 instead of 127 targets of the
/// paper's 200 envelope runs.
inline constexpr double kKeepOutBrakeS = 0.5;
/// The keep-out plane bounds a reference within this of its point only: it
/// stands for the touched surface there (the body presses ~0.26 m from it).
inline constexpr double kKeepOutRadiusM = 0.6;

class ContactController final : public InteractionController {
 public:
  explicit ContactController(const ControllerParams& params);

  [[nodiscard]] ControllerRates rates() const override { return params_.rates; }
  void setVehicle(const VehicleInfo& info) override;

  void setTrajectory(const SampledTrajectory& traj, double t0_s) override;
  void hold(const ReferenceState& state) override;
  void enableAdmittance(bool on) override;
  void beginBiasEstimation() override;
  void endBiasEstimation() override;
  void forgetForceEstimate() override;
  void suspendForceFeedback(bool on) override { feedback_suspended_ = on; }
  bool setRobustMode(bool on) override;
  bool setTransitMode(bool on) override;
  bool setKeepOut(const std::optional<KeepOutPlane>& plane) override;
  /// Records the commanded and measured tilt (at most kMaxIdentifySamples,
  /// preallocated here) while flying the robust gains; end fits it
  /// (calibration/inner_loop.hpp) and schedules the gains (gain_schedule.hpp).
  bool beginIdentification() override;
  [[nodiscard]] InnerLoopIdentification endIdentification() override;
  static constexpr std::size_t kMaxIdentifySamples = 4000;  ///< 20 s at 200 Hz
  /// Yaw-rate anti-windup (max_yaw_lead): adjusts sp.yaw_rate_radps.
  void limitYawLead(const Telemetry& tel, Setpoint& sp);

  void updateEstimator(const Telemetry& tel) override;
  void updateReference(double t_s) override;
  [[nodiscard]] Setpoint computeSetpoint(const Telemetry& tel) override;

  [[nodiscard]] const ControllerState& state() const override { return state_; }
  [[nodiscard]] double stiffnessAlong(const Eigen::Vector3d& dir_world) const override;

  [[nodiscard]] const ControllerParams& params() const { return params_; }
  /// The observer the controller feeds back and the admittance follows (at
  /// contact_observer_gain in contact); state().force_estimate_world is the
  /// paper's observer at observer_gain throughout, which the steps, the
  /// supervisor's detectors and the log read.
  [[nodiscard]] const ForceObserver& observer() const { return observer_; }
  [[nodiscard]] const ForceObserver& reportObserver() const { return report_; }
  [[nodiscard]] double mass_kg() const { return mass_kg_; }

 private:
  void initFromTelemetry(const Telemetry& tel);
  void selectGains();  ///< pd_'s Kp/Kv: Table I (or the schedule's), or the robust fallback
  /// The observer's contact bandwidth (contact_observer_gain) on or off.
  void setContactObserver(bool on);
  /// The control observer's force along the probe axis (> 0: pressing), N.
  [[nodiscard]] double push() const;
  void recordTilt(const Telemetry& tel, const Setpoint& sp);
  /// Nominal at t, then p_r = p_d + admittance offset (no filter step).
  void compose(double t_s);
  /// The reference put back onto the keep-out plane if beyond it
  /// (setKeepOut); with the body's state, a plane moved out by what the body
  /// closes on it in kKeepOutBrakeS, so it brakes before it, not after.
  void keepOut(ReferenceState& ref, const Telemetry* tel = nullptr) const;
  [[nodiscard]] double keepOutMargin(const Telemetry* tel) const;

  ControllerParams params_;
  ForceObserver observer_;  // control: contact_observer_gain in contact
  ForceObserver report_;    // the paper's, reported (state().force_estimate_world)
  AdmittanceFilter admittance_;
  PdConfig pd_;
  bool robust_ = false;  ///< setRobustMode: robust_kp / robust_kv instead of Table I
  bool feedback_suspended_ = false;  ///< suspendForceFeedback: no f_hat / m in the PD
  /// forgetForceEstimate: no free-flight lead for kLeadAfterForgetS (the
  /// probe may still touch, and the estimate that says so restarts).
  bool lead_blocked_ = false;
  double lead_from_s_ = -1e300;
  bool transit_ = false;  ///< setTransitMode (with params_.transit_robust_gains: robust gains too)
  double mass_kg_ = 2.3;

  SampledTrajectory traj_;
  double t0_s_ = 0.0;
  bool has_traj_ = false;
  std::optional<KeepOutPlane> keep_out_;  // setKeepOut
  bool initialized_ = false;  // a nominal exists (command or first telemetry)
  ReferenceState hold_;
  double t_ref_s_ = 0.0;      // time the reference was composed for
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  // Ki * integral of p_r - p, m/s^2
  Eigen::Vector3d released_ = Eigen::Vector3d::Zero();  // decaying offset after disable
  Eigen::Vector3d tip_body_ = Eigen::Vector3d::Zero();    // probe tip, body frame
  Eigen::Vector3d tip_offset_ = Eigen::Vector3d::Zero();  // tip tracking (tip_tracking)
  Eigen::Matrix3d attitude_ = Eigen::Matrix3d::Identity();  // last odometry attitude
  PivotCompensator pivot_;                                  // pivot_compensation
  Eigen::Vector3d last_thrust_cmd_ = Eigen::Vector3d::Zero();  // previous setpoint's
  double released_t_s_ = 0.0;
  double yaw_cmd_rad_ = 0.0;  // integral of the yaw-rate output (yaw anti-windup)
  double yaw_cmd_t_s_ = 0.0;
  bool yaw_cmd_init_ = false;
  ControllerState state_;
  std::vector<calibration::TiltSample> tilt_log_;  // identification recording
  bool identifying_ = false;
  std::optional<GainChoice> scheduled_;  // after endIdentification
  PivotConfig pivot_cfg_;                // as configured from the vehicle
  bool contact_observer_ = false;        // observer at contact_observer_gain
};

}  // namespace aerondt::contact_controller
