<?xml version="1.0"?>
<!-- Elios-3-class vehicle with the UT payload: every physical parameter of the
     simulated vehicle, its inner-loop flight controller, sensors and payload.
     These are also the built-in defaults (sim/include/aerondt/sim/vehicle_params.hpp).
     A world can reference this file and override any <param> by name. -->
<vehicle name="elios3">
  <!-- Rigid body. -->
  <param name="mass_kg" value="2.3" unit="kg" help="total mass with UT payload and cage (Elios 3 class)"/>
  <param name="inertia_xx_kgm2" value="0.025" unit="kg m^2" help="roll inertia"/>
  <param name="inertia_yy_kgm2" value="0.025" unit="kg m^2" help="pitch inertia"/>
  <param name="inertia_zz_kgm2" value="0.040" unit="kg m^2" help="yaw inertia"/>
  <param name="drag_linear_nspm" value="0.25" unit="N s/m" help="N per m/s of air-relative speed"/>
  <param name="drag_quadratic_ns2pm2" value="0.08" unit="N s^2/m^2" help="N per (m/s)^2"/>
  <param name="drag_angular_nmspr" value="0.004" unit="N m s/rad" help="N m per rad/s"/>
  <!-- Rotors (X configuration, rotor 0 front-left, CCW seen from above = +). -->
  <param name="arm_length_m" value="0.13" unit="m" help="rotor distance from the CoM (X layout, 45 deg)"/>
  <param name="thrust_coefficient" value="8.5e-6" unit="" help="c_f, N/(rad/s)^2"/>
  <param name="moment_constant_m" value="0.016" unit="m" help="yaw moment = moment_constant * thrust"/>
  <param name="rotor_speed_min_radps" value="100.0" unit="rad/s" help="idle speed (motors never stop in flight)"/>
  <param name="rotor_speed_max_radps" value="1400.0" unit="rad/s" help="saturation speed"/>
  <param name="motor_tau_up_s" value="0.0125" unit="s" help="first-order motor lag, spinning up (RotorS: 1/80 s)"/>
  <param name="motor_tau_down_s" value="0.025" unit="s" help="first-order motor lag, spinning down (RotorS: 1/40 s)"/>
  <!-- Inner loop (the commercial flight controller). -->
  <param name="fc_latency_s" value="0.02" unit="s" help="setpoint transport + processing delay"/>
  <param name="fc_max_tilt_deg" value="35.0" unit="deg" help="tilt limit of the inner loop"/>
  <param name="fc_attitude_bandwidth_radps" value="14.0" unit="rad/s" help="natural frequency of the attitude loop (roll/pitch)"/>
  <param name="fc_attitude_damping" value="0.8" unit="" help="damping ratio of the attitude loop"/>
  <param name="fc_attitude_integral_rate" value="1.0" unit="1/s" help="integral action of the attitude loop (rejects steady contact moments)"/>
  <param name="fc_yaw_bandwidth_radps" value="5.0" unit="rad/s" help="natural frequency of the yaw loop"/>
  <param name="fc_max_yaw_rate_radps" value="2.0" unit="rad/s" help="yaw rate command limit"/>
  <param name="fc_thrust_model_error" value="0.02" unit="" help="FC's c_f estimate = (1 + e) * true c_f"/>
  <!-- Cage and probe. -->
  <param name="cage_radius_m" value="0.20" unit="m" help="protective cage sphere, centred on the CoM"/>
  <param name="cage_stiffness_npm" value="8000.0" unit="N/m" help="in series with the surface stiffness"/>
  <param name="cage_damping_nspm" value="40.0" unit="N s/m" help="cage contact damping"/>
  <param name="probe_tip_x_m" value="0.27" unit="m" help="uncompressed tip, body frame"/>
  <param name="probe_tip_y_m" value="0.0" unit="m" help="uncompressed tip, body frame"/>
  <param name="probe_tip_z_m" value="0.0" unit="m" help="uncompressed tip, body frame"/>
  <param name="probe_stiffness_npm" value="250.0" unit="N/m" help="compliant mount spring"/>
  <param name="probe_damping_nspm" value="6.0" unit="N s/m" help="compliant mount damper"/>
  <param name="probe_stroke_m" value="0.03" unit="m" help="travel before the hard stop"/>
  <param name="probe_stop_stiffness_npm" value="8000.0" unit="N/m" help="stiffness once the stroke is used up"/>
  <param name="probe_stop_damping_nspm" value="60.0" unit="N s/m" help="damping while on a stop"/>
  <param name="probe_tangential_stiffness_npm" value="2000.0" unit="N/m" help="stick phase of friction"/>
  <param name="probe_self_align_deg" value="10.0" unit="deg" help="gimbal range that aligns the probe face"/>
  <!-- Magnetic hood. -->
  <param name="magnet_range_m" value="0.004" unit="m" help="attraction starts at this gap"/>
  <param name="magnet_attract_n" value="6.0" unit="N" help="pull at zero gap (clamp while attached)"/>
  <param name="magnet_release_straight_n" value="11.0" unit="N" help="normal pull that detaches, no twist"/>
  <param name="magnet_release_twisted_n" value="4.0" unit="N" help="same with magnet_twist_full_deg of twist"/>
  <param name="magnet_twist_full_deg" value="60.0" unit="deg" help="twist at which the release force has fallen to magnet_release_twisted_n"/>
  <param name="magnet_lateral_factor" value="0.5" unit="" help="share of tangential load that peels"/>
  <param name="magnet_pry_stiffness_nmprad" value="1.3" unit="N m/rad" help="the yaw-rigid hood face against the wall: prying moment per rad of twist"/>
  <param name="magnet_pry_damping_nmsprad" value="0.02" unit="N m s/rad" help="damping of that prying"/>
  <param name="magnet_release_moment_nm" value="0.22" unit="N m" help="prying moment that detaches with no pull (about the hood's edge: release pull x hood radius)"/>
  <!-- Couplant. -->
  <param name="couplant_capacity_ml" value="10.0" unit="ml" help="reservoir"/>
  <param name="couplant_reference_ml" value="0.05" unit="ml" help="film that gives 63 % of full coupling"/>
  <param name="couplant_dry_coupling" value="0.08" unit="" help="coupling with no couplant at all"/>
  <param name="couplant_squeeze_force_n" value="5.0" unit="N" help="push above this squeezes the film out"/>
  <param name="couplant_squeeze_rate" value="0.35" unit="" help="1/(N s) above the threshold"/>
  <param name="couplant_loss_rate" value="0.01" unit="" help="1/s, slow spreading"/>
  <param name="couplant_detach_keep" value="0.3" unit="" help="fraction kept on the probe when lifted"/>
  <!-- Ultrasonic transducer. -->
  <param name="ut_rate_hz" value="20.0" unit="Hz" help="A-scans per second"/>
  <param name="ut_sample_rate_hz" value="100e6" unit="Hz" help="digitizer rate"/>
  <param name="ut_samples" value="4096" unit="" help="samples per A-scan"/>
  <param name="ut_frequency_hz" value="5e6" unit="Hz" help="transducer centre frequency"/>
  <param name="ut_pulse_cycles" value="1.5" unit="" help="gaussian envelope width in periods"/>
  <param name="ut_delay_line_s" value="2.0e-6" unit="s" help="round trip in the probe's delay line"/>
  <param name="ut_echo_amplitude" value="1.0" unit="" help="first back-wall echo, perfect coupling"/>
  <param name="ut_interface_amplitude" value="0.9" unit="" help="delay-line/air echo (poor coupling)"/>
  <param name="ut_roundtrip_loss" value="0.88" unit="" help="amplitude kept per extra round trip"/>
  <param name="ut_noise_std" value="0.012" unit="" help="electronic noise (amplitude units)"/>
  <param name="ut_min_force_n" value="0.3" unit="N" help="below: no acoustic contact"/>
  <param name="ut_full_force_n" value="2.0" unit="N" help="above: full pressure coupling"/>
  <param name="ut_misalign_scale_deg" value="3.0" unit="deg" help="misalignment beyond self-align, e-fold^2"/>
  <!-- SLAM odometry. -->
  <param name="odom_rate_hz" value="100.0" unit="Hz" help="SLAM odometry rate"/>
  <param name="odom_latency_s" value="0.015" unit="s" help="SLAM odometry age when delivered"/>
  <param name="odom_position_noise_m" value="0.003" unit="m" help="white noise per sample"/>
  <param name="odom_velocity_noise_mps" value="0.01" unit="m/s" help="white noise per sample"/>
  <param name="odom_attitude_noise_rad" value="0.003" unit="rad" help="white noise per axis per sample"/>
  <param name="odom_drift_mps_sqrt_s" value="0.0008" unit="m/sqrt(s)" help="position random walk"/>
  <param name="odom_yaw_drift_rad_sqrt_s" value="0.0003" unit="rad/sqrt(s)" help="yaw random walk"/>
  <!-- IMU (ADIS16448-like, as RotorS). -->
  <param name="imu_rate_hz" value="200.0" unit="Hz" help="IMU rate"/>
  <param name="imu_accel_noise_density" value="0.004" unit="" help="m/s^2/sqrt(Hz)"/>
  <param name="imu_accel_bias_random_walk" value="0.006" unit="" help="m/s^3/sqrt(Hz)"/>
  <param name="imu_accel_bias_corr_time_s" value="300.0" unit="s" help=""/>
  <param name="imu_accel_turn_on_bias_std" value="0.196" unit="" help="m/s^2"/>
  <param name="imu_gyro_noise_density" value="0.0003394" unit="" help="rad/s/sqrt(Hz)"/>
  <!-- Rotor speed measurement. -->
  <param name="rotor_speed_noise_radps" value="2.0" unit="rad/s" help="measured rotor speed noise"/>
  <param name="rotor_speed_rate_hz" value="200.0" unit="Hz" help="rate of the measured rotor speeds (at most the IMU's; 0: none reported)"/>
  <!-- Battery (simple linear drain with thrust). -->
  <param name="battery_hover_minutes" value="9.0" unit="" help="endurance at hover thrust"/>
  <param name="battery_swap_s" value="60.0" unit="s" help="landed and disarmed this long: the battery is swapped for a full one"/>
  <!-- Range sensor along the probe (multi-zone time of flight, VL53L5CX in 4x4 mode). -->
  <param name="range_zones_per_side" value="4" unit="" help="range sensor zones per side (4: 16 zones, VL53L5CX 4x4 mode); 0 = none"/>
  <param name="range_fov_deg" value="45.0" unit="deg" help="range sensor field of view (square)"/>
  <param name="range_rate_hz" value="30.0" unit="Hz" help="range sensor frame rate"/>
  <param name="range_min_m" value="0.02" unit="m" help="range sensor minimum distance"/>
  <param name="range_max_m" value="4.0" unit="m" help="range sensor maximum distance"/>
  <param name="range_noise_m" value="0.003" unit="m" help="range noise sigma, constant part"/>
  <param name="range_noise_fraction" value="0.01" unit="" help="range noise sigma per m of range"/>
  <param name="range_x_m" value="0.10" unit="m" help="range sensor position, body x (looks along body x)"/>
  <param name="range_z_m" value="0.06" unit="m" help="range sensor position, body z"/>
</vehicle>
