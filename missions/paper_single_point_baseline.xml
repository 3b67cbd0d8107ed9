<?xml version="1.0"?>
<!-- Baseline for the paper's experiment: the same mission flown with the
     manual-pilot-like PD controller (no admittance, no force feedback), to show
     why admittance matters. The experiment ("Experimental Evaluation"): the galvanized steel air
     duct of the paper_duct world (3 mm wall), start 1.5 m in front of the duct
     face (the world's start pose, between the two rods), one inspection point
     at 2 N contact force, then the detach manoeuvre that releases the magnetic
     hood most easily: a 60 deg yaw while moving back and sideways.
       aerondt validate missions/paper_single_point_baseline.xml
       aerondt run missions/paper_single_point_baseline.xml --out out/baseline -->
<Mission name="paper_single_point_baseline">
  <Platform component="sim" world="paper_duct"/>
  <Controller component="pd_baseline"/>
  <NdtSensor component="ut_multi_echo"/>

  <Targets>
    <!-- sim/worlds/README.md, hint duct_a: the -x face of the duct (plane x = 2.0) -->
    <Target id="duct_a" position="2.0 0.0 1.40" normal="-1 0 0" surface="plane"/>
  </Targets>

  <Guards>
    <!-- the room is x [-1.5, 4.5], y [-2.5, 2.5], z [0, 3.2]; keep 0.25 m off its walls -->
    <Geofence min="-1.25 -2.25 0.25" max="4.25 2.25 2.95"/>
    <!-- hard limit above the steps' own 8 N force limits (magnet release spikes) -->
    <MaxForce force_n="20"/>
    <TimeBudget max_s="300"/>
  </Guards>

  <Procedure name="inspect">
    <Approach standoff_m="0.5"/>          <!-- state 2: pre-contact waypoint 0.5 m off the surface -->
    <PrepareContact/>                     <!-- state 3: force bias, admittance on -->
    <MoveForward force_n="2"/>            <!-- state 4: depth = 2 N (1/K + 1/k_mount) along the normal, then a slow force trim -->
    <Measure hold_s="3"/>                 <!-- state 5: couplant, good and stable for 3 s -->
    <Detach yaw_deg="60" back_m="0.25" side_m="0.08"/>  <!-- state 6 -->
  </Procedure>

  <ForEachTarget>
    <Call procedure="inspect"/>
  </ForEachTarget>
  <Hover duration_s="3"/>                 <!-- back to Idle: time to re-converge after detach -->
</Mission>
