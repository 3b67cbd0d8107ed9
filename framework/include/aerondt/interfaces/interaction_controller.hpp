// InteractionController: telemetry + reference -> setpoint. The paper's
// contact controller (force observer, admittance filter, PD) or any other.
// The host runs its three loops at the rates it declares, in this order
// within a tick: updateEstimator, updateReference, computeSetpoint.
#pragma once

#include "aerondt/calibration/inner_loop.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/component.hpp"
#include "aerondt/trajectory/reference.hpp"

#include <optional>

namespace aerondt {

struct ControllerRates {
  double control_hz = 200.0;    ///< computeSetpoint
  double estimator_hz = 100.0;  ///< updateEstimator
  double reference_hz = 50.0;   ///< updateReference (trajectory + admittance)
};

/// What the controller is doing, for logs and for mission steps.
struct ControllerState {
  ReferenceState nominal;          ///< p_d from the trajectory
  ReferenceState reference;        ///< p_r after admittance
  Eigen::Vector3d force_estimate_world = Eigen::Vector3d::Zero();  ///< bias removed
  Eigen::Vector3d force_bias_world = Eigen::Vector3d::Zero();
  bool admittance_enabled = false;
  bool trajectory_finished = true;
};

/// What the controller made of an inner-loop identification (the
/// <Identify/> step): the fitted model, the gains it now flies with their
/// stability margin, and whether it allows contact on this vehicle.
struct InnerLoopIdentification {
  bool supported = false;          ///< false: the controller does not identify
  calibration::InnerLoopFit fit;   ///< the fit (status, model, r2)
  std::string gains;               ///< the gain set flown from now on
  calibration::LoopMargins margins;  ///< of that gain set on the fitted model
  bool pivot_compensation = false; ///< the pivot compensation is on
  /// False when no gain set is stable with the margin the controller needs:
  /// the vehicle is outside what it can fly in contact; `refusal` says why.
  bool contact_allowed = true;
  std::string refusal;
};

/// A half-space boundary for the body reference (setKeepOut).
struct KeepOutPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< unit, towards the allowed side
};

class InteractionController : public Component {
 public:
  [[nodiscard]] virtual ControllerRates rates() const = 0;
  /// Vehicle constants (mass, c_f, rotor axes) before the first update.
  virtual void setVehicle(const VehicleInfo& info) = 0;

  /// Follow `traj`, starting at time t0_s. Replaces any current trajectory.
  virtual void setTrajectory(const SampledTrajectory& traj, double t0_s) = 0;
  /// Hold the given state (e.g. on abort). Keeps admittance as it is.
  virtual void hold(const ReferenceState& state) = 0;
  virtual void enableAdmittance(bool on) = 0;
  /// Start averaging the force estimate; finish stores it as bias.
  virtual void beginBiasEstimation() = 0;
  virtual void endBiasEstimation() = 0;
  /// The contact is known to have ended (the magnetic hood let go): take the
  /// external force as zero from now on (the bias is kept), so the force
  /// feedback does not keep pushing against a force that is gone while the
  /// estimate decays. Default: nothing (a controller without an estimate).
  virtual void forgetForceEstimate() {}
  /// While on, fly without the force feedback (Eq. 5's f_hat / m is not
  /// subtracted; the estimate and any model-error bias stay): a probe the
  /// magnetic hood holds, whose pull the feedback would cancel with as much
  /// thrust away from the surface, sustaining the pull it measures. Default:
  /// nothing (a controller without force feedback).
  virtual void suspendForceFeedback(bool /*on*/) {}
  /// Fly with the controller's robust fallback: a lower position-loop
  /// bandwidth with the phase margin to stay stable on a slower or later
  /// inner loop than the nominal gains assume. The safety supervisor switches
  /// it on when the vehicle oscillates (and it stays on for the rest of the
  /// flight). Returns false if the controller has no such mode (the default).
  virtual bool setRobustMode(bool /*on*/) { return false; }
  /// The runtime says when the vehicle flies free between surfaces (Approach,
  /// Hover, ReturnHome, Land, Idle: on) and when it works at one
  /// (PrepareContact to Detach: off). A controller may fly its robust gains in
  /// transit; returns true if it does (then the runtime checks, on the first
  /// free flight on the contact gains, that they do not ring). Default: no.
  virtual bool setTransitMode(bool /*on*/) { return false; }
  /// While a probe presses on a surface: a plane the body reference must stay
  /// on the near side of (`point` on it, `normal` the unit normal pointing to
  /// the side the vehicle may be on), so that the cage is kept off the
  /// surface when the probe slips off it (a probe sliding round a 200 mm pipe
  /// let the admittance run the body 7 cm on towards the goal depth behind
  /// the surface, and the cage met the pipe). A reference beyond it is put
  /// back onto it and its motion across it removed. std::nullopt: none.
  /// Returns true if the controller keeps it (the default: false).
  virtual bool setKeepOut(const std::optional<KeepOutPlane>& /*plane*/) { return false; }

  /// Inner-loop identification. begin: record the commanded and the
  /// measured tilt from now on (in free flight; the controller may fly its
  /// robust gains meanwhile); false if the controller does not identify (the
  /// default). end: fit the recording, schedule the gains from the model and
  /// say what it did (called once, off the control loop's time budget: the
  /// fit takes some 10-50 ms).
  virtual bool beginIdentification() { return false; }
  [[nodiscard]] virtual InnerLoopIdentification endIdentification() { return {}; }

  /// Loops. Each <= 20 us, no allocation, never throws.
  virtual void updateEstimator(const Telemetry& tel) = 0;
  virtual void updateReference(double t_s) = 0;
  [[nodiscard]] virtual Setpoint computeSetpoint(const Telemetry& tel) = 0;

  [[nodiscard]] virtual const ControllerState& state() const = 0;
  /// Effective stiffness (N/m) of the closed loop against a wall along the
  /// unit world direction: n^T K n for the admittance filter. Mission steps
  /// use it to place the Move Forward goal depth = F_desired / stiffness.
  [[nodiscard]] virtual double stiffnessAlong(const Eigen::Vector3d& dir_world) const = 0;
};

}  // namespace aerondt
