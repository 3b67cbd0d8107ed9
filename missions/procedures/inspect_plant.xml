<?xml version="1.0"?>
<!-- The inspection procedure of the plant survey (paper states 2-6): the one
     of procedures/inspect.xml with less couplant per contact. The reservoir
     holds 10 ml (couplant_capacity_ml in sim/vehicles/elios3.xml): at the
     default 0.5 ml a contact it ran dry after 20 of the 22 contacts, and the
     last two tank points timed out in Measure (too few echoes). 0.3 ml is
     still 6x the 0.05 ml film that gives 63 % coupling, and leaves 11
     dispenses for retries. -->
<MissionPart>
  <Procedure name="inspect_plant">
    <Approach standoff_m="0.5"/>
    <PrepareContact/>
    <MoveForward force_n="2"/>
    <Measure hold_s="3" couplant_ml="0.3"/>
    <Detach yaw_deg="60" back_m="0.25" side_m="0.0"/>
  </Procedure>
</MissionPart>
