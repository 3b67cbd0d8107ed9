<?xml version="1.0"?>
<!-- The paper's inspection procedure (states 2-6), shared by the surveys:
     <Include file="procedures/inspect.xml"/> then <Call procedure="inspect"/>. -->
<MissionPart>
  <Procedure name="inspect">
    <Approach standoff_m="0.5"/>
    <PrepareContact/>
    <MoveForward force_n="2"/>
    <Measure hold_s="3"/>
    <!-- the twist as a swing about the held probe tip (limited by the cage's
         clearance from the surface), which pries the hood off; if it still
         holds, a pull of back_m along the probe axis -->
    <Detach yaw_deg="60" back_m="0.25" side_m="0.0"/>
  </Procedure>
</MissionPart>
