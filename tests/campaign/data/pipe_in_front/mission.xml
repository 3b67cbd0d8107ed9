<?xml version="1.0"?>
<!-- A target 0.5 m behind the face of the plant's 200 mm pipe (a map error
     beyond PrepareContact's max_correction_m 0.4; sense_radius_m 0.6 so the
     range sensor's returns on the pipe count): the pipe it fits lies in front
     of the target. Pressed blind, the probe meets it wherever the plan puts
     it across the pipe; the target is refused instead
     (test_supervisor_faults.cpp, APipeInFrontOfItsTargetIsNotPressedBlind). -->
<Mission name="pipe_in_front">
  <Platform component="sim" world="plant"/>
  <Controller component="admittance"/>
  <NdtSensor component="ut_multi_echo"/>
  <Targets>
    <Target id="p200_b" position="4.40 -1 1.25" normal="-1 0 0" surface="cylinder" radius_m="0.10" axis="0 1 0"/>
  </Targets>
  <Guards>
    <Geofence min="-1.7 -6.7 0.3" max="19.7 6.7 7.7"/>
    <MaxForce force_n="20"/>
    <TimeBudget max_s="300"/>
  </Guards>
  <Procedure name="inspect">
    <Approach standoff_m="0.8"/>
    <PrepareContact sense_radius_m="0.6"/>
    <MoveForward force_n="2"/>
    <Measure hold_s="3" couplant_ml="0.3"/>
    <Detach yaw_deg="60" back_m="0.25" side_m="0.0"/>
  </Procedure>
  <ForEachTarget>
    <Call procedure="inspect"/>
  </ForEachTarget>
  <ReturnHome/>
</Mission>
