<?xml version="1.0"?>
<!-- Plant survey on sim/worlds/plant.xml: 22 points over the four carbon
     steel pipes of the rack (0.2, 0.4, 0.6 and 0.8 m diameter; 4, 6, 8 and
     12 mm walls) and the tank wall (10 mm), flown in an optimized tour with
     the OMPL approach planner on the scanned map between targets. The
     stainless pipe (not ferromagnetic: the magnetic hood cannot hold) is left
     out. Coordinates: the inspection hints of sim/worlds/README.md.
       aerondt run missions/plant_survey.xml --out out/plant_survey -->
<Mission name="plant_survey" step_timeout_s="180">
  <!-- 22 contacts take about 12 min of flight, more than one Elios 3 battery
       (9 min at hover, sim/vehicles/elios3.xml): this simulation assumes a
       30 min battery. With the stock battery the Battery guard returns home
       and the survey continues after the swap with
         aerondt run missions/plant_survey.xml --resume out/plant_survey -->
  <Platform component="sim" world="plant" vehicle_overrides="battery_hover_minutes=30"/>
  <!-- The default controller: it identifies the vehicle it flies at the
       mission's start and schedules its gains from it. On the
       nominal Elios 3 (seeds 1-10) it measures 220 of 220 targets (Table I
       without identification: 219); over missions/campaigns/robustness.xml
       Table I measured 7 of 440 (seeds 1-20), ending every run at its first
       supervisor fault (README, Robustness). -->
  <Controller component="admittance"/>
  <NdtSensor component="ut_multi_echo"/>
  <!-- 10 cm voxels: the scan (200k points from 7 poses, each over a +-60 deg
       band) has about 2.6k rays per steradian a pose, 2 cm between rays per
       metre of range, so beyond ~2.5 m rays miss 5 cm voxels and leave them
       unknown (3 % of the aisles, scattered, plus the blind cone under the
       entry pose right above the start). With unknown = occupied no 0.35 m
       sphere (cage + margin) fit at 5 cm: only 51 % of the rack aisle and 33 %
       of the tank aisle, and not the start; at 10 cm, 99 % of both. -->
  <Map component="octomap_ingest" file="../maps/plant.pcd" resolution_m="0.1"/>
  <Planner component="ompl"/>

  <Targets>
    <Target id="p200_a" position="3.90 -3 1.2" normal="-1 0 0" surface="cylinder" radius_m="0.10" axis="0 1 0"/>
    <Target id="p200_b" position="3.90 -1 1.2" normal="-1 0 0" surface="cylinder" radius_m="0.10" axis="0 1 0"/>
    <Target id="p200_c" position="3.90 1 1.2" normal="-1 0 0" surface="cylinder" radius_m="0.10" axis="0 1 0"/>
    <Target id="p200_d" position="3.90 3 1.2" normal="-1 0 0" surface="cylinder" radius_m="0.10" axis="0 1 0"/>
    <Target id="p400_a" position="3.80 -3 2.2" normal="-1 0 0" surface="cylinder" radius_m="0.20" axis="0 1 0"/>
    <Target id="p400_b" position="3.80 -1 2.2" normal="-1 0 0" surface="cylinder" radius_m="0.20" axis="0 1 0"/>
    <Target id="p400_c" position="3.80 1 2.2" normal="-1 0 0" surface="cylinder" radius_m="0.20" axis="0 1 0"/>
    <Target id="p400_d" position="3.80 3 2.2" normal="-1 0 0" surface="cylinder" radius_m="0.20" axis="0 1 0"/>
    <Target id="p600_a" position="3.70 -3 3.4" normal="-1 0 0" surface="cylinder" radius_m="0.30" axis="0 1 0"/>
    <Target id="p600_b" position="3.70 -1 3.4" normal="-1 0 0" surface="cylinder" radius_m="0.30" axis="0 1 0"/>
    <Target id="p600_c" position="3.70 1 3.4" normal="-1 0 0" surface="cylinder" radius_m="0.30" axis="0 1 0"/>
    <Target id="p600_d" position="3.70 3 3.4" normal="-1 0 0" surface="cylinder" radius_m="0.30" axis="0 1 0"/>
    <Target id="p800_a" position="3.60 -3 4.8" normal="-1 0 0" surface="cylinder" radius_m="0.40" axis="0 1 0"/>
    <Target id="p800_b" position="3.60 -1 4.8" normal="-1 0 0" surface="cylinder" radius_m="0.40" axis="0 1 0"/>
    <Target id="p800_c" position="3.60 1 4.8" normal="-1 0 0" surface="cylinder" radius_m="0.40" axis="0 1 0"/>
    <Target id="p800_d" position="3.60 3 4.8" normal="-1 0 0" surface="cylinder" radius_m="0.40" axis="0 1 0"/>
    <Target id="tank_a" position="10.0 0 1.5" normal="-1 0 0" surface="cylinder" radius_m="4.0" axis="0 0 1"/>
    <Target id="tank_b" position="10.136297 1.035276 1.5" normal="-0.965926 0.258819 0" surface="cylinder" radius_m="4.0" axis="0 0 1"/>
    <Target id="tank_c" position="10.136297 -1.035276 1.5" normal="-0.965926 -0.258819 0" surface="cylinder" radius_m="4.0" axis="0 0 1"/>
    <Target id="tank_d" position="10.0 0 3.0" normal="-1 0 0" surface="cylinder" radius_m="4.0" axis="0 0 1"/>
    <Target id="tank_e" position="10.136297 1.035276 3.0" normal="-0.965926 0.258819 0" surface="cylinder" radius_m="4.0" axis="0 0 1"/>
    <Target id="tank_f" position="10.136297 -1.035276 3.0" normal="-0.965926 -0.258819 0" surface="cylinder" radius_m="4.0" axis="0 0 1"/>
  </Targets>

  <Guards>
    <!-- the hall is x [-2, 20], y [-7, 7], z [0, 8] -->
    <Geofence min="-1.7 -6.7 0.3" max="19.7 6.7 7.7"/>
    <MinClearance distance_m="0.25"/>
    <MaxForce force_n="20"/>
    <Battery min_fraction="0.15"/>
    <TimeBudget max_s="3600"/>
  </Guards>

  <Include file="procedures/inspect_plant.xml"/>

  <ForEachTarget order="optimized" on_failure="retry" attempts="2">
    <Call procedure="inspect_plant"/>
  </ForEachTarget>
  <ReturnHome/>
</Mission>
