<?xml version="1.0"?>
<!-- The envelope aerondt promises (issue 12). Given as the VARY file of
     `aerondt campaign MISSION.xml` (options vary, runs, out; README.md,
     section Robustness), every run draws each quantity below from its own
     generator (run k: seed S+k), so the same seed gives the same vehicle,
     world and map errors.

     VARY format. Root <Vary name="...">; its children, in the order drawn:
       <Draw name="COLUMN" on="WHAT" param="P [P2 ...]" dist="..." [mode="..."] .../>
           name   column of campaign.csv and panel of summary.png
           on     vehicle     a parameter of the vehicle file (sim/vehicles/elios3.xml):
                              what the simulated vehicle really is
                  platform    an attribute of <Platform component="sim"> (e.g.
                              added_mass_kg: mass unknown to both the flight
                              controller and the controller)
                  world       gust_std_mps, gust_time_constant_s, turbulence_force_n,
                              turbulence_decay_length_m, wind_x_mps, wind_y_mps,
                              wind_z_mps, and the surfaces under the mission's
                              targets: surface_stiffness_npm, surface_damping_nspm,
                              surface_friction, ferromagnetic (flag),
                              surface_normal_offset_m, surface_lateral_offset_m,
                              surface_tilt_deg (moved along the target's normal,
                              sideways in a random direction, tilted about a random
                              tangent axis through the target point)
                  target      normal_offset_m, lateral_offset_m (random direction),
                              normal_error_deg (about a random tangent axis): every
                              listed target is wrong by that much (the map is wrong)
                  controller  an attribute of <Controller> (what the controller believes)
           param  one or more names; all get the same drawn value
           dist   uniform min= max=  |  normal mean= std= [min= max=] (clamped)
                  |  flag probability= (1 with that probability, else 0)
           mode   set (default: the value is the parameter), scale (multiplies the
                  nominal), add (added to the nominal)
         Random directions (lateral offsets, tilts) add a column NAME_azimuth_deg.
       <Set on="WHAT" param="P" value="V"/>   the same value in every run (drawn nothing)
     Nominal values: sim/vehicles/elios3.xml, the mission's world, its <Controller>.
     What the campaign writes per run: DIR/runs/NNN/{mission,world,vehicle}.xml,
     flown again alone by `aerondt run` on that mission with that folder as its
     output and seed S+k (the command is in DIR/runs/NNN/draw.json). -->
<Vary name="robustness">
  <!-- Vehicle: what the real airframe is. -->
  <!-- +-15 % of the nominal 2.3 kg, unknown to the flight controller and the controller -->
  <Draw name="added_mass_kg" on="platform" param="added_mass_kg" dist="uniform" min="-0.345" max="0.345"/>
  <!-- the rotors' true c_f; the inner loop identifies it (its own 2 % error), the controller is told the nominal (Set below) -->
  <Draw name="thrust_coefficient_scale" on="vehicle" param="thrust_coefficient" mode="scale" dist="uniform" min="0.9" max="1.1"/>
  <Draw name="attitude_bandwidth_radps" on="vehicle" param="fc_attitude_bandwidth_radps" dist="uniform" min="9" max="25"/>
  <Draw name="attitude_damping" on="vehicle" param="fc_attitude_damping" dist="uniform" min="0.6" max="1.0"/>
  <Draw name="added_latency_s" on="vehicle" param="fc_latency_s" mode="add" dist="uniform" min="0" max="0.06"/>
  <Draw name="motor_tau_scale" on="vehicle" param="motor_tau_up_s motor_tau_down_s" mode="scale" dist="uniform" min="0.7" max="1.5"/>
  <Draw name="odom_noise_scale" on="vehicle" param="odom_position_noise_m odom_velocity_noise_mps odom_attitude_noise_rad" mode="scale" dist="uniform" min="0.5" max="3"/>
  <Draw name="odom_drift_scale" on="vehicle" param="odom_drift_mps_sqrt_s odom_yaw_drift_rad_sqrt_s" mode="scale" dist="uniform" min="0.5" max="3"/>
  <!-- the compliant probe mount; the steps keep assuming the nominal 250 N/m (MoveForward mount_stiffness_npm) -->
  <Draw name="mount_stiffness_scale" on="vehicle" param="probe_stiffness_npm" mode="scale" dist="uniform" min="0.5" max="2"/>
  <Draw name="magnet_scale" on="vehicle" param="magnet_attract_n magnet_release_straight_n magnet_release_twisted_n" mode="scale" dist="uniform" min="0.5" max="1.5"/>

  <!-- World. -->
  <Draw name="gust_scale" on="world" param="gust_std_mps" mode="scale" dist="uniform" min="0.5" max="2.5"/>
  <Draw name="turbulence_scale" on="world" param="turbulence_force_n" mode="scale" dist="uniform" min="0.5" max="2.5"/>
  <Draw name="surface_stiffness_scale" on="world" param="surface_stiffness_npm" mode="scale" dist="uniform" min="0.5" max="2"/>
  <!-- 20 % of the draws inspect a surface that is not ferromagnetic (no magnetic hold) -->
  <Draw name="ferromagnetic" on="world" param="ferromagnetic" dist="flag" probability="0.8"/>
  <Draw name="surface_tilt_deg" on="world" param="surface_tilt_deg" dist="uniform" min="0" max="20"/>

  <!-- The map: where the mission believes the targets are. -->
  <Draw name="target_normal_error_m" on="target" param="normal_offset_m" dist="uniform" min="-0.15" max="0.15"/>
  <Draw name="target_lateral_error_m" on="target" param="lateral_offset_m" dist="uniform" min="0" max="0.05"/>
  <Draw name="target_normal_error_deg" on="target" param="normal_error_deg" dist="uniform" min="0" max="10"/>

  <!-- The controller believes the datasheet: nominal c_f and inner-loop response. -->
  <Set on="controller" param="thrust_coefficient" value="8.5e-6"/>
  <Set on="controller" param="inner_loop_bandwidth" value="14"/>
  <Set on="controller" param="inner_loop_damping" value="0.8"/>
</Vary>
