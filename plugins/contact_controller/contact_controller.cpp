#include "contact_controller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aerondt::contact_controller {

namespace {
constexpr double kLeadAfterForgetS = 1.0;
}  // namespace

ContactController::ContactController(const ControllerParams& params) : params_(params) {
  admittance_.configure(params_.admittance);
  setVehicle(VehicleInfo{});
}

void ContactController::setVehicle(const VehicleInfo& info) {
  mass_kg_ = params_.mass_kg > 0.0 ? params_.mass_kg : info.mass_kg;
  ObserverConfig oc = params_.observer;
  oc.mass_kg = mass_kg_;
  oc.thrust_coefficient =
      params_.thrust_coefficient > 0.0 ? params_.thrust_coefficient : info.thrust_coefficient;
  oc.rotor_axis_body = info.rotor_axis_body;
  oc.commanded_thrust =
      info.rotor_speed_rate_hz >= 0.0 && info.rotor_speed_rate_hz < params_.min_rotor_speed_rate_hz;
  for (auto& a : oc.rotor_axis_body) {
    a = a.norm() > 1e-9 ? Eigen::Vector3d(a.normalized()) : Eigen::Vector3d::UnitZ();
  }
  const Eigen::Vector3d bias = observer_.bias();
  observer_.configure(oc);
  observer_.setBias(bias);
  const Eigen::Vector3d report_bias = report_.bias();
  report_.configure(oc);
  report_.setBias(report_bias);
  contact_observer_ = false;
  pd_ = params_.pd;
  selectGains();
  tip_body_ = info.probe_tip_body.allFinite() ? info.probe_tip_body : Eigen::Vector3d::Zero();
  pd_.max_tilt_rad = params_.max_tilt_rad > 0.0 ? params_.max_tilt_rad : info.max_tilt_rad;
  PivotConfig pc = params_.pivot;
  if (!(pc.bandwidth_radps > 0.0)) pc.bandwidth_radps = info.attitude_bandwidth_radps;
  if (!(pc.damping > 0.0)) pc.damping = info.attitude_damping;
  pivot_cfg_ = pc;
  pivot_.configure(pc);
}

void ContactController::setTrajectory(const SampledTrajectory& traj, double t0_s) {
  if (traj.empty() || !(traj.dt_s > 0.0) || !std::isfinite(t0_s)) return;
  traj_ = traj;  // the only allocation: a command, not a loop
  t0_s_ = t0_s;
  has_traj_ = true;
  initialized_ = true;
  state_.trajectory_finished = false;
  compose(t0_s);
}

void ContactController::hold(const ReferenceState& s) {
  if (!s.position.allFinite() || !std::isfinite(s.yaw_rad)) return;
  hold_ = ReferenceState{};
  hold_.position = s.position;
  hold_.yaw_rad = s.yaw_rad;
  has_traj_ = false;
  initialized_ = true;
  state_.trajectory_finished = true;
  compose(t_ref_s_);
}

void ContactController::enableAdmittance(bool on) {
  const bool allowed = on && params_.mode == Mode::Admittance;
  if (allowed == state_.admittance_enabled) return;
  if (!allowed) {
    released_ = params_.admittance_release_tau_s > 0.0 ? Eigen::Vector3d(admittance_.offset() + tip_offset_)
                                                       : Eigen::Vector3d::Zero();
    tip_offset_.setZero();
    released_t_s_ = t_ref_s_;
  } else {
    released_.setZero();
  }
  admittance_.reset();
  state_.admittance_enabled = allowed;
  setContactObserver(false);
  compose(t_ref_s_);
}

void ContactController::beginBiasEstimation() {
  observer_.beginBias();
  report_.beginBias();
}

void ContactController::endBiasEstimation() {
  observer_.endBias();
  report_.endBias();
  // The bias now takes out of the force feedback what the integral was
  // compensating (the observer's offset under force feedback): keeping both
  // would count it twice. Bumpless: -(f - b)/m replaces -f/m + b/m. Where
  // the PD keeps the bias (bias_feedforward; vertical_bias_feedforward: its
  // z) the feedback does not change, so the integral stays: zeroing its z
  // there stepped the thrust by what it held (a vehicle of another mass then
  // sat up to 12 cm off the target's height all through the contact, with
  // the integral frozen; on a 200 mm pipe the probe seated off the crest and
  // the cage met the pipe).
  if (params_.force_feedback && params_.bias_feedforward) {
    // the whole bias stays in the feedback: nothing counted twice
  } else if (params_.force_feedback && params_.vertical_bias_feedforward) {
    integral_.head<2>().setZero();
  } else {
    integral_.setZero();
  }
  state_.force_bias_world = report_.bias();
  state_.force_estimate_world = report_.estimate();
}

