<?xml version="1.0"?>
<!-- Run 42 of a robustness campaign: missions/paper_single_point.xml with the draw of seed 43 (VARY file missions/campaigns/robustness.xml).
       added_mass_kg = -0.32562784798691274
       thrust_coefficient_scale = 0.9596668000666614
       attitude_bandwidth_radps = 9.504269331595983
       attitude_damping = 0.7669320277117878
       added_latency_s = 0.031001097456792664
       motor_tau_scale = 1.2118407457430513
       odom_noise_scale = 0.6967018318669724
       odom_drift_scale = 2.593386799872249
       mount_stiffness_scale = 0.7096272127415886
       magnet_scale = 1.3850118911912683
       gust_scale = 0.8971028672395671
       turbulence_scale = 0.9325327788155435
       surface_stiffness_scale = 1.6910793250736367
       ferromagnetic = 1
       surface_tilt_deg = 9.35050357942962
       surface_tilt_deg_azimuth_deg = 281.44473094237844
       target_normal_error_m = 0.006581275620705346
       target_lateral_error_m = 0.0404056884731209
       target_lateral_error_m_azimuth_deg = 274.10175291102917
       target_normal_error_deg = 4.367826613803186
       target_normal_error_deg_azimuth_deg = 128.07754731079135
     Fly it again alone: aerondt run on this file, this folder as the output, seed 43 -->
<!-- The paper's experiment ("Experimental Evaluation"): the galvanized steel air
     duct of the paper_duct world (3 mm wall), start 1.5 m in front of the duct
     face (the world's start pose, between the two rods), one inspection point
     at 2 N contact force, then the detach manoeuvre that releases the magnetic
     hood most easily: a 60 deg yaw while moving back and sideways.
       aerondt validate missions/paper_single_point.xml
       aerondt run missions/paper_single_point.xml --out out/paper -->
<Mission name="paper_single_point">
    <Platform component="sim" world="world.xml" added_mass_kg="-0.32562784798691274"/>
    <!-- schedule_refuse_phase_margin="0": since the 12 deg default this vehicle is refused contact at
         identification; flown as the campaign run was, to exercise the runaway detector -->
    <Controller component="admittance" thrust_coefficient="8.5e-06" inner_loop_bandwidth="14" inner_loop_damping="0.8" schedule_refuse_phase_margin="0"/>
    <NdtSensor component="ut_multi_echo"/>
    <Targets>
        <Target id="duct_a" position="1.9934187243792947 0.0028901364717591697 1.4403021931433204" normal="-0.9970956751830226 0.059950704796374994 -0.04696943182252011" surface="plane"/>
        <!-- sim/worlds/README.md, hint duct_a: the -x face of the duct (plane x = 2.0) -->
    </Targets>
    <Guards>
        <!-- the room is x [-1.5, 4.5], y [-2.5, 2.5], z [0, 3.2]; keep 0.25 m off its walls -->
        <Geofence min="-1.25 -2.25 0.25" max="4.25 2.25 2.95"/>
        <!-- hard limit above the steps' own 8 N force limits (magnet release spikes) -->
        <MaxForce force_n="20"/>
        <TimeBudget max_s="300"/>
    </Guards>
    <Procedure name="inspect">
        <Approach standoff_m="0.5"/>
        <!-- state 2: pre-contact waypoint 0.5 m off the surface -->
        <PrepareContact/>
        <!-- state 3: force bias, admittance on -->
        <MoveForward force_n="2"/>
        <!-- state 4: depth = 2 N (1/K + 1/k_mount) along the normal, then a slow force trim -->
        <Measure hold_s="3"/>
        <!-- state 5: couplant, good and stable for 3 s -->
        <Detach yaw_deg="60" back_m="0.25" side_m="0.08"/>
        <!-- state 6 -->
    </Procedure>
    <ForEachTarget>
        <Call procedure="inspect"/>
    </ForEachTarget>
    <Hover duration_s="3"/>
    <!-- back to Idle: time to re-converge after detach -->
</Mission>
