#include "aerondt/sim/vehicle_params.hpp"

#include "xml_util.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace aerondt::sim {

const std::vector<VehicleParamInfo>& vehicleParamTable() {
  static const std::vector<VehicleParamInfo> table = {
      {"mass_kg", "kg", "total mass with UT payload and cage (Elios 3 class)", &VehicleParams::mass_kg},
      {"inertia_xx_kgm2", "kg m^2", "roll inertia", &VehicleParams::inertia_xx_kgm2},
      {"inertia_yy_kgm2", "kg m^2", "pitch inertia", &VehicleParams::inertia_yy_kgm2},
      {"inertia_zz_kgm2", "kg m^2", "yaw inertia", &VehicleParams::inertia_zz_kgm2},
      {"drag_linear_nspm", "N s/m", "N per m/s of air-relative speed", &VehicleParams::drag_linear_nspm},
      {"drag_quadratic_ns2pm2", "N s^2/m^2", "N per (m/s)^2", &VehicleParams::drag_quadratic_ns2pm2},
      {"drag_angular_nmspr", "N m s/rad", "N m per rad/s", &VehicleParams::drag_angular_nmspr},
      {"arm_length_m", "m", "rotor distance from the CoM (X layout, 45 deg)", &VehicleParams::arm_length_m},
      {"thrust_coefficient", "", "c_f, N/(rad/s)^2", &VehicleParams::thrust_coefficient},
      {"moment_constant_m", "m", "yaw moment = moment_constant * thrust", &VehicleParams::moment_constant_m},
      {"rotor_speed_min_radps", "rad/s", "idle speed (motors never stop in flight)", &VehicleParams::rotor_speed_min_radps},
      {"rotor_speed_max_radps", "rad/s", "saturation speed", &VehicleParams::rotor_speed_max_radps},
      {"motor_tau_up_s", "s", "first-order motor lag, spinning up (RotorS: 1/80 s)", &VehicleParams::motor_tau_up_s},
      {"motor_tau_down_s", "s", "first-order motor lag, spinning down (RotorS: 1/40 s)", &VehicleParams::motor_tau_down_s},
      {"fc_latency_s", "s", "setpoint transport + processing delay", &VehicleParams::fc_latency_s},
      {"fc_max_tilt_deg", "deg", "tilt limit of the inner loop", &VehicleParams::fc_max_tilt_deg},
      {"fc_attitude_bandwidth_radps", "rad/s", "natural frequency of the attitude loop (roll/pitch)", &VehicleParams::fc_attitude_bandwidth_radps},
      {"fc_attitude_damping", "", "damping ratio of the attitude loop", &VehicleParams::fc_attitude_damping},
      {"fc_attitude_integral_rate", "1/s", "integral action of the attitude loop (rejects steady contact moments)", &VehicleParams::fc_attitude_integral_rate},
      {"fc_yaw_bandwidth_radps", "rad/s", "natural frequency of the yaw loop", &VehicleParams::fc_yaw_bandwidth_radps},
      {"fc_max_yaw_rate_radps", "rad/s", "yaw rate command limit", &VehicleParams::fc_max_yaw_rate_radps},
      {"fc_thrust_model_error", "", "FC's c_f estimate = (1 + e) * true c_f", &VehicleParams::fc_thrust_model_error},
      {"cage_radius_m", "m", "protective cage sphere, centred on the CoM", &VehicleParams::cage_radius_m},
      {"cage_stiffness_npm", "N/m", "in series with the surface stiffness", &VehicleParams::cage_stiffness_npm},
      {"cage_damping_nspm", "N s/m", "cage contact damping", &VehicleParams::cage_damping_nspm},
      {"probe_tip_x_m", "m", "uncompressed tip, body frame", &VehicleParams::probe_tip_x_m},
      {"probe_tip_y_m", "m", "uncompressed tip, body frame", &VehicleParams::probe_tip_y_m},
      {"probe_tip_z_m", "m", "uncompressed tip, body frame", &VehicleParams::probe_tip_z_m},
      {"probe_stiffness_npm", "N/m", "compliant mount spring", &VehicleParams::probe_stiffness_npm},
      {"probe_damping_nspm", "N s/m", "compliant mount damper", &VehicleParams::probe_damping_nspm},
      {"probe_stroke_m", "m", "travel before the hard stop", &VehicleParams::probe_stroke_m},
      {"probe_stop_stiffness_npm", "N/m", "stiffness once the stroke is used up", &VehicleParams::probe_stop_stiffness_npm},
      {"probe_stop_damping_nspm", "N s/m", "damping while on a stop", &VehicleParams::probe_stop_damping_nspm},
      {"probe_tangential_stiffness_npm", "N/m", "stick phase of friction", &VehicleParams::probe_tangential_stiffness_npm},
      {"probe_self_align_deg", "deg", "gimbal range that aligns the probe face", &VehicleParams::probe_self_align_deg},
      {"magnet_range_m", "m", "attraction starts at this gap", &VehicleParams::magnet_range_m},
      {"magnet_attract_n", "N", "pull at zero gap (clamp while attached)", &VehicleParams::magnet_attract_n},
      {"magnet_release_straight_n", "N", "normal pull that detaches, no twist", &VehicleParams::magnet_release_straight_n},
      {"magnet_release_twisted_n", "N", "same with magnet_twist_full_deg of twist", &VehicleParams::magnet_release_twisted_n},
      {"magnet_twist_full_deg", "deg", "twist at which the release force has fallen to magnet_release_twisted_n", &VehicleParams::magnet_twist_full_deg},
      {"magnet_lateral_factor", "", "share of tangential load that peels", &VehicleParams::magnet_lateral_factor},
      {"magnet_pry_stiffness_nmprad", "N m/rad", "the yaw-rigid hood face against the wall: prying moment per rad of twist", &VehicleParams::magnet_pry_stiffness_nmprad},
      {"magnet_pry_damping_nmsprad", "N m s/rad", "damping of that prying", &VehicleParams::magnet_pry_damping_nmsprad},
      {"magnet_release_moment_nm", "N m", "prying moment that detaches with no pull (about the hood's edge: release pull x hood radius)", &VehicleParams::magnet_release_moment_nm},
      {"couplant_capacity_ml", "ml", "reservoir", &VehicleParams::couplant_capacity_ml},
      {"couplant_reference_ml", "ml", "film that gives 63 % of full coupling", &VehicleParams::couplant_reference_ml},
      {"couplant_dry_coupling", "", "coupling with no couplant at all", &VehicleParams::couplant_dry_coupling},
      {"couplant_squeeze_force_n", "N", "push above this squeezes the film out", &VehicleParams::couplant_squeeze_force_n},
      {"couplant_squeeze_rate", "", "1/(N s) above the threshold", &VehicleParams::couplant_squeeze_rate},
      {"couplant_loss_rate", "", "1/s, slow spreading", &VehicleParams::couplant_loss_rate},
      {"couplant_detach_keep", "", "fraction kept on the probe when lifted", &VehicleParams::couplant_detach_keep},
      {"ut_rate_hz", "Hz", "A-scans per second", &VehicleParams::ut_rate_hz},
      {"ut_sample_rate_hz", "Hz", "digitizer rate", &VehicleParams::ut_sample_rate_hz},
      {"ut_samples", "", "samples per A-scan", &VehicleParams::ut_samples},
      {"ut_frequency_hz", "Hz", "transducer centre frequency", &VehicleParams::ut_frequency_hz},
      {"ut_pulse_cycles", "", "gaussian envelope width in periods", &VehicleParams::ut_pulse_cycles},
      {"ut_delay_line_s", "s", "round trip in the probe's delay line", &VehicleParams::ut_delay_line_s},
      {"ut_echo_amplitude", "", "first back-wall echo, perfect coupling", &VehicleParams::ut_echo_amplitude},
      {"ut_interface_amplitude", "", "delay-line/air echo (poor coupling)", &VehicleParams::ut_interface_amplitude},
      {"ut_roundtrip_loss", "", "amplitude kept per extra round trip", &VehicleParams::ut_roundtrip_loss},
      {"ut_noise_std", "", "electronic noise (amplitude units)", &VehicleParams::ut_noise_std},
      {"ut_min_force_n", "N", "below: no acoustic contact", &VehicleParams::ut_min_force_n},
      {"ut_full_force_n", "N", "above: full pressure coupling", &VehicleParams::ut_full_force_n},
      {"ut_misalign_scale_deg", "deg", "misalignment beyond self-align, e-fold^2", &VehicleParams::ut_misalign_scale_deg},
      {"odom_rate_hz", "Hz", "SLAM odometry rate", &VehicleParams::odom_rate_hz},
      {"odom_latency_s", "s", "SLAM odometry age when delivered", &VehicleParams::odom_latency_s},
      {"odom_position_noise_m", "m", "white noise per sample", &VehicleParams::odom_position_noise_m},
      {"odom_velocity_noise_mps", "m/s", "white noise per sample", &VehicleParams::odom_velocity_noise_mps},
      {"odom_attitude_noise_rad", "rad", "white noise per axis per sample", &VehicleParams::odom_attitude_noise_rad},
      {"odom_drift_mps_sqrt_s", "m/sqrt(s)", "position random walk", &VehicleParams::odom_drift_mps_sqrt_s},
      {"odom_yaw_drift_rad_sqrt_s", "rad/sqrt(s)", "yaw random walk", &VehicleParams::odom_yaw_drift_rad_sqrt_s},
      {"imu_rate_hz", "Hz", "IMU rate", &VehicleParams::imu_rate_hz},
      {"imu_accel_noise_density", "", "m/s^2/sqrt(Hz)", &VehicleParams::imu_accel_noise_density},
      {"imu_accel_bias_random_walk", "", "m/s^3/sqrt(Hz)", &VehicleParams::imu_accel_bias_random_walk},
      {"imu_accel_bias_corr_time_s", "s", "", &VehicleParams::imu_accel_bias_corr_time_s},
      {"imu_accel_turn_on_bias_std", "", "m/s^2", &VehicleParams::imu_accel_turn_on_bias_std},
      {"imu_gyro_noise_density", "", "rad/s/sqrt(Hz)", &VehicleParams::imu_gyro_noise_density},
      {"rotor_speed_noise_radps", "rad/s", "measured rotor speed noise", &VehicleParams::rotor_speed_noise_radps},
      {"rotor_speed_rate_hz", "Hz", "rate of the measured rotor speeds (at most the IMU's; 0: none reported)", &VehicleParams::rotor_speed_rate_hz},
      {"battery_hover_minutes", "", "endurance at hover thrust", &VehicleParams::battery_hover_minutes},
      {"battery_swap_s", "s", "landed and disarmed this long: the battery is swapped for a full one", &VehicleParams::battery_swap_s},
      {"range_zones_per_side", "", "range sensor zones per side (4: 16 zones, VL53L5CX 4x4 mode); 0 = none", &VehicleParams::range_zones_per_side},
      {"range_fov_deg", "deg", "range sensor field of view (square)", &VehicleParams::range_fov_deg},
      {"range_rate_hz", "Hz", "range sensor frame rate", &VehicleParams::range_rate_hz},
      {"range_min_m", "m", "range sensor minimum distance", &VehicleParams::range_min_m},
      {"range_max_m", "m", "range sensor maximum distance", &VehicleParams::range_max_m},
      {"range_noise_m", "m", "range noise sigma, constant part", &VehicleParams::range_noise_m},
      {"range_noise_fraction", "", "range noise sigma per m of range", &VehicleParams::range_noise_fraction},
      {"range_x_m", "m", "range sensor position, body x (looks along body x)", &VehicleParams::range_x_m},
      {"range_z_m", "m", "range sensor position, body z", &VehicleParams::range_z_m},
  };
  return table;
}