void ContactController::setContactObserver(bool on) {
  // Not with the pivot compensation: its lift from the push, estimated
  // 3x faster, rang the nominal vehicle's contact up (force std 0.3 -> 1 N).
  on = on && state_.admittance_enabled && !robust_ && !(pivot_.config().gain > 0.0) &&
       params_.contact_observer_gain.minCoeff() > 0.0;
  if (on == contact_observer_) return;
  contact_observer_ = on;
  const ObserverConfig& oc = params_.observer;
  observer_.setBandwidth(on ? params_.contact_observer_gain : oc.gain,
                         on && params_.contact_lowpass_cutoff_radps > 0.0
                             ? params_.contact_lowpass_cutoff_radps
                             : oc.cutoff_radps);
}

bool ContactController::setRobustMode(bool on) {
  robust_ = on;
  if (on) setContactObserver(false);
  selectGains();
  return true;
}

bool ContactController::setTransitMode(bool on) {
  transit_ = on;
  selectGains();
  return params_.transit_robust_gains;
}

void ContactController::selectGains() {
  const bool robust = robust_ || identifying_ || (transit_ && params_.transit_robust_gains);
  const Gains robust_gains{params_.robust_kp, params_.robust_kv, params_.robust_ki};
  Gains g{params_.pd.kp, params_.pd.kv, params_.pd.ki};
  if (scheduled_ && scheduled_->scale < 1.0) {
    g = scheduled_->gains;  // refused contact: the softened gains throughout
  } else if (robust_ && scheduled_ && scheduled_->share <= 0.0) {
    // The supervisor's fallback (an oscillation) on a vehicle already flying
    // the robust gains: softer still, for the way out and the landing.
    g = softenedGains(robust_gains, kRobustModeScale);
  } else if (robust) {
    g = robust_gains;
  } else if (scheduled_) {
    g = scheduled_->gains;
  }
  pd_.kp = g.kp;
  pd_.kv = g.kv;
  pd_.ki = g.ki;
}

bool ContactController::beginIdentification() {
  if (!params_.identify) return false;
  tilt_log_.clear();
  tilt_log_.reserve(kMaxIdentifySamples);  // a command, not a loop: the loop only appends
  identifying_ = true;
  selectGains();
  return true;
}

InnerLoopIdentification ContactController::endIdentification() {
  InnerLoopIdentification out;
  out.supported = true;
  identifying_ = false;
  out.fit = calibration::fitInnerLoop(tilt_log_);
  const Gains table{params_.pd.kp, params_.pd.kv, params_.pd.ki};
  const Gains robust{params_.robust_kp, params_.robust_kv, params_.robust_ki};
  const GainChoice c = scheduleGains(out.fit, table, robust, params_.schedule);
  scheduled_ = c;
  PivotConfig pc = pivot_cfg_;
  if (!c.pivot) pc.gain = 0.0;
  if (out.fit.ok() && c.pivot) {
    pc.bandwidth_radps = out.fit.model.bandwidth_radps;
    pc.damping = out.fit.model.damping;
  }
  pivot_.configure(pc);
  selectGains();
  out.gains = c.label;
  if (params_.free_flight_lead_s > 0.0 && out.fit.ok()) {
    const calibration::LoopMargins led = calibration::positionLoopMargins(
        pd_.kp.x(), pd_.kv.x(), out.fit.model, params_.schedule.feedback_delay_s,
        params_.free_flight_lead_s);
    // Worded apart from the unled "phase margin ... gain margin" that follows
    // in the identification event, which metrics.json reads.
    out.gains += fmt::format("; in free flight led by {:g} s: margins {:.1f} deg at {:.2f} rad/s and {:.1f} dB",
                             params_.free_flight_lead_s, led.phase_margin_deg, led.crossover_radps,
                             led.gain_margin_db);
  }
  out.margins = c.margins;
  out.pivot_compensation = pc.gain > 0.0;
  out.contact_allowed = c.contact_allowed;
  out.refusal = c.refusal;
  return out;
}

