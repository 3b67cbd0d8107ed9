<?xml version="1.0"?>
<!-- The paper's inspection procedure (states 2-6), shared by the surveys:
     <Include file="procedures/inspect.xml"/> then <Call procedure="inspect"/>. -->
<MissionPart>
  <Procedure name="inspect">
    <Approach standoff_m="0.5"/>
    <PrepareContact/>
    <MoveForward force_n="2"/>
    <Measure hold_s="3"/>
    <!-- straight back with the 60 deg twist: the release jolt already moves the
         vehicle sideways, and a lateral move on top brushed the duct's rods
         (y = +-0.45) in simulation; the paper's single point keeps 0.08 m -->
    <Detach yaw_deg="60" back_m="0.25" side_m="0.0"/>
  </Procedure>
</MissionPart>
