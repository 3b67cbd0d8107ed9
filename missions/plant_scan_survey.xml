<?xml version="1.0"?>
<!-- Scan-driven plant survey on sim/worlds/plant.xml (issue 15): the targets
     are not typed in, they are extracted from the scan at mission start
     (<Extract>): pipes of four diameters on the rack and the tank wall, at
     most 32 points, spread per region, with the material and the nominal
     wall as hints. Flown on the STOCK Elios 3 battery (9 min at hover,
     sim/vehicles/elios3.xml) in sorties, with the OMPL approach planner on
     the scanned map. Feasibility before flight drops any extracted target
     whose cage would touch structure at the contact pose, on the approach
     or in the detach swing (reported unreachable, with the reason).
       aerondt sim scan plant --out out/plant_scan.pcd
       aerondt run missions/plant_scan_survey.xml --map out/plant_scan.pcd --out out/plant_scan_survey
     (without --map: the shipped scan, maps/plant.pcd, the same cloud). -->
<Mission name="plant_scan_survey" step_timeout_s="180">
  <Platform component="sim" world="plant"/>
  <!-- The default controller: the vehicle identified at start (<Identify/>
       below is implicit), gains scheduled from it, the vertical part of
       Prepare Contact's bias fed forward. Table I tuned to the nominal
       vehicle (identify="false" vertical_bias_feedforward="false", as
       missions/plant_survey.xml) ends seeds 1, 3 and 5 at a growing pitch
       oscillation (114 of 160 within 0.1 mm; this one: 158 of 160, README
       "The plant from its scan"). -->
  <Controller component="admittance"/>
  <NdtSensor component="ut_multi_echo"/>
  <!-- 10 cm voxels: see missions/plant_survey.xml. -->
  <Map component="octomap_ingest" file="../maps/plant.pcd" resolution_m="0.1"/>
  <Planner component="ompl"/>

  <Targets>
    <!-- surface_targets on the 10 cm map. Region growing a little more
         tolerant than its defaults (smoothness 0.25 rad, curvature 0.1,
         normals over 9 cm): with the defaults the 200 mm pipe, whose radius
         is below the 12 cm normal radius, is not segmented at all and the
         400 mm one only in pieces. Candidates every 0.1 m (2.3k on the whole
         hall); the regions below thin them. seed="1": the same scan gives the same targets on every
         run and on a resume. -->
    <Extract component="surface_targets" seed="1" spacing_m="0.1" smoothness_rad="0.25"
             region_curvature="0.1" normal_radius_m="0.09">
      <!-- The stainless pipe (z = 6, 250 mm) is not ferromagnetic: the
           magnetic hood cannot hold on it. Left out here; a <Region ...
           magnetic="false"/> would list it in the report as not flown. -->
      <Exclude min="3.0 -6 5.6" max="5.0 6 6.5"/>
      <!-- The rack's carbon steel pipes, axes along y at x = 4, on their
           side facing the entry (the -x side), as the hand-typed survey:
           each target seated round its fitted pipe to the height of the
           axis (seat_facing), where the probe, along body x, meets the pipe
           square. Without it, targets seated 18-28 deg above or below (as
           the extractor spreads them over the pipe) timed out in Measure on
           6 of 7 (seed 1). -->
      <Region name="p200" min="3.7 -5 1.0" max="4.0 5 1.4" surface="cylinder"
              min_radius_m="0.07" max_radius_m="0.14" facing="-1 0 0" max_facing_deg="45" seat_facing="true"
              count="4" material="carbon_steel" thickness_mm="4"/>
      <Region name="p400" min="3.6 -5 1.9" max="4.0 5 2.5" surface="cylinder"
              min_radius_m="0.15" max_radius_m="0.25" facing="-1 0 0" max_facing_deg="45" seat_facing="true"
              count="5" material="carbon_steel" thickness_mm="6"/>
      <Region name="p600" min="3.5 -5 3.0" max="4.0 5 3.8" surface="cylinder"
              min_radius_m="0.25" max_radius_m="0.35" facing="-1 0 0" max_facing_deg="45" seat_facing="true"
              count="7" material="carbon_steel" thickness_mm="8"/>
      <Region name="p800" min="3.4 -5 4.3" max="4.0 5 5.3" surface="cylinder"
              min_radius_m="0.35" max_radius_m="0.45" facing="-1 0 0" max_facing_deg="45" seat_facing="true"
              count="7" material="carbon_steel" thickness_mm="12"/>
      <!-- The storage tank's wall facing the rack (axis (14, 0), radius 4),
           within 22 deg of the -x normal (seed 1: a point 28 deg round held
           the probe in its Detach twist, then missed the wall). -->
      <Region name="tank" min="9.9 -1.7 1.0" max="10.5 1.7 3.6" surface="cylinder"
              min_radius_m="3.5" facing="-1 0 0" max_facing_deg="22"
              count="9" material="carbon_steel" thickness_mm="10"/>
    </Extract>
  </Targets>

  <Guards>
    <!-- the hall is x [-2, 20], y [-7, 7], z [0, 8] -->
    <Geofence min="-1.7 -6.7 0.3" max="19.7 6.7 7.7"/>
    <MinClearance distance_m="0.25"/>
    <MaxForce force_n="20"/>
    <Battery min_fraction="0.15"/>
    <TimeBudget max_s="7200"/>
  </Guards>

  <!-- The procedure of procedures/inspect_plant.xml with 0.25 ml of couplant
       a contact instead of 0.3: the 10 ml reservoir is not refilled between
       sorties, and 32 targets with retries need more than 33 dispenses. A
       probe pressed without a good echo is dosed again once (0.15 ml), not
       up to five times at the default 0.35 ml, for the same reason. -->
  <Procedure name="inspect_plant">
    <Approach standoff_m="0.5"/>
    <PrepareContact/>
    <MoveForward force_n="2"/>
    <Measure hold_s="3" couplant_ml="0.25" recouple_ml="0.15" max_recouples="1"/>
    <Detach yaw_deg="60" back_m="0.25" side_m="0.0"/>
  </Procedure>

  <ForEachTarget order="optimized" on_failure="retry" attempts="2" sorties="true"
                 battery_swap_s="120">
    <Call procedure="inspect_plant"/>
  </ForEachTarget>
  <ReturnHome/>
</Mission>
