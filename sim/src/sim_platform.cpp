#include "aerondt/sim/sim_platform.hpp"

#include "aerondt/core/error.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace aerondt::sim {

namespace {
constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

void applyOverrides(VehicleParams& p, const std::string& text) {
  // "name=value, name=value"
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    item = item.substr(b, item.find_last_not_of(" \t") - b + 1);
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw ConfigError("", 0, "sim: vehicle_overrides item '" + item + "': expected name=value");
    }
    const std::string name = item.substr(0, eq);
    const std::string val = item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(val.c_str(), &end);
    if (end == val.c_str() || *end != '\0' || !std::isfinite(v)) {
      throw ConfigError("", 0, "sim: vehicle_overrides '" + name + "' = '" + val + "': expected a number");
    }
    if (!setVehicleParam(p, name, v)) {
      throw ConfigError("", 0, "sim: vehicle_overrides: unknown vehicle parameter '" + name +
                                   "' (see sim/vehicles/elios3.xml)");
    }
  }
}
}  // namespace

SimPlatform::SimPlatform(World world, const SimOptions& opts) : sim_(std::move(world), opts) {}

std::vector<ParamDecl> SimPlatform::platformParams() {
  std::vector<ParamDecl> d;
  ParamDecl w = ParamDecl::text("world", "", "world file path or bare name (paper_duct, plant)");
  w.required = true;
  d.push_back(w);
  d.push_back(ParamDecl::text("vehicle", "", "vehicle file (path or name) replacing the world's; "
                                             "empty: the world's"));
  d.push_back(ParamDecl::integer("seed", 1, "seed of every noise source", 0, 2147483647.0));
  d.push_back(ParamDecl::vec3("start_position", Eigen::Vector3d::Constant(kUnset), "m",
                              "start position; unset (nan): the world's <start>"));
  d.push_back(ParamDecl::real("start_yaw_deg", kUnset, "deg", "start yaw; unset (nan): the world's"));
  d.push_back(ParamDecl::real("added_mass_kg", 0.0, "kg",
                              "mass neither the flight controller nor VehicleInfo knows about (payload, thrust "
                              "calibration; < 0: lighter than its nominal mass)", -1.0, 1.0));
  d.push_back(ParamDecl::real("ndt_rate_hz", 20.0, "Hz", "A-scans per second", 1.0, 200.0));
  d.push_back(ParamDecl::vec3("wind_mps", Eigen::Vector3d::Constant(kUnset), "m/s",
                              "constant wind; unset (nan): the world's"));
  d.push_back(ParamDecl::real("gust_std_mps", -1.0, "m/s", "gust speed std; < 0: the world's", -1.0, 10.0));
  d.push_back(ParamDecl::real("turbulence_force_n", -1.0, "N",
                              "near-wall turbulence force std; < 0: the world's", -1.0, 20.0));
  d.push_back(ParamDecl::real("fc_latency_s", -1.0, "s", "inner-loop latency; < 0: the vehicle's", -1.0, 0.2));
  d.push_back(ParamDecl::real("magnet_release_straight_n", -1.0, "N",
                              "straight pull that releases the magnet; < 0: the vehicle's", -1.0, 100.0));
  d.push_back(ParamDecl::real("magnet_release_twisted_n", -1.0, "N",
                              "release pull with a full twist; < 0: the vehicle's", -1.0, 100.0));
  d.push_back(ParamDecl::text("vehicle_overrides", "",
                              "any vehicle parameters, \"name=value, name=value\" (see elios3.xml)"));
  d.push_back(ParamDecl::flag("disturbances", true, "false: no wind, gusts or turbulence"));
  return d;
}

std::unique_ptr<SimPlatform> SimPlatform::fromParams(const ParamSet& ps) {
  World world = loadWorld(ps.text("world"));
  const std::string veh = ps.text("vehicle");
  if (!veh.empty()) {
    world.vehicle = VehicleParams{};
    world.vehicle_file = resolveVehiclePath(veh);
    loadVehicleFile(world.vehicle_file, world.vehicle);
  }
  VehicleParams& vp = world.vehicle;
  vp.ut_rate_hz = ps.real("ndt_rate_hz");
  if (ps.real("fc_latency_s") >= 0) vp.fc_latency_s = ps.real("fc_latency_s");
  if (ps.real("magnet_release_straight_n") >= 0) vp.magnet_release_straight_n = ps.real("magnet_release_straight_n");
  if (ps.real("magnet_release_twisted_n") >= 0) vp.magnet_release_twisted_n = ps.real("magnet_release_twisted_n");
  applyOverrides(vp, ps.text("vehicle_overrides"));
  validateVehicleParams(vp, "sim platform parameters");
  Disturbance& dist = world.disturbance;
  if (ps.vec3("wind_mps").allFinite()) dist.wind_mps = ps.vec3("wind_mps");
  if (ps.real("gust_std_mps") >= 0) dist.gust_speed_std_mps = ps.real("gust_std_mps");
  if (ps.real("turbulence_force_n") >= 0) dist.turbulence_force_std_n = ps.real("turbulence_force_n");
  if (!ps.flag("disturbances")) dist = Disturbance{};
  SimOptions o;
  o.seed = static_cast<unsigned>(ps.integer("seed"));
  if (ps.vec3("start_position").allFinite()) o.start_position = ps.vec3("start_position");
  if (std::isfinite(ps.real("start_yaw_deg"))) o.start_yaw_rad = ps.real("start_yaw_deg") * M_PI / 180.0;
  o.added_mass_kg = ps.real("added_mass_kg");
  return std::make_unique<SimPlatform>(std::move(world), o);
}

}  // namespace aerondt::sim
