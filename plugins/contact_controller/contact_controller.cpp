#include "contact_controller.hpp"

#include "aerondt/log/flight_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace aerondt::contact_controller {

ContactController::ContactController(const ControllerParams& params) : params_(params) {
  admittance_.configure(params_.admittance);
  identifier_.configure(params_.identify);
  // Thrust scale: starts at 1 (the inner loop's model), 5 % sigma; walks slowly.
  thrust_scale_.configure(1.0, 0.05 * 0.05, 1e-5, 0.3 * 0.3, 0.6, 1.6);
  setVehicle(VehicleInfo{});
}

void ContactController::applySchedule(const InnerLoopModel& m, const char* source) {
  pd_.kp = params_.pd.kp;
  pd_.kv = params_.pd.kv;
  pd_.ki = params_.pd.ki;
  const bool integral = params_.free_flight_integral && !params_.pd.ki.any();
  InnerLoopModel loop = m;
  loop.delay_s += 0.5 / params_.rates.control_hz;  // the PD's own hold
  if (params_.gain_schedule) {
    gains_ = scheduleGains(params_.schedule, loop, integral);
    pd_.kp = gains_.kp;
    pd_.kv = gains_.kv;
    if (integral) pd_.ki = gains_.ki;
  } else {
    gains_ = ScheduledGains{pd_.kp, pd_.kv, pd_.ki, {}, {}, 1.0, 1.0};
    if (integral) {
      // Unscheduled gains keep a small integral (the schedule's rule at Table I).
      const LoopMargins xy = loopMargins(pd_.kp.x(), pd_.kv.x(), 0.0, loop, true);
      const LoopMargins z = loopMargins(pd_.kp.z(), pd_.kv.z(), 0.0, loop, false);
      pd_.ki = params_.schedule.integral_fraction *
               Eigen::Vector3d(pd_.kp.x() * xy.crossover_radps, pd_.kp.y() * xy.crossover_radps,
                               pd_.kp.z() * z.crossover_radps);
      gains_.ki = pd_.ki;
    }
    gains_.xy = loopMargins(pd_.kp.x(), pd_.kv.x(), pd_.ki.x(), loop, true);
    gains_.z = loopMargins(pd_.kp.z(), pd_.kv.z(), pd_.ki.z(), loop, false);
  }
  if (events_) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "{\"source\":\"%s\",\"bandwidth_radps\":%.3f,\"damping\":%.3f,\"delay_s\":%.4f,"
                  "\"kp\":[%.3f,%.3f,%.3f],\"kv\":[%.3f,%.3f,%.3f],\"ki\":[%.3f,%.3f,%.3f],"
                  "\"phase_margin_xy_deg\":%.2f,\"gain_margin_xy_db\":%.2f,\"crossover_xy_radps\":%.3f,"
                  "\"phase_margin_z_deg\":%.2f,\"gain_margin_z_db\":%.2f}",
                  source, m.bandwidth_radps, m.damping, m.delay_s, pd_.kp.x(), pd_.kp.y(),
                  pd_.kp.z(), pd_.kv.x(), pd_.kv.y(), pd_.kv.z(), pd_.ki.x(), pd_.ki.y(),
                  pd_.ki.z(), gains_.xy.phase_margin_deg, gains_.xy.gain_margin_db,
                  gains_.xy.crossover_radps, gains_.z.phase_margin_deg, gains_.z.gain_margin_db);
    events_->writeJson(t_ref_s_, "gain_schedule",
                       std::string("position gains for the inner loop (") + source + ")", buf);
  }
}

