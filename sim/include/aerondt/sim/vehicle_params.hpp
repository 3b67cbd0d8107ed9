// Every physical parameter of the simulated vehicle, its flight controller,
// sensors and payload, with Elios-3-class defaults. A vehicle XML file
// (sim/vehicles/elios3.xml) or a world's <vehicle> element sets them by name;
// the table in vehicle_params.cpp is the single list of names, units and help.
#pragma once

#include <string>
#include <vector>

namespace aerondt::sim {

struct VehicleParams {
  std::string name = "elios3";
  // Rigid body.
  double mass_kg = 2.3;
  double inertia_xx_kgm2 = 0.025;
  double inertia_yy_kgm2 = 0.025;
  double inertia_zz_kgm2 = 0.040;
  double drag_linear_nspm = 0.25;       ///< N per m/s of air-relative speed
  double drag_quadratic_ns2pm2 = 0.08;  ///< N per (m/s)^2
  double drag_angular_nmspr = 0.004;    ///< N m per rad/s
  // Rotors (X configuration, rotor 0 front-left, CCW seen from above = +).
  double arm_length_m = 0.13;
  double thrust_coefficient = 8.5e-6;   ///< c_f, N/(rad/s)^2
  double moment_constant_m = 0.016;     ///< yaw moment = moment_constant * thrust
  double rotor_speed_min_radps = 100.0;
  double rotor_speed_max_radps = 1400.0;
  double motor_tau_up_s = 1.0 / 80.0;
  double motor_tau_down_s = 1.0 / 40.0;
  // Inner loop (the commercial flight controller).
  double fc_latency_s = 0.02;           ///< setpoint transport + processing delay
  double fc_max_tilt_deg = 35.0;
  double fc_attitude_bandwidth_radps = 14.0;
  double fc_attitude_damping = 0.8;
  double fc_attitude_integral_rate = 1.0;  ///< 1/s: integral gain = rate * bandwidth^2
  double fc_yaw_bandwidth_radps = 5.0;
  double fc_max_yaw_rate_radps = 2.0;
  double fc_thrust_model_error = 0.02;  ///< FC's c_f estimate = (1 + e) * true c_f
  // Cage and probe.
  double cage_radius_m = 0.20;
  double cage_stiffness_npm = 8000.0;   ///< in series with the surface stiffness
  double cage_damping_nspm = 40.0;
  double probe_tip_x_m = 0.27;          ///< uncompressed tip, body frame
  double probe_tip_y_m = 0.0;
  double probe_tip_z_m = 0.0;
  double probe_stiffness_npm = 250.0;   ///< compliant mount spring
  double probe_damping_nspm = 6.0;
  double probe_stroke_m = 0.03;         ///< travel before the hard stop
  double probe_stop_stiffness_npm = 8000.0;  ///< rear hard stop and forward stop (pull)
  double probe_stop_damping_nspm = 60.0;
  double probe_tangential_stiffness_npm = 2000.0;  ///< stick phase of friction
  double probe_self_align_deg = 10.0;   ///< gimbal range that aligns the probe face
  // Magnetic hood.
  double magnet_range_m = 0.004;        ///< attraction starts at this gap
  double magnet_attract_n = 6.0;        ///< pull at zero gap (clamp while attached)
  double magnet_release_straight_n = 11.0;  ///< normal pull that detaches, no twist
  double magnet_release_twisted_n = 4.0;    ///< same with magnet_twist_full_deg of twist
  double magnet_twist_full_deg = 60.0;
  double magnet_lateral_factor = 0.5;   ///< share of tangential load that peels
  double magnet_pry_stiffness_nmprad = 1.3;  ///< hood face against the wall, per rad of twist
  double magnet_pry_damping_nmsprad = 0.02;
  double magnet_release_moment_nm = 0.22;    ///< prying moment that detaches, no pull
  // Couplant.
  double couplant_capacity_ml = 10.0;
  double couplant_reference_ml = 0.05;  ///< film that gives 63 % of full coupling
  double couplant_dry_coupling = 0.08;  ///< coupling with no couplant at all
  double couplant_squeeze_force_n = 5.0;   ///< push above this squeezes the film out
  double couplant_squeeze_rate = 0.35;     ///< 1/(N s) above the threshold
  double couplant_loss_rate = 0.01;        ///< 1/s, slow spreading
  double couplant_detach_keep = 0.3;       ///< fraction kept on the probe when lifted
  // Ultrasonic transducer.
  double ut_rate_hz = 20.0;
  double ut_sample_rate_hz = 100e6;
  double ut_samples = 4096;
  double ut_frequency_hz = 5e6;
  double ut_pulse_cycles = 1.5;         ///< gaussian envelope width in periods
  double ut_delay_line_s = 2.0e-6;      ///< round trip in the probe's delay line
  double ut_echo_amplitude = 1.0;       ///< first back-wall echo, perfect coupling
  double ut_interface_amplitude = 0.9;  ///< delay-line/air echo (poor coupling)
  double ut_roundtrip_loss = 0.88;      ///< amplitude kept per extra round trip
  double ut_noise_std = 0.012;
  double ut_min_force_n = 0.3;          ///< below: no acoustic contact
  double ut_full_force_n = 2.0;         ///< above: full pressure coupling
  double ut_misalign_scale_deg = 3.0;   ///< misalignment beyond self-align, e-fold^2
  // SLAM odometry.
  double odom_rate_hz = 100.0;
  double odom_latency_s = 0.015;
  double odom_position_noise_m = 0.003;
  double odom_velocity_noise_mps = 0.01;
  double odom_attitude_noise_rad = 0.003;
  double odom_drift_mps_sqrt_s = 0.0008;   ///< position random walk
  double odom_yaw_drift_rad_sqrt_s = 0.0003;
  // IMU (ADIS16448-like, as RotorS).
  double imu_rate_hz = 200.0;
  double imu_accel_noise_density = 0.004;      ///< m/s^2/sqrt(Hz)
  double imu_accel_bias_random_walk = 0.006;   ///< m/s^3/sqrt(Hz)
  double imu_accel_bias_corr_time_s = 300.0;
  double imu_accel_turn_on_bias_std = 0.196;   ///< m/s^2
  double imu_gyro_noise_density = 0.0003394;   ///< rad/s/sqrt(Hz)
  // Rotor speed measurement.
  double rotor_speed_noise_radps = 2.0;
  /// Rate the measured rotor speeds reach the link: the IMU's (200 Hz) up
  /// to it; lower (ESC telemetry at 10 Hz) holds each sample; 0: none (an
  /// autopilot without ESC telemetry reports no rotor speeds).
  double rotor_speed_rate_hz = 200.0;
  // Battery (simple linear drain with thrust).
  double battery_hover_minutes = 9.0;
  /// Landed with the motors off this long, the battery is swapped for a
  /// full one (an operator's swap between sorties).
  double battery_swap_s = 60.0;
  // Range sensor along the probe (multi-zone time of flight, ST VL53L5CX in
  // its 4x4 mode): zones_per_side^2 zones over fov_deg, radial distance per
  // zone with noise sigma = noise_m + noise_fraction * range.
  double range_zones_per_side = 4.0;    ///< 0: no range sensor
  double range_fov_deg = 45.0;
  double range_rate_hz = 30.0;
  double range_min_m = 0.02;
  double range_max_m = 4.0;
  double range_noise_m = 0.003;
  double range_noise_fraction = 0.01;
  double range_x_m = 0.10;              ///< sensor position, body frame
  double range_z_m = 0.06;
};

/// Name, unit and help of one scalar parameter, plus its member.
struct VehicleParamInfo {
  const char* name;
  const char* unit;
  const char* help;
  double VehicleParams::*member;
};

/// The table of all scalar parameters (the vehicle file's vocabulary).
[[nodiscard]] const std::vector<VehicleParamInfo>& vehicleParamTable();
/// Sets one parameter by name; false if the name is unknown.
bool setVehicleParam(VehicleParams& p, const std::string& name, double value);
/// Finds a parameter's info, or null.
[[nodiscard]] const VehicleParamInfo* findVehicleParam(const std::string& name);

/// Reads <vehicle name="..."><param name="..." value="..."/>...</vehicle> over
/// `into`. Throws ConfigError with file and line on any unknown name or bad value.
void loadVehicleFile(const std::string& path, VehicleParams& into);
/// Checks physical consistency (positive masses, min < max speed, ...);
/// throws ConfigError naming `source` and the parameter.
void validateVehicleParams(const VehicleParams& p, const std::string& source);

}  // namespace aerondt::sim
