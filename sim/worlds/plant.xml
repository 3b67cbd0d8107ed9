<?xml version="1.0"?>
<!-- A plant-like hall for multi-point surveys: a pipe rack with five pipes of
     different diameters and wall thicknesses (one stainless, non-magnetic),
     a storage tank wall, and obstacles. 24 inspection point hints.
     See README.md for the coordinates. -->
<world name="plant">
  <vehicle file="elios3.xml"/>
  <start position="1.0 0 1.5" yaw_deg="0"/>

  <materials>
    <material name="carbon_steel" wall_thickness_mm="6" speed_of_sound_mps="5920"
              attenuation_np_per_m="1.5" ferromagnetic="true" stiffness_npm="25000"
              damping_nspm="80" friction="0.35" albedo="0.55"/>
    <material name="stainless_steel" wall_thickness_mm="5" speed_of_sound_mps="5790"
              attenuation_np_per_m="2.5" ferromagnetic="false" stiffness_npm="25000"
              damping_nspm="80" friction="0.25" albedo="0.80"/>
    <material name="concrete" wall_thickness_mm="250" speed_of_sound_mps="4000"
              attenuation_np_per_m="40" ferromagnetic="false" stiffness_npm="40000"
              damping_nspm="120" friction="0.6" albedo="0.50"/>
    <material name="painted_steel" wall_thickness_mm="3" speed_of_sound_mps="5920"
              ferromagnetic="true" stiffness_npm="20000" damping_nspm="80" friction="0.4"
              albedo="0.65"/>
  </materials>

  <!-- Hall: x in [-2, 20], y in [-7, 7], z in [0, 8]. -->
  <plane name="floor" point="0 0 0" normal="0 0 1" material="concrete"/>
  <plane name="ceiling" point="0 0 8" normal="0 0 -1" material="concrete"/>
  <plane name="wall_back" point="-2 0 0" normal="1 0 0" material="concrete"/>
  <plane name="wall_far" point="20 0 0" normal="-1 0 0" material="concrete"/>
  <plane name="wall_left" point="0 7 0" normal="0 -1 0" material="concrete"/>
  <plane name="wall_right" point="0 -7 0" normal="0 1 0" material="concrete"/>

  <!-- Pipe rack: five pipes along y (y in [-5, 5]) with axes at x = 4.0. -->
  <cylinder name="pipe_200" center="4.0 0 1.2" axis="0 1 0" radius="0.10" length="10"
            material="carbon_steel" hollow="true" wall_thickness_mm="4"/>
  <cylinder name="pipe_400" center="4.0 0 2.2" axis="0 1 0" radius="0.20" length="10"
            material="carbon_steel" hollow="true" wall_thickness_mm="6"/>
  <cylinder name="pipe_600" center="4.0 0 3.4" axis="0 1 0" radius="0.30" length="10"
            material="carbon_steel" hollow="true" wall_thickness_mm="8"/>
  <cylinder name="pipe_800" center="4.0 0 4.8" axis="0 1 0" radius="0.40" length="10"
            material="carbon_steel" hollow="true" wall_thickness_mm="12"/>
  <cylinder name="pipe_ss_250" center="4.0 0 6.0" axis="0 1 0" radius="0.125" length="10"
            material="stainless_steel" hollow="true" wall_thickness_mm="5"/>
  <!-- Rack posts behind the pipes and cross beams under each pipe. -->
  <box name="post_a" center="4.7 -4.5 3.5" size="0.2 0.2 7.0" material="painted_steel"/>
  <box name="post_b" center="4.7 0.0 3.5" size="0.2 0.2 7.0" material="painted_steel"/>
  <box name="post_c" center="4.7 4.5 3.5" size="0.2 0.2 7.0" material="painted_steel"/>
  <box name="beam_a1" center="4.15 -4.5 1.05" size="1.3 0.1 0.1" material="painted_steel"/>
  <box name="beam_a2" center="4.15 -4.5 1.95" size="1.3 0.1 0.1" material="painted_steel"/>
  <box name="beam_a3" center="4.15 -4.5 3.05" size="1.3 0.1 0.1" material="painted_steel"/>
  <box name="beam_a4" center="4.15 -4.5 4.35" size="1.3 0.1 0.1" material="painted_steel"/>
  <box name="beam_b2" center="4.15 0.0 1.95" size="1.3 0.1 0.1" material="painted_steel"/>
  <box name="beam_b4" center="4.15 0.0 4.35" size="1.3 0.1 0.1" material="painted_steel"/>
  <box name="beam_c1" center="4.15 4.5 1.05" size="1.3 0.1 0.1" material="painted_steel"/>
  <box name="beam_c3" center="4.15 4.5 3.05" size="1.3 0.1 0.1" material="painted_steel"/>
  <box name="beam_c4" center="4.15 4.5 4.35" size="1.3 0.1 0.1" material="painted_steel"/>

  <!-- Storage tank: vertical, radius 4 m, axis at (14, 0), z in [0, 7],
       10 mm carbon steel shell; its wall faces the rack at x = 10. -->
  <cylinder name="tank" center="14 0 3.5" axis="0 0 1" radius="4.0" length="7.0"
            material="carbon_steel" hollow="true" wall_thickness_mm="10"/>

  <!-- Obstacles. -->
  <box name="column" center="7.5 -3.5 4.0" size="0.4 0.4 8.0" material="concrete"/>
  <box name="crates" center="1.5 4.5 0.6" size="1.2 1.2 1.2" material="painted_steel"/>
  <cylinder name="drain_pipe" center="3.2 -2.5 1.5" axis="0 0 1" radius="0.05" length="3.0"
            material="carbon_steel" hollow="true" wall_thickness_mm="3"/>
  <box name="cable_tray" center="6.0 0 7.0" size="0.5 12.0 0.1" material="painted_steel"/>
  <box name="cabinet" center="8.5 5.5 1.0" size="0.6 1.0 2.0" material="painted_steel"/>

  <disturbance>
    <wind velocity_mps="0.2 0 0"/>
    <gusts speed_std_mps="0.3" time_constant_s="2.0"/>
    <turbulence force_std_n="0.3" decay_length_m="0.5" time_constant_s="0.2"/>
  </disturbance>

  <marker dictionary="DICT_4X4_50" id="3" size_m="0.15" position="9.999 0 2.25"
          normal="-1 0 0" rotation_deg="0"/>
  <marker dictionary="DICT_4X4_50" id="4" size_m="0.15" position="8.199 5.5 1.4"
          normal="-1 0 0" rotation_deg="0"/>

  <scan_pose name="entry" position="1.0 0 2.0" yaw_deg="0"/>
  <scan_pose name="entry_right_high" position="1.0 -3.5 4.5" yaw_deg="20"/>
  <scan_pose name="entry_left_high" position="1.0 3.5 4.5" yaw_deg="-20"/>
  <scan_pose name="rack_top" position="2.0 0 6.8" yaw_deg="0"/>
  <scan_pose name="aisle" position="7.0 0 2.0" yaw_deg="0"/>
  <scan_pose name="aisle_right_high" position="7.0 -4.5 5.0" yaw_deg="30"/>
  <scan_pose name="aisle_left_high" position="7.0 4.5 5.0" yaw_deg="-30"/>

  <!-- Pipe hints: on the -x side of each pipe, at y = -3, -1, 1, 3. -->
  <inspection_point id="p200_a" position="3.90 -3 1.2" normal="-1 0 0"/>
  <inspection_point id="p200_b" position="3.90 -1 1.2" normal="-1 0 0"/>
  <inspection_point id="p200_c" position="3.90 1 1.2" normal="-1 0 0"/>
  <inspection_point id="p200_d" position="3.90 3 1.2" normal="-1 0 0"/>
  <inspection_point id="p400_a" position="3.80 -3 2.2" normal="-1 0 0"/>
  <inspection_point id="p400_b" position="3.80 -1 2.2" normal="-1 0 0"/>
  <inspection_point id="p400_c" position="3.80 1 2.2" normal="-1 0 0"/>
  <inspection_point id="p400_d" position="3.80 3 2.2" normal="-1 0 0"/>
  <inspection_point id="p600_a" position="3.70 -3 3.4" normal="-1 0 0"/>
  <inspection_point id="p600_b" position="3.70 -1 3.4" normal="-1 0 0"/>
  <inspection_point id="p600_c" position="3.70 1 3.4" normal="-1 0 0"/>
  <inspection_point id="p600_d" position="3.70 3 3.4" normal="-1 0 0"/>
  <inspection_point id="p800_a" position="3.60 -3 4.8" normal="-1 0 0"/>
  <inspection_point id="p800_b" position="3.60 -1 4.8" normal="-1 0 0"/>
  <inspection_point id="p800_c" position="3.60 1 4.8" normal="-1 0 0"/>
  <inspection_point id="p800_d" position="3.60 3 4.8" normal="-1 0 0"/>
  <inspection_point id="pss_a" position="3.875 -2 6.0" normal="-1 0 0"/>
  <inspection_point id="pss_b" position="3.875 2 6.0" normal="-1 0 0"/>
  <!-- Tank hints: at 0 and +-15 deg around the axis from -x, z = 1.5 and 3.0. -->
  <inspection_point id="tank_a" position="10.0 0 1.5" normal="-1 0 0"/>
  <inspection_point id="tank_b" position="10.136297 1.035276 1.5" normal="-0.965926 0.258819 0"/>
  <inspection_point id="tank_c" position="10.136297 -1.035276 1.5" normal="-0.965926 -0.258819 0"/>
  <inspection_point id="tank_d" position="10.0 0 3.0" normal="-1 0 0"/>
  <inspection_point id="tank_e" position="10.136297 1.035276 3.0" normal="-0.965926 0.258819 0"/>
  <inspection_point id="tank_f" position="10.136297 -1.035276 3.0" normal="-0.965926 -0.258819 0"/>
</world>