void ContactController::finishIdentification(double t_s) {
  const IdentifyResult& r = identifier_.result();
  char buf[384];
  if (r.valid) {
    const InnerLoopModel& m = r.model;
    if (m.bandwidth_radps < params_.min_bandwidth_radps) {
      std::snprintf(buf, sizeof buf,
                    "inner loop identified at %.1f rad/s, below the %.1f rad/s the contact "
                    "controller is designed for",
                    m.bandwidth_radps, params_.min_bandwidth_radps);
      refusal_ = buf;
    } else if (m.delay_s > params_.max_delay_s) {
      std::snprintf(buf, sizeof buf,
                    "inner loop delay identified at %.0f ms, above the %.0f ms the contact "
                    "controller is designed for",
                    1e3 * m.delay_s, 1e3 * params_.max_delay_s);
      refusal_ = buf;
    }
    // Measured beats believed: the pivot compensation gets the identified response.
    PivotConfig pc = pivot_.config();
    pc.bandwidth_radps = m.bandwidth_radps;
    pc.damping = m.damping;
    pivot_.configure(pc);
  }
  if (events_) {
    std::snprintf(buf, sizeof buf,
                  "{\"valid\":%s,\"bandwidth_radps\":%.3f,\"damping\":%.3f,\"delay_s\":%.4f,"
                  "\"fit_r2\":%.4f,\"samples\":%d,\"contact_allowed\":%s}",
                  r.valid ? "true" : "false", r.model.bandwidth_radps, r.model.damping,
                  r.model.delay_s, r.fit_r2, r.samples, refusal_.empty() ? "true" : "false");
    events_->writeJson(t_s, "identify",
                       r.valid ? (refusal_.empty() ? std::string("inner loop identified")
                                                   : "inner loop identified: " + refusal_)
                               : std::string("inner loop identification failed (poor fit): "
                                             "keeping the envelope's worst-corner gains"),
                       buf);
  }
  if (r.valid) applySchedule(r.model, "identified");
}

void ContactController::setVehicle(const VehicleInfo& info) {
  mass_kg_ = params_.mass_kg > 0.0 ? params_.mass_kg : info.mass_kg;
  ObserverConfig oc = params_.observer;
  oc.mass_kg = mass_kg_;
  oc.thrust_coefficient =
      params_.thrust_coefficient > 0.0 ? params_.thrust_coefficient : info.thrust_coefficient;
  oc.rotor_axis_body = info.rotor_axis_body;
  for (auto& a : oc.rotor_axis_body) {
    a = a.norm() > 1e-9 ? Eigen::Vector3d(a.normalized()) : Eigen::Vector3d::UnitZ();
  }
  const Eigen::Vector3d bias = observer_.bias();
  observer_.configure(oc);
  observer_.setBias(bias);
  pd_ = params_.pd;
  tip_body_ = info.probe_tip_body.allFinite() ? info.probe_tip_body : Eigen::Vector3d::Zero();
  pd_.max_tilt_rad = params_.max_tilt_rad > 0.0 ? params_.max_tilt_rad : info.max_tilt_rad;
  PivotConfig pc = params_.pivot;
  if (!(pc.bandwidth_radps > 0.0)) pc.bandwidth_radps = info.attitude_bandwidth_radps;
  if (!(pc.damping > 0.0)) pc.damping = info.attitude_damping;
  pivot_.configure(pc);
  if (!(observer_mass_.updates() > 0)) {
    // Observer mass: 3 % sigma around the nominal, 0.7-1.4 x.
    observer_mass_.configure(mass_kg_, std::pow(0.03 * mass_kg_, 2), 1e-4 * mass_kg_ * mass_kg_,
                             std::pow(0.3 * mass_kg_, 2), 0.7 * mass_kg_, 1.4 * mass_kg_);
  }
  if (identifier_.active()) {
    // Until the identification ends: the gains for the envelope's worst corner.
    applySchedule(InnerLoopModel{9.0, 1.0, 0.11}, "envelope worst corner, before identification");
  } else if (identifier_.done() && identifier_.result().valid) {
    applySchedule(identifier_.result().model, "identified");
  } else {
    applySchedule(InnerLoopModel{pc.bandwidth_radps, pc.damping, params_.inner_loop_delay_s},
                  "believed");
  }
}

void ContactController::setTrajectory(const SampledTrajectory& traj, double t0_s) {
  if (traj.empty() || !(traj.dt_s > 0.0) || !std::isfinite(t0_s)) return;
  if (refuse_hold_) return;  // contact refused: stay where the press would start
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
  if (on && !refusal_.empty()) {
    if (!refuse_hold_ && events_) {
      events_->write(t_ref_s_, "contact_refused", refusal_);
    }
    refuse_hold_ = true;
    return;
  }
  if (!on) refuse_hold_ = false;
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
  compose(t_ref_s_);
}

void ContactController::beginBiasEstimation() { observer_.beginBias(); }

void ContactController::endBiasEstimation() {
  observer_.endBias();
  state_.force_bias_world = observer_.bias();
  state_.force_estimate_world = observer_.estimate();
}

void ContactController::forgetForceEstimate() {
  observer_.forget();
  state_.force_estimate_world = observer_.estimate();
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
  updateThrustModel(tel);
  if (tel.pose.orientation.coeffs().allFinite() && tel.pose.orientation.norm() > 0.5) {
    attitude_ = tel.pose.orientation.normalized().toRotationMatrix();
  }
  state_.force_estimate_world = observer_.estimate();
  state_.force_bias_world = observer_.bias();
}