void ContactController::recordTilt(const Telemetry& tel, const Setpoint& sp) {
  if (!identifying_ || state_.admittance_enabled || tilt_log_.size() >= tilt_log_.capacity()) return;
  const double a = sp.thrust_acceleration_world.norm();
  if (!(a > 1e-6)) return;
  const Eigen::Matrix3d r = tel.pose.orientation.normalized().toRotationMatrix();
  const double yaw = tel.pose.yaw_rad();
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto heading = [&](const Eigen::Vector3d& z) {
    return Eigen::Vector2d(c * z.x() + s * z.y(), -s * z.x() + c * z.y());
  };
  calibration::TiltSample t;
  t.t_s = tel.t_s;
  t.command = heading(sp.thrust_acceleration_world / a);
  t.measured = heading(r.col(2));
  if (t.command.allFinite() && t.measured.allFinite() && std::isfinite(t.t_s)) tilt_log_.push_back(t);
}

void ContactController::forgetForceEstimate() {
  lead_blocked_ = true;
  observer_.forget();
  report_.forget();
  state_.force_estimate_world = report_.estimate();
}

void ContactController::initFromTelemetry(const Telemetry& tel) {
  if (initialized_ || !tel.pose.position.allFinite()) return;
  hold_ = ReferenceState{};
  hold_.position = tel.pose.position;
  const double yaw = tel.pose.yaw_rad();
  hold_.yaw_rad = std::isfinite(yaw) ? yaw : 0.0;
  initialized_ = true;
  state_.trajectory_finished = true;
  compose(tel.t_s);
}

void ContactController::updateEstimator(const Telemetry& tel) {
  initFromTelemetry(tel);
  observer_.update(tel);
  report_.update(tel);
  if (tel.pose.orientation.coeffs().allFinite() && tel.pose.orientation.norm() > 0.5) {
    attitude_ = tel.pose.orientation.normalized().toRotationMatrix();
  }
  state_.force_estimate_world = report_.estimate();
  state_.force_bias_world = report_.bias();
  // The contact observer from the first press on (the probe pushing along
  // its axis): the approach before it keeps the free-flight observer.
  if (state_.admittance_enabled && !contact_observer_ && push() > params_.pivot.engage_force_n) {
    setContactObserver(true);
  }
}

double ContactController::push() const {
  const double tn = tip_body_.norm();
  return tn > 0.0 ? -observer_.estimate().dot(attitude_ * (tip_body_ / tn)) : 0.0;
}

void ContactController::updateReference(double t_s) {
  if (!std::isfinite(t_s)) return;
  if (state_.admittance_enabled) admittance_.update(observer_.estimate());
  if (state_.admittance_enabled && params_.tip_tracking) {
    // In contact the reference is for the probe tip: the body reference moves
    // by what the actual tilt moves the tip (pressing needs a pitch, which
    // lowers a tip 0.27 m ahead by ~2 cm per 2 N), low-passed at 1 Hz (once
    // per reference tick, whatever commands compose the reference between)
    // so odometry noise and the turbulence-driven wobble stay out of the PD.
    // Tilt only: the heading is the yaw loop's business.
    const double yaw = std::atan2(attitude_(1, 0), attitude_(0, 0));
    const Eigen::Vector3d level = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * tip_body_;
    const Eigen::Vector3d d = level - attitude_ * tip_body_;
    const double a = std::exp(-2.0 * M_PI * 1.0 / params_.rates.reference_hz);
    if (d.allFinite()) tip_offset_ = a * tip_offset_ + (1.0 - a) * d;
  }
  if (!state_.admittance_enabled && released_.any()) {
    const double dt = t_s - released_t_s_;
    if (dt > 0.0) {
      released_ *= std::exp(-dt / params_.admittance_release_tau_s);
      if (released_.norm() < 1e-6) released_.setZero();
    }
    released_t_s_ = t_s;
  }
  compose(t_s);
}