const VehicleParamInfo* findVehicleParam(const std::string& name) {
  for (const auto& p : vehicleParamTable()) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

bool setVehicleParam(VehicleParams& p, const std::string& name, double value) {
  const VehicleParamInfo* info = findVehicleParam(name);
  if (!info) return false;
  p.*(info->member) = value;
  return true;
}

namespace {
std::string nearestName(const std::string& name) {
  // Suggest the table entry sharing the longest prefix.
  std::string best;
  std::size_t best_len = 0;
  for (const auto& p : vehicleParamTable()) {
    std::size_t n = 0;
    const std::string s = p.name;
    while (n < s.size() && n < name.size() && s[n] == name[n]) ++n;
    if (n > best_len) {
      best_len = n;
      best = s;
    }
  }
  return best_len >= 3 ? " (did you mean '" + best + "'?)" : "";
}
}  // namespace

void loadVehicleFile(const std::string& path, VehicleParams& into) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "cannot open vehicle file");
  std::stringstream ss;
  ss << in.rdbuf();
  tinyxml2::XMLDocument doc;
  xml::parse(doc, ss.str(), path);
  xml::Reader r(path);
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "vehicle") {
    throw ConfigError(path, root ? root->GetLineNum() : 0, "root element must be <vehicle>");
  }
  r.allowOnly(root, {"name"});
  if (auto n = r.optText(root, "name")) into.name = *n;
  for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) != "param") r.fail(e, "unknown element (expected <param>)");
    r.allowOnly(e, {"name", "value", "unit", "help"});
    const std::string name = r.text(e, "name");
    const double v = r.real(e, "value");
    if (!setVehicleParam(into, name, v)) {
      r.fail(e, "unknown vehicle parameter '" + name + "'" + nearestName(name));
    }
    if (auto unit = r.optText(e, "unit")) {
      const VehicleParamInfo* info = findVehicleParam(name);
      if (*unit != info->unit) {
        r.fail(e, "parameter '" + name + "' has unit '" + info->unit + "', not '" + *unit + "'");
      }
    }
  }
  validateVehicleParams(into, path);
}