void ContactController::updateThrustModel(const Telemetry& tel) {
  if (!params_.hover_thrust_estimation) return;
  const double dt = thrust_t_s_ >= 0.0 ? tel.t_s - thrust_t_s_ : 0.0;
  thrust_t_s_ = tel.t_s;
  if (!(dt > 0.0) || dt > 0.2 || !tel.pose.orientation.coeffs().allFinite()) return;
  const Eigen::Matrix3d R = tel.pose.orientation.normalized().toRotationMatrix();
  const double acc_z = (R * tel.imu_specific_force_body).z();  // (a + g e3).z
  const double cmd_z = last_thrust_cmd_.z();
  const double rot_z = observer_.thrustWorld().z();
  if (!std::isfinite(acc_z) || !(cmd_z > 0.0)) return;
  const double fa = lp_acc_z_.step(acc_z, dt, 1.0);
  const double fc = lp_cmd_z_.step(cmd_z, dt, 1.0);
  const double fr = lp_rot_z_.step(rot_z, dt, 1.0);
  // Free flight only: a pressed or held probe is an external force, not a model error.
  if (state_.admittance_enabled || observer_.estimate().norm() > 3.0) return;
  thrust_scale_.update(fc, fa, dt);
  if (observer_.config().thrust_coefficient > 0.0 && fr > 0.0) {
    observer_mass_.update(fa, fr, dt);
    ObserverConfig oc = observer_.config();
    if (std::abs(oc.mass_kg - observer_mass_.value()) > 1e-4) {
      oc.mass_kg = observer_mass_.value();
      observer_.setMass(oc.mass_kg);
    }
  }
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
  const Eigen::Vector3d ff =
      params_.force_feedback ? observer_.estimate() : Eigen::Vector3d::Zero();
  Eigen::Vector3d i_acc = Eigen::Vector3d::Zero();
  // The free-flight integral (scheduled ki) freezes while the admittance is on:
  // in contact p_r - p is the press, not a model error.
  const bool freeze = params_.free_flight_integral && !params_.pd.ki.any() && state_.admittance_enabled;
  if (pd_.ki.any()) {
    const Eigen::Vector3d e = ref.position - tel.pose.position;
    if (e.allFinite() && !freeze) integral_ += e / params_.rates.control_hz;
    // Anti-windup: clamp the state so Ki * integral stays within the limit.
    for (int i = 0; i < 3; ++i) {
      if (pd_.ki(i) > 0.0) {
        const double lim = pd_.integral_limit_mps2 / pd_.ki(i);
        integral_(i) = std::clamp(integral_(i), -lim, lim);
      } else {
        integral_(i) = 0.0;
      }
    }
    i_acc = pd_.ki.cwiseProduct(integral_);
  }
  if (state_.admittance_enabled) {
    const double tn = tip_body_.norm();
    const double push =
        tn > 0.0 ? -observer_.estimate().dot(attitude_ * (tip_body_ / tn)) : 0.0;
    i_acc += pivot_.update(attitude_, tel.twist.angular_body, last_thrust_cmd_, tip_body_, push,
                           tel.pose.position);
  } else {
    pivot_.reset();
  }
  if (identifier_.active() && !state_.admittance_enabled) {
    const auto exc = identifier_.excitation(tel.t_s);
    i_acc.x() += exc[0];
    i_acc.y() += exc[1];
  }
  Setpoint sp = pdSetpoint(pd_, ref, tel, ff, mass_kg_, i_acc);
  if (params_.hover_thrust_estimation) {
    const double s = thrust_scale_.value();
    if (s > 0.0) sp.thrust_acceleration_world /= s;
  }
  last_thrust_cmd_ = sp.thrust_acceleration_world;
  if (identifier_.active()) {
    const Eigen::Vector3d& c = sp.thrust_acceleration_world;
    const Eigen::Matrix3d R = tel.pose.orientation.normalized().toRotationMatrix();
    if (c.z() > 0.0 && R(2, 2) > 0.1) {
      identifier_.record(tel.t_s, c.x() / c.z(), c.y() / c.z(), R(0, 2) / R(2, 2),
                         R(1, 2) / R(2, 2));
    }
    if (identifier_.step()) finishIdentification(tel.t_s);
  }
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
