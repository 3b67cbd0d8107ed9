// Loading and finding world files. Schema (all lengths m, angles deg):
//   <world name>
//     <vehicle file?>  <param name value/>*  </vehicle>     (file: path or bare name)
//     <start position yaw_deg?/>
//     <materials> <material name wall_thickness_mm speed_of_sound_mps
//        attenuation_np_per_m? ferromagnetic stiffness_npm? damping_nspm? friction? albedo?/> </materials>
//     <plane  name point normal material .../>
//     <box    name center size rpy_deg? material .../>
//     <cylinder name center axis radius length material .../>
//        common: material= (a declared name) or an inline <material> child,
//        wall_thickness_mm?, hollow?, vanish_after_contact_s?, enabled?
//     <disturbance> <wind velocity_mps/> <gusts speed_std_mps time_constant_s/>
//        <turbulence force_std_n decay_length_m time_constant_s?/> </disturbance>
//     <marker dictionary id size_m position normal rotation_deg?/>
//     <scan_pose name position yaw_deg? v_fov_deg? weight?/>
//     <inspection_point id position normal/>
// Unknown elements or attributes are errors (ConfigError with file and line).
#pragma once

#include "aerondt/sim/world.hpp"

#include <string>
#include <vector>

namespace aerondt::sim {

/// Loads and validates a world file. Throws ConfigError(file, line, what).
[[nodiscard]] World loadWorld(const std::string& path_or_name);
/// Same from text; `source` names it in errors; relative vehicle files are
/// looked up from `base_dir` and the vehicle search path.
[[nodiscard]] World loadWorldFromString(const std::string& xml, const std::string& source,
                                        const std::string& base_dir = "");

/// A path if it exists, else a bare name ("paper_duct") looked up in the
/// source tree's sim/worlds, the install tree's share/aerondt/worlds and
/// $AERONDT_WORLD_PATH. Throws ConfigError listing where it looked.
[[nodiscard]] std::string resolveWorldPath(const std::string& path_or_name);
/// Same for vehicle files (sim/vehicles, share/aerondt/vehicles).
[[nodiscard]] std::string resolveVehiclePath(const std::string& path_or_name,
                                             const std::string& base_dir = "");
/// Directories searched for worlds, in order.
[[nodiscard]] std::vector<std::string> worldSearchPath();

}  // namespace aerondt::sim
