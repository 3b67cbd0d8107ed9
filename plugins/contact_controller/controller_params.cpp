#include "controller_params.hpp"

namespace aerondt::contact_controller {

std::vector<ParamDecl> declarations(Mode mode) {
  std::vector<ParamDecl> d;
  if (mode == Mode::Admittance) {
    d.push_back(ParamDecl::vec3("admittance_mass", Eigen::Vector3d::Constant(0.5), "kg",
                                "virtual mass M (diagonal x, y, z), Eq. (4)", 1e-3, 100.0));
    d.push_back(ParamDecl::vec3("admittance_damping", Eigen::Vector3d::Constant(7.5), "N*s/m",
                                "virtual damping D (diagonal), Eq. (4)", 1e-3, 1e4));
    d.push_back(ParamDecl::vec3("admittance_stiffness", Eigen::Vector3d(30, 30, 100), "N/m",
                                "virtual stiffness K (diagonal), Eq. (4); Move Forward places "
                                "its goal F/K behind the surface",
                                1e-3, 1e5));
    d.push_back(ParamDecl::real("admittance_max_offset", 0.5, "m",
                                "bound on |p_r - p_d| per axis (safety)", 0.0, 5.0));
    d.push_back(ParamDecl::flag("force_feedback", true,
                                "subtract f_hat/m in the PD law (Eq. 5)"));
    d.push_back(ParamDecl::flag("admittance_accel_feedforward", false,
                                "feed the admittance filter's acceleration into a_r; off by "
                                "default: with a 0.5 kg virtual mass and a 1/L = 0.13 s force "
                                "estimate it destabilizes contact on a compliant probe"));
    d.push_back(ParamDecl::flag("admittance_rate_feedforward", true,
                                "feed the admittance filter's velocity into v_r"));
    d.push_back(ParamDecl::real(
        "pivot_compensation", 1.0, "",
        "gain of the pivot compensation (not in the paper; 0 = Eq. 5 exactly): pressed and "
        "held at the probe tip, the vehicle's pitch and height are one rotation about the tip "
        "(7.7x the free-flight pitch inertia); the collective lifts the body along the arc "
        "the inner loop's attitude law intends, so pressing and turbulence do not rock it",
        0.0, 2.0));
    d.push_back(ParamDecl::real("inner_loop_bandwidth", 0.0, "rad/s",
                                "natural frequency of the inner loop's roll/pitch response "
                                "(pivot compensation); 0 = the vehicle's value",
                                0.0, 200.0));
    d.push_back(ParamDecl::real("inner_loop_damping", 0.0, "",
                                "damping ratio of that response; 0 = the vehicle's value", 0.0,
                                5.0));
    d.push_back(ParamDecl::real("pivot_highpass", 0.2, "Hz",
                                "the pivot compensation passes changes above this (a steady "
                                "attitude error in contact holds a steady moment)",
                                0.0, 10.0));
    d.push_back(ParamDecl::real("pivot_engage_force", 0.5, "N",
                                "estimated push along the probe where the pivot compensation "
                                "starts; full 1 N above (free flight: off)",
                                0.0, 20.0));
    d.push_back(ParamDecl::real("pivot_release_slip", 0.015, "m",
                                "the pivot compensation lets go for the rest of a press once "
                                "the probe tip has slid this far across the probe axis",
                                0.001, 0.5));
    d.push_back(ParamDecl::real("admittance_release_tau", 1.0, "s",
                                "after disabling, the offset p_r - p_d decays with this time "
                                "constant (0: drops at once)",
                                0.0, 30.0));
  }
  d.push_back(ParamDecl::vec3("observer_gain", Eigen::Vector3d::Constant(7.5), "1/s",
                              "force observer gain L (diagonal), Eq. (2); time constant 1/L",
                              1e-3, 1e3));
  d.push_back(ParamDecl::real("lowpass_cutoff", 31.42, "rad/s",
                              "cutoff of the first-order low-pass after the observer", 1e-2, 1e4));
  d.push_back(ParamDecl::real("force_saturation", 20.0, "N",
                              "force estimates above this norm are implausible and clamped",
                              1e-3, 1e4));
  d.push_back(ParamDecl::real("thrust_coefficient", 0.0, "N*s^2/rad^2",
                              "c_f of the quadratic rotor model; 0 = the vehicle's value", 0.0,
                              1.0));
  d.push_back(ParamDecl::real("mass_kg", 0.0, "kg", "vehicle mass; 0 = the vehicle's value", 0.0,
                              1000.0));
  d.push_back(ParamDecl::vec3("kp", Eigen::Vector3d(14, 14, 20), "1/s^2",
                              "PD position gain Kp (diagonal), Eq. (5)", 0.0, 1e4));
  d.push_back(ParamDecl::vec3("kv", Eigen::Vector3d(4, 4, 8), "1/s",
                              "PD velocity gain Kv (diagonal), Eq. (5)", 0.0, 1e3));
  d.push_back(ParamDecl::vec3("ki", Eigen::Vector3d::Zero(), "1/s^3",
                              "integral gain on p_r - p (not in the paper, 0 = Eq. 5 exactly); "
                              "removes the tracking error an imperfect inner loop leaves in "
                              "contact, where it sets the contact force",
                              0.0, 1e3));
  d.push_back(ParamDecl::real("integral_limit", 1.5, "m/s^2",
                              "bound on the integral term per axis (anti-windup)", 0.0, 20.0));
  d.push_back(ParamDecl::real("k_yaw", 3.0, "1/s", "yaw gain K_psi, Eq. (6)", 0.0, 100.0));
  d.push_back(ParamDecl::real("max_accel", 5.0, "m/s^2",
                              "limit on |a_cmd - g e3| (commanded acceleration)", 0.1, 50.0));
  d.push_back(ParamDecl::real("min_thrust_accel", 0.3 * kGravity, "m/s^2",
                              "floor on the vertical thrust acceleration", 0.0, 20.0));
  d.push_back(ParamDecl::real("max_tilt", 0.0, "rad",
                              "tilt limit of the thrust direction; 0 = the vehicle's value", 0.0,
                              1.5));
  d.push_back(ParamDecl::real("max_yaw_rate", 1.0, "rad/s", "limit on the yaw-rate command",
                              0.01, 10.0));
  d.push_back(ParamDecl::real("max_yaw_lead", 0.1, "rad",
                              "yaw-rate anti-windup: the integral of the yaw-rate output (the "
                              "heading setpoint a rate-integrating inner loop builds from it) "
                              "is kept within this of the measured yaw, so a yaw held by the "
                              "hood on a wall does not wind the inner loop up until the rotors "
                              "saturate; 0 = off (Eq. 6 exactly)",
                              0.0, 3.2));
  d.push_back(ParamDecl::flag("tip_tracking", true,
                              "while the admittance is on (contact), correct the body "
                              "reference by what the actual tilt moves the probe tip, so the "
                              "tip and not the body centre meets the target (pressing pitches "
                              "the vehicle and lowers the tip); false: Eq. (5) on the body"));
  d.push_back(ParamDecl::flag("extrapolate_reference", true,
                              "PD extrapolates the 50 Hz reference to the 200 Hz tick"));
  d.push_back(ParamDecl::real("control_hz", 200.0, "Hz", "PD rate", 1.0, 10000.0));
  d.push_back(ParamDecl::real("estimator_hz", 100.0, "Hz", "force observer rate", 1.0, 10000.0));
  d.push_back(ParamDecl::real("reference_hz", 50.0, "Hz", "trajectory + admittance rate", 1.0,
                              10000.0));
  return d;
}

ControllerParams fromParamSet(const ParamSet& p, Mode mode) {
  ControllerParams c;
  c.mode = mode;
  c.rates.control_hz = p.real("control_hz");
  c.rates.estimator_hz = p.real("estimator_hz");
  c.rates.reference_hz = p.real("reference_hz");
  c.observer.gain = p.vec3("observer_gain");
  c.observer.cutoff_radps = p.real("lowpass_cutoff");
  c.observer.saturation_n = p.real("force_saturation");
  c.observer.dt_s = 1.0 / c.rates.estimator_hz;
  c.thrust_coefficient = p.real("thrust_coefficient");
  c.mass_kg = p.real("mass_kg");
  c.max_tilt_rad = p.real("max_tilt");
  c.pd.kp = p.vec3("kp");
  c.pd.kv = p.vec3("kv");
  c.pd.k_yaw = p.real("k_yaw");
  c.pd.ki = p.vec3("ki");
  c.pd.integral_limit_mps2 = p.real("integral_limit");
  c.pd.max_accel_mps2 = p.real("max_accel");
  c.pd.min_thrust_accel_mps2 = p.real("min_thrust_accel");
  c.pd.max_yaw_rate_radps = p.real("max_yaw_rate");
  c.extrapolate_reference = p.flag("extrapolate_reference");
  c.tip_tracking = p.flag("tip_tracking");
  c.max_yaw_lead_rad = p.real("max_yaw_lead");
  c.admittance.dt_s = 1.0 / c.rates.reference_hz;
  if (mode == Mode::Admittance) {
    c.admittance.mass_kg = p.vec3("admittance_mass");
    c.admittance.damping_nspm = p.vec3("admittance_damping");
    c.admittance.stiffness_npm = p.vec3("admittance_stiffness");
    c.admittance.max_offset_m = p.real("admittance_max_offset");
    c.force_feedback = p.flag("force_feedback");
    c.admittance_accel_feedforward = p.flag("admittance_accel_feedforward");
    c.admittance_rate_feedforward = p.flag("admittance_rate_feedforward");
    c.admittance_release_tau_s = p.real("admittance_release_tau");
    c.pivot.gain = p.real("pivot_compensation");
    c.pivot.bandwidth_radps = p.real("inner_loop_bandwidth");
    c.pivot.damping = p.real("inner_loop_damping");
    c.pivot.highpass_hz = p.real("pivot_highpass");
    c.pivot.engage_force_n = p.real("pivot_engage_force");
    c.pivot.release_slip_m = p.real("pivot_release_slip");
    c.pivot.dt_s = 1.0 / c.rates.control_hz;
  } else {
    c.force_feedback = false;
  }
  return c;
}

}  // namespace aerondt::contact_controller