void ContactController::compose(double t_s) {
  t_ref_s_ = t_s;
  if (has_traj_) {
    const double tau = t_s - t0_s_;
    state_.nominal = traj_.at(tau);
    state_.trajectory_finished = tau >= traj_.duration_s();
  } else {
    state_.nominal = hold_;
  }
  state_.reference = state_.nominal;
  if (released_.any()) {
    state_.reference.position += released_;
    state_.reference.velocity -= released_ / params_.admittance_release_tau_s;
  }
  if (state_.admittance_enabled && params_.tip_tracking) state_.reference.position += tip_offset_;
  if (state_.admittance_enabled) {
    state_.reference.position += admittance_.offset();
    if (params_.admittance_rate_feedforward) {
      state_.reference.velocity += admittance_.offsetRate();
    }
    if (params_.admittance_accel_feedforward) {
      state_.reference.acceleration += admittance_.offsetAcceleration();
    }
  }
  keepOut(state_.reference);
}

bool ContactController::setKeepOut(const std::optional<KeepOutPlane>& plane) {
  keep_out_.reset();
  if (plane && plane->point.allFinite() && plane->normal.allFinite() && plane->normal.norm() > 1e-9) {
    keep_out_ = KeepOutPlane{plane->point, plane->normal.normalized()};
  }
  compose(t_ref_s_);
  return true;
}

double ContactController::keepOutMargin(const Telemetry* tel) const {
  if (!keep_out_ || !tel) return 0.0;
  // Only a body that would reach the plane within kKeepOutBrakeS: by how much
  // it would be beyond it then.
  const double closing = -keep_out_->normal.dot(tel->twist.linear_world);
  const double room = keep_out_->normal.dot(tel->pose.position - keep_out_->point);
  const double deficit = kKeepOutBrakeS * closing - std::max(0.0, room);
  return std::isfinite(deficit) ? std::max(0.0, deficit) : 0.0;
}

void ContactController::keepOut(ReferenceState& ref, const Telemetry* tel) const {
  if (!keep_out_) return;
  // A plane stands for the surface near where the probe touched, not beyond.
  if (!((ref.position - keep_out_->point).norm() <= kKeepOutRadiusM)) return;
  const Eigen::Vector3d& n = keep_out_->normal;
  const double beyond = n.dot(keep_out_->point - ref.position) + keepOutMargin(tel);
  if (!(beyond > 0.0)) return;
  ref.position += beyond * n;
  // No motion further across it; motion back out is kept.
  if (const double v = n.dot(ref.velocity); v < 0.0) ref.velocity -= v * n;
  if (const double a = n.dot(ref.acceleration); a < 0.0) ref.acceleration -= a * n;
}

