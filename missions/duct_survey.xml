<?xml version="1.0"?>
<!-- Multi-point survey of the paper's duct (paper_duct world): nine points on
     the duct's -x face (plane x = 2.0, z in [1.15, 1.65]) along its length,
     visited nearest first, each retried once on failure. The points avoid the
     ArUco marker at y = -0.30 and keep the cage (0.2 m radius) clear of the
     rods at y = +-0.45 also while detaching (see procedures/inspect.xml), and off the
     side walls (y = +-2.5) when the magnet lets go with a jolt: the
     vehicle passes the rods at the standoff, x ~ 1.23.
       aerondt run missions/duct_survey.xml --out out/duct_survey -->
<Mission name="duct_survey">
  <Platform component="sim" world="paper_duct"/>
  <Controller component="admittance"/>
  <NdtSensor component="ut_multi_echo"/>
  <!-- The scan of the room (aerondt sim scan paper_duct) as a 5 cm OctoMap;
       approaches between points are planned with OMPL + FCL on it, unknown
       space counted as occupied. -->
  <Map component="octomap_ingest" file="../maps/paper_duct.pcd" resolution_m="0.05"/>
  <Planner component="ompl"/>

  <Targets>
    <Target id="duct_a" position="2.0  0.00 1.40" normal="-1 0 0" surface="plane"/>
    <Target id="duct_d" position="2.0  0.95 1.45" normal="-1 0 0" surface="plane"/>
    <Target id="duct_b" position="2.0  1.20 1.35" normal="-1 0 0" surface="plane"/>
    <Target id="duct_f" position="2.0  1.50 1.30" normal="-1 0 0" surface="plane"/>
    <Target id="duct_h" position="2.0  1.75 1.40" normal="-1 0 0" surface="plane"/>
    <Target id="duct_e" position="2.0 -0.95 1.45" normal="-1 0 0" surface="plane"/>
    <Target id="duct_c" position="2.0 -1.20 1.30" normal="-1 0 0" surface="plane"/>
    <Target id="duct_g" position="2.0 -1.50 1.40" normal="-1 0 0" surface="plane"/>
    <Target id="duct_i" position="2.0 -1.75 1.35" normal="-1 0 0" surface="plane"/>
  </Targets>

  <Guards>
    <Geofence min="-1.25 -2.25 0.25" max="4.25 2.25 2.95"/>
    <MaxForce force_n="20"/>
    <Battery min_fraction="0.2"/>
    <TimeBudget max_s="1800"/>
  </Guards>

  <Include file="procedures/inspect.xml"/>

  <ForEachTarget order="nearest" on_failure="retry" attempts="2">
    <Call procedure="inspect"/>
  </ForEachTarget>
  <ReturnHome/>
</Mission>
