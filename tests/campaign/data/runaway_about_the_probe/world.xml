<?xml version="1.0"?>
<!-- The paper's site: a galvanized steel air duct (3 mm wall) running along y
     through a confined room, inspected on its -x face between two vertical
     rods. Contact is along world +x, as in the paper's experiment. The
     vehicle starts 1.5 m from the face. See README.md for the coordinates. -->
<world name="paper_duct">
    <!-- Campaign run (seed 43): sim/worlds/paper_duct.xml with the run's draw applied. -->
    <vehicle file="vehicle.xml"/>
    <start position="0.5 0 1.4" yaw_deg="0"/>
    <materials>
        <material name="galvanized_steel" wall_thickness_mm="3.0" speed_of_sound_mps="5920" attenuation_np_per_m="1.2" ferromagnetic="true" stiffness_npm="20000" damping_nspm="80" friction="0.35" albedo="0.70"/>
        <material name="steel_rod" wall_thickness_mm="40" speed_of_sound_mps="5920" ferromagnetic="true" stiffness_npm="30000" damping_nspm="80" friction="0.4" albedo="0.45"/>
        <material name="concrete" wall_thickness_mm="200" speed_of_sound_mps="4000" attenuation_np_per_m="40" ferromagnetic="false" stiffness_npm="40000" damping_nspm="120" friction="0.6" albedo="0.55"/>
        <material name="painted_wall" wall_thickness_mm="120" speed_of_sound_mps="3500" attenuation_np_per_m="60" ferromagnetic="false" stiffness_npm="30000" damping_nspm="100" friction="0.5" albedo="0.80"/>
    </materials>
    <!-- Room: x in [-1.5, 4.5], y in [-2.5, 2.5], z in [0, 3.2]. -->
    <plane name="floor" point="0 0 0" normal="0 0 1" material="concrete"/>
    <plane name="ceiling" point="0 0 3.2" normal="0 0 -1" material="concrete"/>
    <plane name="wall_back" point="-1.5 0 0" normal="1 0 0" material="painted_wall"/>
    <plane name="wall_far" point="4.5 0 0" normal="-1 0 0" material="painted_wall"/>
    <plane name="wall_left" point="0 2.5 0" normal="0 -1 0" material="painted_wall"/>
    <plane name="wall_right" point="0 -2.5 0" normal="0 1 0" material="painted_wall"/>
    <!-- The duct: 0.6 m (x) by 0.5 m (z) rectangular section along y, hollow
       with a 3 mm galvanized wall. Its -x face is the plane x = 2.0,
       z in [1.15, 1.65]. -->
    <box name="duct" center="2.2960138660273666 0.04777292759919341 1.3903284691938462" size="0.6 5.0 0.5" hollow="true" rpy_deg="0.14813182584968898 1.8474464300357651 9.167771720997338">
        <material name="galvanized_steel" wall_thickness_mm="3" speed_of_sound_mps="5920" attenuation_np_per_m="1.2" ferromagnetic="true" stiffness_npm="33821.58650147273" damping_nspm="80" friction="0.35" albedo="0.7"/>
    </box>
    <!-- Duct hangers: rods from the ceiling down to the duct top. -->
    <cylinder name="hanger_a" center="2.3 -1.6 2.425" axis="0 0 1" radius="0.012" length="1.55" material="steel_rod"/>
    <cylinder name="hanger_b" center="2.3 1.6 2.425" axis="0 0 1" radius="0.012" length="1.55" material="steel_rod"/>
    <!-- The rods the inspection happens between: vertical, floor to ceiling,
       0.25 m in front of the duct face, 0.9 m apart. -->
    <cylinder name="rod_left" center="1.75 0.45 1.6" axis="0 0 1" radius="0.02" length="3.2" material="steel_rod"/>
    <cylinder name="rod_right" center="1.75 -0.45 1.6" axis="0 0 1" radius="0.02" length="3.2" material="steel_rod"/>
    <!-- A horizontal cable rod above the approach corridor. -->
    <cylinder name="rod_top" center="1.6 0 2.15" axis="0 1 0" radius="0.025" length="5.0" material="steel_rod"/>
    <!-- Clutter: a cabinet near the back wall and a small pipe along the floor. -->
    <box name="cabinet" center="-0.9 -1.8 0.9" size="0.8 1.0 1.8" material="painted_wall"/>
    <cylinder name="floor_pipe" center="3.5 0 0.15" axis="0 1 0" radius="0.1" length="5.0" material="galvanized_steel" hollow="true" wall_thickness_mm="4.0"/>
    <disturbance>
        <wind velocity_mps="0 0 0"/>
        <gusts speed_std_mps="0.13456543008593505" time_constant_s="1.5"/>
        <turbulence force_std_n="0.32638647258544023" decay_length_m="0.4" time_constant_s="0.15"/>
    </disturbance>
    <!-- Fiducials on the duct face, 1 mm proud of it, facing -x. -->
    <marker dictionary="DICT_4X4_50" id="1" size_m="0.12" position="1.999 -0.30 1.50" normal="-1 0 0" rotation_deg="0"/>
    <marker dictionary="DICT_4X4_50" id="2" size_m="0.12" position="1.999 1.20 1.50" normal="-1 0 0" rotation_deg="0"/>
    <scan_pose name="start" position="0.5 0 1.5" yaw_deg="0"/>
    <scan_pose name="left" position="0.6 1.6 2.2" yaw_deg="-30"/>
    <scan_pose name="right" position="0.6 -1.6 0.9" yaw_deg="30"/>
    <scan_pose name="behind" position="3.8 0.8 2.2" yaw_deg="180"/>
    <scan_pose name="behind_low" position="3.8 -1.2 0.8" yaw_deg="180"/>
    <inspection_point id="duct_a" position="2.0 0.0 1.40" normal="-1 0 0"/>
    <inspection_point id="duct_b" position="2.0 1.20 1.35" normal="-1 0 0"/>
    <inspection_point id="duct_c" position="2.0 -1.20 1.30" normal="-1 0 0"/>
</world>
