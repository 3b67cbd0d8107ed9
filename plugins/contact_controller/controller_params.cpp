#include "controller_params.hpp"

#include "aerondt/core/param_bindings.hpp"

namespace aerondt::contact_controller {

namespace {

using C = ControllerParams;

/// Each parameter once: declaration (Table I defaults) and the field it sets.
ParamBindings<C> bindings(Mode mode) {
  ParamBindings<C> b;
  if (mode == Mode::Admittance) {
    b.vec3("admittance_mass", [](C& c) -> auto& { return c.admittance.mass_kg; },
           Eigen::Vector3d::Constant(0.5), "kg", "virtual mass M (diagonal x, y, z), Eq. (4)",
           1e-3, 100.0)
        .vec3("admittance_damping", [](C& c) -> auto& { return c.admittance.damping_nspm; },
              Eigen::Vector3d::Constant(7.5), "N*s/m", "virtual damping D (diagonal), Eq. (4)",
              1e-3, 1e4)
        .vec3("admittance_stiffness", [](C& c) -> auto& { return c.admittance.stiffness_npm; },
              Eigen::Vector3d(30, 30, 100), "N/m",
              "virtual stiffness K (diagonal), Eq. (4); Move Forward places "
              "its goal F/K behind the surface",
              1e-3, 1e5)
        .real("admittance_max_offset", [](C& c) -> auto& { return c.admittance.max_offset_m; },
              0.5, "m", "bound on |p_r - p_d| per axis (safety)", 0.0, 5.0)
        .flag("force_feedback", &C::force_feedback, true,
              "subtract f_hat/m in the PD law (Eq. 5)")
        .flag("bias_feedforward", &C::bias_feedforward, false,
              "not in the paper (off = Eq. 5 exactly): the PD keeps subtracting the force "
              "bias taken in Prepare Contact (a thrust-model error or a steady wind the "
              "feedback compensated before), so taking the bias does not drop the vehicle; "
              "the admittance and the steps still see the estimate with the bias removed")
        .flag("vertical_bias_feedforward", &C::vertical_bias_feedforward, true,
              "not in the paper (false = Eq. 5): the PD keeps subtracting the vertical part of "
              "the Prepare Contact bias (the thrust-model error: a mass or c_f the controller "
              "does not know, which the force feedback compensated until the bias took it out "
              "and the free-flight integral is frozen in contact), so taking the bias neither "
              "drops nor lifts the vehicle at the wall; a 15 % lighter vehicle otherwise climbs, "
              "pitches back on the held hood and never presses (robustness campaign, 200 runs: "
              "68 -> 71 measured, 11 -> 7 unsafe; nominal unchanged)")
        .flag("admittance_accel_feedforward", &C::admittance_accel_feedforward, false,
              "feed the admittance filter's acceleration into a_r; off by "
              "default: with a 0.5 kg virtual mass and a 1/L = 0.13 s force "
              "estimate it destabilizes contact on a compliant probe")
        .flag("admittance_rate_feedforward", &C::admittance_rate_feedforward, true,
              "feed the admittance filter's velocity into v_r")
        .real("pivot_compensation", [](C& c) -> auto& { return c.pivot.gain; }, 1.0, "",
              "gain of the pivot compensation (not in the paper; 0 = Eq. 5 exactly): pressed and "
              "held at the probe tip, the vehicle's pitch and height are one rotation about the "
              "tip (7.7x the free-flight pitch inertia); the collective lifts the body along the "
              "arc the inner loop's attitude law intends, so pressing and turbulence do not rock "
              "it",
              0.0, 2.0)
        .real("inner_loop_bandwidth", [](C& c) -> auto& { return c.pivot.bandwidth_radps; }, 0.0,
              "rad/s",
              "natural frequency of the inner loop's roll/pitch response "
              "(pivot compensation); 0 = the vehicle's value",
              0.0, 200.0)
        .real("inner_loop_damping", [](C& c) -> auto& { return c.pivot.damping; }, 0.0, "",
              "damping ratio of that response; 0 = the vehicle's value", 0.0, 5.0)
        .real("pivot_highpass", [](C& c) -> auto& { return c.pivot.highpass_hz; }, 0.2, "Hz",
              "the pivot compensation passes changes above this (a steady "
              "attitude error in contact holds a steady moment)",
              0.0, 10.0)
        .real("pivot_engage_force", [](C& c) -> auto& { return c.pivot.engage_force_n; }, 0.5,
              "N",
              "estimated push along the probe where the pivot compensation "
              "starts; full 1 N above (free flight: off)",
              0.0, 20.0)
        .real("pivot_max_accel", [](C& c) -> auto& { return c.pivot.max_accel_mps2; }, 0.0,
              "m/s^2", "bound on the pivot compensation's vertical acceleration (0 = none): an "
              "inner loop later than the law assumes (+30-60 ms) gets the lift a half-period "
              "late and the unbounded term kicks the pinned vehicle off the wall at touch-down "
              "(robustness campaign at 0.5: 10 -> 29 of 200 measured, 45 -> 31 unsafe; nominal "
              "estimated force std 0.155 -> 0.166 N, true unchanged; off by default while the "
              "plant survey's small pipes still see a cage contact with it)",
              0.0, 50.0)
        .real("pivot_release_slip", [](C& c) -> auto& { return c.pivot.release_slip_m; }, 0.015,
              "m",
              "the pivot compensation lets go for the rest of a press once "
              "the probe tip has slid this far across the probe axis",
              0.001, 0.5)
        .real("admittance_release_tau", &C::admittance_release_tau_s, 1.0, "s",
              "after disabling, the offset p_r - p_d decays with this time "
              "constant (0: drops at once)",
              0.0, 30.0)
        .vec3("contact_observer_gain", [](C& c) -> auto& { return c.contact_observer_gain; },
              Eigen::Vector3d::Constant(25.0), "1/s",
              "not in the paper (0: observer_gain throughout): the force observer's L from the "
              "first press (push along the probe above pivot_engage_force) until the admittance "
              "is off or the robust mode on. The probe mount and the vehicle ring at 7-15 rad/s; "
              "the force feedback through 1/L = 0.13 s of lag pumps that mode, through 0.04 s "
              "much less (8 x 200 envelope runs: 700 fully measured instead of 610, unsafe 1 "
              "instead of 3). Free flight keeps L: a fast estimate fed back on a slow inner "
              "loop rang it up. The controller feeds it back; the steps and the supervisor "
              "read the paper's observer",
              0.0, 1e3)
        .real("contact_lowpass_cutoff", &C::contact_lowpass_cutoff_radps, 60.0, "rad/s",
              "not in the paper (0: lowpass_cutoff throughout): the observer's low-pass while "
              "contact_observer_gain is on",
              0.0, 1e4);
  }
  b.vec3("observer_gain", [](C& c) -> auto& { return c.observer.gain; },
         Eigen::Vector3d::Constant(7.5), "1/s",
         "force observer gain L (diagonal), Eq. (2); time constant 1/L", 1e-3, 1e3)
      .real("lowpass_cutoff", [](C& c) -> auto& { return c.observer.cutoff_radps; }, 31.42,
            "rad/s", "cutoff of the first-order low-pass after the observer", 1e-2, 1e4)
      .real("force_saturation", [](C& c) -> auto& { return c.observer.saturation_n; }, 20.0, "N",
            "force estimates above this norm are implausible and clamped", 1e-3, 1e4)
      .real("min_rotor_speed_rate", &C::min_rotor_speed_rate_hz, 50.0, "Hz",
            "measured rotor speeds slower than this (or none: a link without ESC telemetry, "
            "VehicleInfo::rotor_speed_rate_hz) and the force observer works from the IMU and "
            "the commanded collective thrust instead (issue 17, item 6)", 0.0, 1e4)
      .real("thrust_lag", [](C& c) -> auto& { return c.observer.thrust_lag_s; }, 0.04, "s",
            "that observer: the commanded thrust through a first-order lag of this time "
            "constant (the inner loop's latency and the motors)", 1e-3, 1.0)
      .real("thrust_coefficient", &C::thrust_coefficient, 0.0, "N*s^2/rad^2",
            "c_f of the quadratic rotor model; 0 = the vehicle's value", 0.0, 1.0)
      .real("mass_kg", &C::mass_kg, 0.0, "kg", "vehicle mass; 0 = the vehicle's value", 0.0,
            1000.0)
      .vec3("kp", [](C& c) -> auto& { return c.pd.kp; }, Eigen::Vector3d(14, 14, 20), "1/s^2",
            "PD position gain Kp (diagonal), Eq. (5)", 0.0, 1e4)
      .vec3("kv", [](C& c) -> auto& { return c.pd.kv; }, Eigen::Vector3d(4, 4, 8), "1/s",
            "PD velocity gain Kv (diagonal), Eq. (5)", 0.0, 1e3)
      .vec3("robust_kp", [](C& c) -> auto& { return c.robust_kp; }, Eigen::Vector3d(6, 6, 12),
            "1/s^2",
            "not in the paper: Kp of the robust gains the runtime flies free flight on "
            "(Approach, Hover, ReturnHome, Land) and the safety supervisor falls back to "
            "when the vehicle oscillates (crossover ~2.5 rad/s: stable with an inner loop down "
            "to 9 rad/s and 60 ms of extra latency, the robustness envelope's corner)",
            0.0, 1e4)
      .vec3("robust_kv", [](C& c) -> auto& { return c.robust_kv; }, Eigen::Vector3d(3, 3, 5.5),
            "1/s", "not in the paper: Kv of the robust gains", 0.0, 1e3)
      .flag("transit_robust_gains", &C::transit_robust_gains, false,
            "not in the paper (off: Table I throughout): fly the robust gains in free flight "
            "(Approach, Hover, ReturnHome, Land) and Table I's at the surface; the runtime then "
            "watches Table I's first free flight (PrepareContact, MoveForward 5 cm off) for the "
            "ringing of a too-slow or late inner loop and keeps the robust gains if it rings "
            "(robustness campaign with pivot_max_accel 0.5: 29 -> 56 of 200 measured; off by "
            "default while the plant survey's small pipes still see a cage contact with it)")
      .vec3("robust_ki", [](C& c) -> auto& { return c.robust_ki; }, Eigen::Vector3d(2, 2, 4),
            "1/s^3",
            "not in the paper: Ki of the robust gains (frozen in contact): with the lower Kp the "
            "force estimate's bias (~0.6 N) would leave a steady offset of bias / (m Kp), 4 cm",
            0.0, 1e3)
      .real("free_flight_lead", &C::free_flight_lead_s, 0.0, "s",
            "not in the paper (0: none): in free flight (the admittance off, the force feedback "
            "not suspended, not while identifying) the PD compares the horizontal state and "
            "reference this far ahead, the vehicle's from its measured tilt (tiltLead): phase "
            "lead for the inner loop's lag; off for a second after the force estimate is "
            "forgotten (robustness campaign at 0.1: re-convergence after the release p50 / p95 "
            "1.33 / 4.26 -> 1.16 / 4.03 s, targets and unsafe runs within chance: off by "
            "default)",
            0.0, 0.5)
      .flag("identify", &C::identify, true,
            "not in the paper: take part in <Identify/> (record, fit the inner loop, schedule "
            "the gains); false: the step is skipped and Table I (kp, kv, ki) flies as configured")
      .real("schedule_min_phase_margin",
            [](C& c) -> auto& { return c.schedule.min_phase_margin_deg; }, 30.0, "deg",
            "not in the paper: after <Identify/>, fly the highest gains from Table I down to the "
            "robust ones (quarter steps) whose phase margin on the identified inner loop is at "
            "least this. Table I keeps only 8-15 deg even on the nominal vehicle (identified "
            "lag ~46 deg at 5 rad/s), so at 30 deg the robust gains fly (robustness campaign, "
            "200 runs: 9 -> 69 measured, 41 -> 23 unsafe, with pivot_max_lag 0); 0 flies Table I",
            -180.0, 90.0)
      .real("schedule_refuse_phase_margin",
            [](C& c) -> auto& { return c.schedule.refuse_phase_margin_deg; }, 12.0, "deg",
            "not in the paper: even the robust gains keep less phase margin than this on the "
            "identified inner loop: contact is refused (the vehicle is outside what the "
            "controller can fly at a surface) and it flies home on the robust gains softened "
            "(robustness campaign, 600 runs: all 3 unsafe runs below 12 deg, 6 of 239 measured "
            "ones; 0 flies contact on any identified loop)",
            -180.0, 90.0)
      .real("identify_min_r2", [](C& c) -> auto& { return c.schedule.min_r2; }, 0.5, "",
            "an identification explaining less of the measured tilt's variance is not trusted "
            "(robust gains, no pivot compensation)",
            0.0, 1.0)
      .real("pivot_max_lag", [](C& c) -> auto& { return c.schedule.pivot_max_lag_deg; }, 0.0,
            "deg",
            "not in the paper: after <Identify/>, the pivot compensation stays on only when the "
            "identified inner loop lags at most this at 5 rad/s, the rocking frequency of a "
            "vehicle pinned at its probe tip (nominal vehicle ~46 deg), with the identified "
            "bandwidth and damping. Default 0: off once identified. Over the robustness "
            "envelope it costs more than it gives (200 runs with the robust gains: 69 measured "
            "and 23 unsafe off, 26 and 35 at 50 deg); on the nominal vehicle it halves the force "
            "noise (estimated std 0.35 -> 0.17 N, true 0.54 -> 0.37 N): fly 50 on a vehicle "
            "known to be nominal",
            0.0, 360.0)
      .real("schedule_feedback_delay",
            [](C& c) -> auto& { return c.schedule.feedback_delay_s; }, 0.0025, "s",
            "age of the position feedback beyond the measured tilt's (both come from the "
            "odometry; half a control period)",
            0.0, 1.0)
      .vec3("ki", [](C& c) -> auto& { return c.pd.ki; }, Eigen::Vector3d::Zero(), "1/s^3",
            "integral gain on p_r - p (not in the paper, 0 = Eq. 5 exactly); "
            "removes the tracking error an imperfect inner loop leaves in "
            "contact, where it sets the contact force",
            0.0, 1e3)
      .real("integral_limit", [](C& c) -> auto& { return c.pd.integral_limit_mps2; }, 1.5,
            "m/s^2", "bound on the integral term per axis (anti-windup)", 0.0, 20.0)
      .real("k_yaw", [](C& c) -> auto& { return c.pd.k_yaw; }, 3.0, "1/s",
            "yaw gain K_psi, Eq. (6)", 0.0, 100.0)
      .real("max_accel", [](C& c) -> auto& { return c.pd.max_accel_mps2; }, 5.0, "m/s^2",
            "limit on |a_cmd - g e3| (commanded acceleration)", 0.1, 50.0)
      .real("min_thrust_accel", [](C& c) -> auto& { return c.pd.min_thrust_accel_mps2; },
            0.3 * kGravity, "m/s^2", "floor on the vertical thrust acceleration", 0.0, 20.0)
      .real("max_tilt", &C::max_tilt_rad, 0.0, "rad",
            "tilt limit of the thrust direction; 0 = the vehicle's value", 0.0, 1.5)
      .real("max_yaw_rate", [](C& c) -> auto& { return c.pd.max_yaw_rate_radps; }, 1.0, "rad/s",
            "limit on the yaw-rate command", 0.01, 10.0)
      .real("max_yaw_lead", &C::max_yaw_lead_rad, 0.1, "rad",
            "yaw-rate anti-windup: the integral of the yaw-rate output (the "
            "heading setpoint a rate-integrating inner loop builds from it) "
            "is kept within this of the measured yaw, so a yaw held by the "
            "hood on a wall does not wind the inner loop up until the rotors "
            "saturate; 0 = off (Eq. 6 exactly)",
            0.0, 3.2)
      .flag("tip_tracking", &C::tip_tracking, true,
            "while the admittance is on (contact), correct the body "
            "reference by what the actual tilt moves the probe tip, so the "
            "tip and not the body centre meets the target (pressing pitches "
            "the vehicle and lowers the tip); false: Eq. (5) on the body")
      .flag("extrapolate_reference", &C::extrapolate_reference, true,
            "PD extrapolates the 50 Hz reference to the 200 Hz tick")
      .real("control_hz", [](C& c) -> auto& { return c.rates.control_hz; }, 200.0, "Hz",
            "PD rate", 1.0, 10000.0)
      .real("estimator_hz", [](C& c) -> auto& { return c.rates.estimator_hz; }, 100.0, "Hz",
            "force observer rate", 1.0, 10000.0)
      .real("reference_hz", [](C& c) -> auto& { return c.rates.reference_hz; }, 50.0, "Hz",
            "trajectory + admittance rate", 1.0, 10000.0);
  return b;
}

}  // namespace

std::vector<ParamDecl> declarations(Mode mode) { return bindings(mode).declarations(); }

ControllerParams fromParamSet(const ParamSet& p, Mode mode) {
  ControllerParams c = bindings(mode).read(p);
  c.mode = mode;
  // Module periods from the rates; the baseline has no force feedback.
  c.observer.dt_s = 1.0 / c.rates.estimator_hz;
  c.admittance.dt_s = 1.0 / c.rates.reference_hz;
  if (mode == Mode::Admittance) {
    c.pivot.dt_s = 1.0 / c.rates.control_hz;
  } else {
    c.force_feedback = false;
  }
  return c;
}

}  // namespace aerondt::contact_controller