void validateVehicleParams(const VehicleParams& p, const std::string& source) {
  auto need = [&](bool ok, const char* name, double v, const char* expected) {
    if (!ok) {
      std::ostringstream s;
      s << "vehicle parameter '" << name << "' = " << v << ": expected " << expected;
      throw ConfigError(source, 0, s.str());
    }
  };
  for (const auto& info : vehicleParamTable()) {
    const double v = p.*(info.member);
    need(std::isfinite(v), info.name, v, "a finite number");
  }
  need(p.mass_kg > 0.1 && p.mass_kg < 100, "mass_kg", p.mass_kg, "0.1..100");
  need(p.inertia_xx_kgm2 > 0, "inertia_xx_kgm2", p.inertia_xx_kgm2, "> 0");
  need(p.inertia_yy_kgm2 > 0, "inertia_yy_kgm2", p.inertia_yy_kgm2, "> 0");
  need(p.inertia_zz_kgm2 > 0, "inertia_zz_kgm2", p.inertia_zz_kgm2, "> 0");
  need(p.thrust_coefficient > 0, "thrust_coefficient", p.thrust_coefficient, "> 0");
  need(p.arm_length_m > 0, "arm_length_m", p.arm_length_m, "> 0");
  need(p.rotor_speed_max_radps > p.rotor_speed_min_radps && p.rotor_speed_min_radps >= 0,
       "rotor_speed_max_radps", p.rotor_speed_max_radps, "> rotor_speed_min_radps >= 0");
  need(p.motor_tau_up_s > 0 && p.motor_tau_down_s > 0, "motor_tau_up_s", p.motor_tau_up_s,
       "> 0 (and motor_tau_down_s > 0)");
  need(p.fc_latency_s >= 0 && p.fc_latency_s <= 0.2, "fc_latency_s", p.fc_latency_s, "0..0.2 s");
  need(p.fc_max_tilt_deg > 1 && p.fc_max_tilt_deg < 80, "fc_max_tilt_deg", p.fc_max_tilt_deg,
       "1..80");
  need(p.fc_attitude_bandwidth_radps > 0, "fc_attitude_bandwidth_radps",
       p.fc_attitude_bandwidth_radps, "> 0");
  need(p.cage_radius_m > 0, "cage_radius_m", p.cage_radius_m, "> 0");
  need(p.probe_stiffness_npm > 0, "probe_stiffness_npm", p.probe_stiffness_npm, "> 0");
  need(p.probe_stroke_m > 0, "probe_stroke_m", p.probe_stroke_m, "> 0");
  need(p.magnet_release_straight_n >= p.magnet_release_twisted_n && p.magnet_release_twisted_n > 0,
       "magnet_release_straight_n", p.magnet_release_straight_n,
       ">= magnet_release_twisted_n > 0");
  need(p.magnet_twist_full_deg > 0, "magnet_twist_full_deg", p.magnet_twist_full_deg, "> 0");
  need(p.magnet_pry_stiffness_nmprad >= 0, "magnet_pry_stiffness_nmprad", p.magnet_pry_stiffness_nmprad, ">= 0");
  need(p.magnet_pry_damping_nmsprad >= 0, "magnet_pry_damping_nmsprad", p.magnet_pry_damping_nmsprad, ">= 0");
  need(p.magnet_release_moment_nm > 0, "magnet_release_moment_nm", p.magnet_release_moment_nm, "> 0");
  need(p.ut_rate_hz > 0 && p.ut_rate_hz <= 1000, "ut_rate_hz", p.ut_rate_hz, "0..1000");
  need(p.ut_samples >= 64 && p.ut_samples <= 65536, "ut_samples", p.ut_samples, "64..65536");
  need(p.ut_sample_rate_hz >= 1e6, "ut_sample_rate_hz", p.ut_sample_rate_hz, ">= 1e6");
  need(p.ut_full_force_n > p.ut_min_force_n, "ut_full_force_n", p.ut_full_force_n,
       "> ut_min_force_n");
  need(p.odom_rate_hz > 0 && p.odom_rate_hz <= 1000, "odom_rate_hz", p.odom_rate_hz, "0..1000");
  need(p.odom_latency_s >= 0 && p.odom_latency_s <= 0.2, "odom_latency_s", p.odom_latency_s,
       "0..0.2 s");
  need(p.imu_rate_hz > 0 && p.imu_rate_hz <= 1000, "imu_rate_hz", p.imu_rate_hz, "0..1000");
  need(p.rotor_speed_rate_hz >= 0 && p.rotor_speed_rate_hz <= p.imu_rate_hz, "rotor_speed_rate_hz",
       p.rotor_speed_rate_hz, "0..imu_rate_hz");
  need(p.range_zones_per_side >= 0 && p.range_zones_per_side <= 4 &&
           p.range_zones_per_side == std::floor(p.range_zones_per_side),
       "range_zones_per_side", p.range_zones_per_side, "0..4, whole (at most 16 zones)");
  need(p.range_fov_deg > 0 && p.range_fov_deg < 120, "range_fov_deg", p.range_fov_deg, "0..120");
  need(p.range_rate_hz > 0 && p.range_rate_hz <= 1000, "range_rate_hz", p.range_rate_hz, "0..1000");
  need(p.range_max_m > p.range_min_m && p.range_min_m >= 0, "range_max_m", p.range_max_m,
       "> range_min_m >= 0");
  need(p.range_noise_m >= 0 && p.range_noise_fraction >= 0, "range_noise_m", p.range_noise_m,
       ">= 0 (and range_noise_fraction >= 0)");
  need(p.couplant_reference_ml > 0, "couplant_reference_ml", p.couplant_reference_ml, "> 0");
}

}  // namespace aerondt::sim
