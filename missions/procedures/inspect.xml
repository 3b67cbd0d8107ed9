<?xml version="1.0"?>
<!-- The paper's inspection procedure (states 2-6), shared by the surveys:
     <Include file="procedures/inspect.xml"/> then <Call procedure="inspect"/>. -->
<MissionPart>
  <Procedure name="inspect">
    <Approach standoff_m="0.5"/>
    <PrepareContact/>
    <MoveForward force_n="2"/>
    <Measure hold_s="3"/>
    <Detach yaw_deg="60" back_m="0.25" side_m="0.08"/>
  </Procedure>
</MissionPart>
