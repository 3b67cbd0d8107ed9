<?xml version="1.0"?>
<!-- The inspection procedure of the plant survey (paper states 2-6): the one
     of procedures/inspect.xml with less couplant per contact. The reservoir
     holds 10 ml (couplant_capacity_ml in sim/vehicles/elios3.xml): at the
     default 0.5 ml a contact it ran dry after 20 of the 22 contacts, and the
     last two tank points timed out in Measure (too few echoes). 0.3 ml is
     still 6x the 0.05 ml film that gives 63 % coupling, and leaves 11
     dispenses for retries. Doses again when a pressed probe reads no good
     echo (Measure recouple_*): 0.2 ml, at most twice a contact here, so the
     tank lasts the survey (the default 0.35 ml x 5 ran it dry: plant seed
     sets 1 and 101, 203 and 293 of 440 targets against 209 and 312). -->
<MissionPart>
  <Procedure name="inspect_plant">
    <Approach standoff_m="0.5"/>
    <PrepareContact/>
    <MoveForward force_n="2"/>
    <Measure hold_s="3" couplant_ml="0.3" recouple_ml="0.2" max_recouples="2"/>
    <!-- A release is judged at 6 cm from where the tip sat (or touched,
         if farther out), not 3: the probe mount's 3 cm stroke and the
         odometry's drift over the survey had most surveys that ended on a
         held probe judged released at 3.0-3.6 cm with the hood still on
         (the pull that followed, the estimate forgotten, set off the
         release ladder). Over the envelope, plant seed sets 1 and 601: 208
         and 254 of 440 targets against 170 and 228 at 3 cm. The twist
         swings on a little longer after the hood lets go; the rack leaves
         it room (the paper's duct, with rods beside it, does not). -->
    <Detach yaw_deg="60" back_m="0.25" side_m="0.0" release_distance_m="0.06"/>
  </Procedure>
</MissionPart>