Setpoint ContactController::computeSetpoint(const Telemetry& tel) {
  initFromTelemetry(tel);
  ReferenceState ref = state_.reference;
  if (params_.extrapolate_reference) {
    // The reference moves at 50 Hz, the PD at 200 Hz: extrapolate within one
    // reference period so the PD sees a smooth ramp instead of a staircase.
    const double tau = std::clamp(tel.t_s - t_ref_s_, 0.0, 1.0 / params_.rates.reference_hz);
    if (std::isfinite(tau) && tau > 0.0) {
      ref.position += tau * ref.velocity + 0.5 * tau * tau * ref.acceleration;
      ref.velocity += tau * ref.acceleration;
      ref.yaw_rad += tau * ref.yaw_rate_radps;
    }
  }
  keepOut(ref, &tel);
  Eigen::Vector3d ff = params_.force_feedback && !feedback_suspended_ ? observer_.estimate()
                                                                     : Eigen::Vector3d::Zero();
  if (params_.force_feedback && params_.bias_feedforward) {
    ff += observer_.bias();
  } else if (params_.force_feedback && params_.vertical_bias_feedforward) {
    ff.z() += observer_.bias().z();
  }
  // The body beyond the keep-out plane: whatever the estimate still says
  // pushes back from the surface is gone (the probe slipped off; the
  // observer lags it by 1/L), and compensating it thrusts the body on. (Cut
  // already when the body closes on the plane faster than it can brake,
  // keepOutMargin, it cost 3 paper targets and saved no plant run.)
  if (keep_out_) {
    const Eigen::Vector3d& n = keep_out_->normal;
    const double along = ff.dot(n);
    if (n.dot(tel.pose.position - keep_out_->point) < 0.0 && along > 0.0) {
      ff -= along * n;
    }
  }
  // Integral action, kept as the acceleration it adds (Ki integrated in), so
  // switching gains (robust in transit, Table I in contact) is bumpless: in
  // free flight with a Ki it integrates; otherwise (contact, where p_r - p is
  // the admittance's business, or gains without a Ki) it is frozen, so a
  // thrust-model error it found stays compensated while pressing.
  if (pd_.ki.any() && !state_.admittance_enabled) {
    const Eigen::Vector3d e = ref.position - tel.pose.position;
    if (e.allFinite()) integral_ += pd_.ki.cwiseProduct(e) / params_.rates.control_hz;
    // Anti-windup: the term stays within the limit per axis.
    const double lim = pd_.integral_limit_mps2;
    integral_ = integral_.cwiseMax(-lim).cwiseMin(lim);
  }
  Eigen::Vector3d i_acc = integral_;
  if (state_.admittance_enabled) {
    i_acc += pivot_.update(attitude_, tel.twist.angular_body, last_thrust_cmd_, tip_body_, push(),
                           tel.pose.position);
  } else {
    pivot_.reset();
  }
  // Free flight only: not at a surface (the admittance's, or an unload's with
  // the force no longer cancelled, when the tilt presses on the probe and
  // gives no acceleration), not while identifying, and not for a second
  // after the force estimate was forgotten (a release, a back-off, an
  // unload: the probe may still touch while the estimate that would say so
  // restarts; led, 3 of 20 plant surveys ended rocking in the back-off).
  if (lead_blocked_) {
    lead_from_s_ = tel.t_s + kLeadAfterForgetS;
    lead_blocked_ = false;
  }
  StateLead lead;
  if (!state_.admittance_enabled && !identifying_ && !feedback_suspended_ &&
      !(tel.t_s < lead_from_s_)) {
    lead = tiltLead(tel, ref, last_thrust_cmd_.norm(), params_.free_flight_lead_s, ff / mass_kg_);
  }
  Setpoint sp = pdSetpoint(pd_, ref, tel, ff, mass_kg_, i_acc, lead);
  last_thrust_cmd_ = sp.thrust_acceleration_world;
  // The collective the inner loop is asked for (along the body z it has):
  // the observer's rotor force when the link reports no rotor speeds.
  const double collective = mass_kg_ * sp.thrust_acceleration_world.dot(attitude_ * Eigen::Vector3d::UnitZ());
  observer_.setCommandedThrust(collective);
  report_.setCommandedThrust(collective);
  recordTilt(tel, sp);
  limitYawLead(tel, sp);
  return sp;
}

void ContactController::limitYawLead(const Telemetry& tel, Setpoint& sp) {
  const double yaw = tel.pose.yaw_rad();
  if (!(params_.max_yaw_lead_rad > 0.0) || !std::isfinite(yaw) || !std::isfinite(tel.t_s)) return;
  if (!yaw_cmd_init_) {
    yaw_cmd_rad_ = yaw;
    yaw_cmd_t_s_ = tel.t_s;
    yaw_cmd_init_ = true;
  }
  const double dt = std::clamp(tel.t_s - yaw_cmd_t_s_, 0.0, 0.1);
  yaw_cmd_t_s_ = tel.t_s;
  if (dt > 0.0) {
    // Where the heading setpoint would go with this rate; more than the lead
    // off the measured yaw: command the rate that puts it on the bound
    // instead (negative when it is already beyond: it unwinds).
    const double lead = std::remainder(yaw_cmd_rad_ + sp.yaw_rate_radps * dt - yaw, 2.0 * M_PI);
    if (std::abs(lead) > params_.max_yaw_lead_rad) {
      const double target = yaw + std::copysign(params_.max_yaw_lead_rad, lead);
      sp.yaw_rate_radps = std::clamp(std::remainder(target - yaw_cmd_rad_, 2.0 * M_PI) / dt,
                                     -pd_.max_yaw_rate_radps, pd_.max_yaw_rate_radps);
    }
  }
  yaw_cmd_rad_ = std::remainder(yaw_cmd_rad_ + sp.yaw_rate_radps * dt, 2.0 * M_PI);
}

double ContactController::stiffnessAlong(const Eigen::Vector3d& dir) const {
  const double n = dir.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) return 0.0;
  const Eigen::Vector3d u = dir / n;
  if (params_.mode == Mode::Admittance) {
    return u.dot(params_.admittance.stiffness_npm.cwiseProduct(u));
  }
  // Without admittance and force feedback the wall is held by the position
  // loop alone: m a = m Kp (p_r - p) at rest, so F = m n^T Kp n * depth.
  return mass_kg_ * u.dot(pd_.kp.cwiseProduct(u));
}

}  // namespace aerondt::contact_controller
