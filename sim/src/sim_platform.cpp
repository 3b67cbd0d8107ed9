#include "aerondt/sim/sim_platform.hpp"

#include "aerondt/core/error.hpp"
#include "aerondt/core/param_bindings.hpp"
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

namespace {

/// The `sim` component's parameters as declared; fromParams applies them to
/// the world. The seed is not one: it comes with activate(ComponentContext).
struct SimParams {
  std::string world, vehicle, vehicle_overrides;
  Eigen::Vector3d start_position, wind_mps;
  double start_yaw_deg, added_mass_kg, ndt_rate_hz, gust_std_mps, turbulence_force_n;
  double fc_latency_s, magnet_release_straight_n, magnet_release_twisted_n;
  bool disturbances;
};

ParamBindings<SimParams> bindings() {
  using S = SimParams;
  ParamBindings<S> b;
  b.text("world", &S::world, "", "world file path or bare name (paper_duct, plant)")
      .required()
      .text("vehicle", &S::vehicle, "", "vehicle file (path or name) replacing the world's; "
                                        "empty: the world's")
      .vec3("start_position", &S::start_position, Eigen::Vector3d::Constant(kUnset), "m",
            "start position; unset (nan): the world's <start>")
      .real("start_yaw_deg", &S::start_yaw_deg, kUnset, "deg",
            "start yaw; unset (nan): the world's")
      .real("added_mass_kg", &S::added_mass_kg, 0.0, "kg",
            "mass neither the flight controller nor VehicleInfo knows about (payload, thrust "
            "calibration; < 0: lighter than its nominal mass)", -1.0, 1.0)
      .real("ndt_rate_hz", &S::ndt_rate_hz, 20.0, "Hz", "A-scans per second", 1.0, 200.0)
      .vec3("wind_mps", &S::wind_mps, Eigen::Vector3d::Constant(kUnset), "m/s",
            "constant wind; unset (nan): the world's")
      .real("gust_std_mps", &S::gust_std_mps, -1.0, "m/s", "gust speed std; < 0: the world's",
            -1.0, 10.0)
      .real("turbulence_force_n", &S::turbulence_force_n, -1.0, "N",
            "near-wall turbulence force std; < 0: the world's", -1.0, 20.0)
      .real("fc_latency_s", &S::fc_latency_s, -1.0, "s", "inner-loop latency; < 0: the vehicle's",
            -1.0, 0.2)
      .real("magnet_release_straight_n", &S::magnet_release_straight_n, -1.0, "N",
            "straight pull that releases the magnet; < 0: the vehicle's", -1.0, 100.0)
      .real("magnet_release_twisted_n", &S::magnet_release_twisted_n, -1.0, "N",
            "release pull with a full twist; < 0: the vehicle's", -1.0, 100.0)
      .text("vehicle_overrides", &S::vehicle_overrides, "",
            "any vehicle parameters, \"name=value, name=value\" (see elios3.xml)")
      .flag("disturbances", &S::disturbances, true, "false: no wind, gusts or turbulence");
  return b;
}

}  // namespace

std::vector<ParamDecl> SimPlatform::platformParams() { return bindings().declarations(); }

std::unique_ptr<SimPlatform> SimPlatform::fromParams(const ParamSet& ps) {
  const SimParams s = bindings().read(ps);
  World world = loadWorld(s.world);
  if (!s.vehicle.empty()) {
    world.vehicle = VehicleParams{};
    world.vehicle_file = resolveVehiclePath(s.vehicle);
    loadVehicleFile(world.vehicle_file, world.vehicle);
  }
  VehicleParams& vp = world.vehicle;
  vp.ut_rate_hz = s.ndt_rate_hz;
  if (s.fc_latency_s >= 0) vp.fc_latency_s = s.fc_latency_s;
  if (s.magnet_release_straight_n >= 0) vp.magnet_release_straight_n = s.magnet_release_straight_n;
  if (s.magnet_release_twisted_n >= 0) vp.magnet_release_twisted_n = s.magnet_release_twisted_n;
  applyOverrides(vp, s.vehicle_overrides);
  validateVehicleParams(vp, "sim platform parameters");
  Disturbance& dist = world.disturbance;
  if (s.wind_mps.allFinite()) dist.wind_mps = s.wind_mps;
  if (s.gust_std_mps >= 0) dist.gust_speed_std_mps = s.gust_std_mps;
  if (s.turbulence_force_n >= 0) dist.turbulence_force_std_n = s.turbulence_force_n;
  if (!s.disturbances) dist = Disturbance{};
  SimOptions o;  // seed: activate()
  if (s.start_position.allFinite()) o.start_position = s.start_position;
  if (std::isfinite(s.start_yaw_deg)) o.start_yaw_rad = s.start_yaw_deg * M_PI / 180.0;
  o.added_mass_kg = s.added_mass_kg;
  return std::make_unique<SimPlatform>(std::move(world), o);
}

}  // namespace aerondt::sim
