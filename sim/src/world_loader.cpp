// World XML loading with strict, line-numbered validation, and the world /
// vehicle search path.
#include "aerondt/sim/world_loader.hpp"

#include "xml_util.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#ifndef AERONDT_SIM_SOURCE_DIR
#define AERONDT_SIM_SOURCE_DIR ""
#endif
#ifndef AERONDT_SIM_INSTALL_DATA_DIR
#define AERONDT_SIM_INSTALL_DATA_DIR ""
#endif

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

namespace aerondt::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<std::string> searchDirs(const char* sub, const char* env) {
  std::vector<std::string> dirs;
  if (const char* e = std::getenv(env)) {
    std::string s(e);
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      const std::string part = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!part.empty()) dirs.push_back(part);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  if (*AERONDT_SIM_SOURCE_DIR) dirs.push_back(std::string(AERONDT_SIM_SOURCE_DIR) + "/" + sub);
  if (*AERONDT_SIM_INSTALL_DATA_DIR) {
    dirs.push_back(std::string(AERONDT_SIM_INSTALL_DATA_DIR) + "/" + sub);
  }
  return dirs;
}

std::string resolveIn(const std::string& path_or_name, const std::vector<std::string>& dirs,
                      const std::string& what) {
  std::error_code ec;
  if (fs::is_regular_file(path_or_name, ec)) return path_or_name;
  std::vector<std::string> tried{path_or_name};
  const bool bare = path_or_name.find('/') == std::string::npos;
  if (bare) {
    for (const auto& d : dirs) {
      for (const std::string& cand : {d + "/" + path_or_name, d + "/" + path_or_name + ".xml"}) {
        if (fs::is_regular_file(cand, ec)) return cand;
        tried.push_back(cand);
      }
    }
  }
  std::string list;
  for (const auto& t : tried) list += "\n  " + t;
  throw ConfigError(path_or_name, 0, "no such " + what + " file; looked for:" + list);
}

Eigen::Matrix3d rpyToMatrix(const Eigen::Vector3d& rpy_deg) {
  return (Eigen::AngleAxisd(rpy_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

class Loader {
 public:
  Loader(std::string source, std::string base_dir) : r_(source), base_dir_(std::move(base_dir)) {
    world_.file = std::move(source);
  }

  World load(const std::string& text) {
    tinyxml2::XMLDocument doc;
    xml::parse(doc, text, r_.file());
    const XMLElement* root = doc.RootElement();
    if (!root) throw ConfigError(r_.file(), 0, "empty document");
    if (std::string(root->Name()) != "world") r_.fail(root, "root element must be <world>");
    r_.allowOnly(root, {"name", "version"});
    world_.name = r_.text(root, "name");
    // Materials and the vehicle first, so primitives may reference any
    // material regardless of order.
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string n = e->Name();
      if (n == "materials") readMaterials(e);
      if (n == "vehicle") readVehicle(e);
    }
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string n = e->Name();
      if (n == "materials" || n == "vehicle") continue;
      if (n == "plane" || n == "box" || n == "cylinder") readPrimitive(e);
      else if (n == "start") readStart(e);
      else if (n == "disturbance") readDisturbance(e);
      else if (n == "marker") readMarker(e);
      else if (n == "scan_pose") readScanPose(e);
      else if (n == "inspection_point") readInspectionPoint(e);
      else {
        r_.fail(e, "unknown element (expected one of: vehicle, start, materials, plane, box, "
                   "cylinder, disturbance, marker, scan_pose, inspection_point)");
      }
    }
    if (world_.primitives.empty()) r_.fail(root, "a world needs at least one primitive");
    for (auto& ip : world_.inspection_points) {
      const Closest c = world_.closest(ip.position);
      if (c.primitive >= 0) ip.primitive = world_.primitives[static_cast<std::size_t>(c.primitive)].name;
    }
    validateVehicleParams(world_.vehicle, world_.file);
    return std::move(world_);
  }

 private:
  Material readMaterial(const XMLElement* e, bool named) {
    r_.allowOnly(e, {"name", "wall_thickness_mm", "speed_of_sound_mps", "attenuation_np_per_m",
                     "ferromagnetic", "stiffness_npm", "damping_nspm", "friction", "albedo"});
    Material m;
    if (named) m.name = r_.text(e, "name");
    else m.name = r_.optText(e, "name").value_or("<inline>");
    m.wall_thickness_m = r_.real(e, "wall_thickness_mm", {}, 0.1, 1000.0) * 1e-3;
    m.speed_of_sound_mps = r_.real(e, "speed_of_sound_mps", {}, 500.0, 15000.0);
    m.attenuation_np_per_m = r_.real(e, "attenuation_np_per_m", 1.5, 0.0, 1000.0);
    m.ferromagnetic = r_.flag(e, "ferromagnetic");
    m.stiffness_npm = r_.real(e, "stiffness_npm", 20000.0, 100.0, 1e7);
    m.damping_nspm = r_.real(e, "damping_nspm", 80.0, 0.0, 1e5);
    m.friction = r_.real(e, "friction", 0.4, 0.0, 2.0);
    m.albedo = r_.real(e, "albedo", 0.6, 0.0, 1.0);
    return m;
  }

  void readMaterials(const XMLElement* e) {
    r_.allowOnly(e, {});
    for (const XMLElement* m = e->FirstChildElement(); m; m = m->NextSiblingElement()) {
      if (std::string(m->Name()) != "material") r_.fail(m, "unknown element (expected <material>)");
      Material mat = readMaterial(m, true);
      for (const auto& other : world_.materials) {
        if (other.name == mat.name) r_.fail(m, "duplicate material name '" + mat.name + "'");
      }
      world_.materials.push_back(std::move(mat));
    }
  }

  void readVehicle(const XMLElement* e) {
    r_.allowOnly(e, {"file"});
    if (auto f = r_.optText(e, "file")) {
      try {
        world_.vehicle_file = resolveVehiclePath(*f, base_dir_);
      } catch (const ConfigError& err) {
        r_.fail(e, std::string("attribute 'file' = '") + *f + "': " + err.what());
      }
      loadVehicleFile(world_.vehicle_file, world_.vehicle);
    }
    for (const XMLElement* p = e->FirstChildElement(); p; p = p->NextSiblingElement()) {
      if (std::string(p->Name()) != "param") r_.fail(p, "unknown element (expected <param>)");
      r_.allowOnly(p, {"name", "value"});
      const std::string name = r_.text(p, "name");
      if (!setVehicleParam(world_.vehicle, name, r_.real(p, "value"))) {
        r_.fail(p, "unknown vehicle parameter '" + name + "' (see sim/vehicles/elios3.xml)");
      }
    }
  }

  void readStart(const XMLElement* e) {
    r_.allowOnly(e, {"position", "yaw_deg"});
    world_.start_position = r_.vec3(e, "position");
    world_.start_yaw_deg = r_.real(e, "yaw_deg", 0.0, -360.0, 360.0);
  }

  void readPrimitive(const XMLElement* e) {
    const std::string kind = e->Name();
    Primitive p;
    p.line = e->GetLineNum();
    if (kind == "plane") {
      r_.allowOnly(e, {"name", "material", "wall_thickness_mm", "hollow", "vanish_after_contact_s",
                       "enabled", "point", "normal"});
      p.shape = Shape::Plane;
      p.center = r_.vec3(e, "point");
      p.normal = r_.direction(e, "normal");
    } else if (kind == "box") {
      r_.allowOnly(e, {"name", "material", "wall_thickness_mm", "hollow", "vanish_after_contact_s",
                       "enabled", "center", "size", "rpy_deg"});
      p.shape = Shape::Box;
      p.center = r_.vec3(e, "center");
      const Eigen::Vector3d size = r_.vec3(e, "size");
      if ((size.array() <= 0).any()) {
        r_.fail(e, "attribute 'size' = '" + std::string(e->Attribute("size")) +
                       "': expected three positive lengths");
      }
      p.half_extents = 0.5 * size;
      p.rotation = rpyToMatrix(r_.vec3(e, "rpy_deg", Eigen::Vector3d::Zero()));
      p.bound_radius_m = p.half_extents.norm();
    } else {
      r_.allowOnly(e, {"name", "material", "wall_thickness_mm", "hollow", "vanish_after_contact_s",
                       "enabled", "center", "axis", "radius", "length"});
      p.shape = Shape::Cylinder;
      p.center = r_.vec3(e, "center");
      p.axis = r_.direction(e, "axis");
      p.radius_m = r_.real(e, "radius", {}, 1e-3, 1000.0);
      p.half_length_m = 0.5 * r_.real(e, "length", {}, 1e-3, 10000.0);
      p.bound_radius_m = std::hypot(p.radius_m, p.half_length_m);
    }
    p.name = r_.text(e, "name");
    for (const auto& other : world_.primitives) {
      if (other.name == p.name) {
        r_.fail(e, "duplicate primitive name '" + p.name + "' (first at line " +
                       std::to_string(other.line) + ")");
      }
    }
    const XMLElement* inline_mat = e->FirstChildElement();
    if (inline_mat && std::string(inline_mat->Name()) != "material") {
      r_.fail(inline_mat, "unknown element inside <" + kind + "> (only <material> is allowed)");
    }
    if (inline_mat && inline_mat->NextSiblingElement()) {
      r_.fail(inline_mat->NextSiblingElement(), "only one <material> per primitive");
    }
    const auto mat_name = r_.optText(e, "material");
    if (inline_mat && mat_name) {
      r_.fail(e, "give either attribute 'material' or an inline <material>, not both");
    }
    if (inline_mat) {
      p.material = readMaterial(inline_mat, false);
    } else if (mat_name) {
      bool found = false;
      std::string known;
      for (const auto& m : world_.materials) {
        known += (known.empty() ? "" : ", ") + m.name;
        if (m.name == *mat_name) {
          p.material = m;
          found = true;
        }
      }
      if (!found) {
        r_.fail(e, "attribute 'material' = '" + *mat_name + "': expected a declared material (" +
                       (known.empty() ? std::string("none declared") : known) + ")");
      }
    } else {
      r_.fail(e, "missing required attribute 'material' (or an inline <material>)");
    }
    p.wall_thickness_m =
        r_.real(e, "wall_thickness_mm", p.material.wall_thickness_m * 1e3, 0.1, 1000.0) * 1e-3;
    p.hollow = r_.flag(e, "hollow", false);
    if (p.hollow && p.shape == Shape::Plane) r_.fail(e, "a plane cannot be hollow");
    p.vanish_after_contact_s = r_.real(e, "vanish_after_contact_s", -1.0, -1.0, 1e6);
    p.enabled = r_.flag(e, "enabled", true);
    world_.primitives.push_back(std::move(p));
  }

  void readDisturbance(const XMLElement* e) {
    r_.allowOnly(e, {});
    Disturbance& d = world_.disturbance;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      if (n == "wind") {
        r_.allowOnly(c, {"velocity_mps"});
        d.wind_mps = r_.vec3(c, "velocity_mps");
        if (d.wind_mps.norm() > 20) r_.fail(c, "attribute 'velocity_mps': expected at most 20 m/s");
      } else if (n == "gusts") {
        r_.allowOnly(c, {"speed_std_mps", "time_constant_s"});
        d.gust_speed_std_mps = r_.real(c, "speed_std_mps", {}, 0.0, 10.0);
        d.gust_time_constant_s = r_.real(c, "time_constant_s", 2.0, 0.01, 100.0);
      } else if (n == "turbulence") {
        r_.allowOnly(c, {"force_std_n", "decay_length_m", "time_constant_s"});
        d.turbulence_force_std_n = r_.real(c, "force_std_n", {}, 0.0, 20.0);
        d.turbulence_decay_length_m = r_.real(c, "decay_length_m", 0.5, 0.01, 100.0);
        d.turbulence_time_constant_s = r_.real(c, "time_constant_s", 0.2, 0.005, 100.0);
      } else {
        r_.fail(c, "unknown element (expected wind, gusts or turbulence)");
      }
    }
  }

  void readMarker(const XMLElement* e) {
    r_.allowOnly(e, {"dictionary", "id", "size_m", "position", "normal", "rotation_deg"});
    Marker m;
    m.line = e->GetLineNum();
    m.dictionary = r_.optText(e, "dictionary").value_or("DICT_4X4_50");
    static const std::set<std::string> dicts = {
        "DICT_4X4_50", "DICT_4X4_100", "DICT_4X4_250", "DICT_4X4_1000", "DICT_5X5_50",
        "DICT_5X5_100", "DICT_5X5_250", "DICT_5X5_1000", "DICT_6X6_50", "DICT_6X6_100",
        "DICT_6X6_250", "DICT_6X6_1000", "DICT_ARUCO_ORIGINAL"};
    if (!dicts.count(m.dictionary)) {
      r_.fail(e, "attribute 'dictionary' = '" + m.dictionary +
                     "': expected an OpenCV predefined dictionary such as DICT_4X4_50");
    }
    m.id = r_.integer(e, "id");
    const int max_id = m.dictionary.find("_50") != std::string::npos   ? 50
                       : m.dictionary.find("_1000") != std::string::npos ? 1000
                       : m.dictionary.find("_100") != std::string::npos  ? 100
                       : m.dictionary.find("_250") != std::string::npos  ? 250
                                                                        : 1024;
    if (m.id >= max_id) {
      r_.fail(e, "attribute 'id' = '" + std::to_string(m.id) + "': expected 0.." +
                     std::to_string(max_id - 1) + " for " + m.dictionary);
    }
    m.size_m = r_.real(e, "size_m", {}, 0.01, 5.0);
    m.position = r_.vec3(e, "position");
    const Eigen::Vector3d z = r_.direction(e, "normal");
    Eigen::Vector3d x;
    if (std::abs(z.z()) < 0.9) {
      x = Eigen::Vector3d::UnitZ().cross(z).normalized();
    } else {
      // Horizontal surface: marker y points along world +x.
      x = Eigen::Vector3d::UnitX().cross(z).normalized();
    }
    Eigen::Vector3d y = z.cross(x);
    const double rot = r_.real(e, "rotation_deg", 0.0, -360.0, 360.0) * kDeg;
    const Eigen::Vector3d xr = std::cos(rot) * x + std::sin(rot) * y;
    y = z.cross(xr);
    m.R_world_marker.col(0) = xr;
    m.R_world_marker.col(1) = y;
    m.R_world_marker.col(2) = z;
    for (const auto& other : world_.markers) {
      if (other.dictionary == m.dictionary && other.id == m.id) {
        r_.fail(e, "duplicate marker id " + std::to_string(m.id) + " (first at line " +
                       std::to_string(other.line) + ")");
      }
    }
    world_.markers.push_back(m);
  }

  void readScanPose(const XMLElement* e) {
    r_.allowOnly(e, {"name", "position", "yaw_deg", "v_fov_deg", "weight"});
    ScanPose s;
    s.name = r_.text(e, "name");
    s.position = r_.vec3(e, "position");
    s.yaw_deg = r_.real(e, "yaw_deg", 0.0, -360.0, 360.0);
    const Eigen::Vector2d fov = r_.vec2(e, "v_fov_deg", Eigen::Vector2d(-60, 60));
    if (!(fov.x() < fov.y()) || fov.x() < -90 || fov.y() > 90) {
      r_.fail(e, "attribute 'v_fov_deg' = '" + std::string(e->Attribute("v_fov_deg")) +
                     "': expected \"min max\" with -90 <= min < max <= 90");
    }
    s.v_fov_min_deg = fov.x();
    s.v_fov_max_deg = fov.y();
    s.weight = r_.real(e, "weight", 1.0, 0.01, 100.0);
    world_.scan_poses.push_back(s);
  }

  void readInspectionPoint(const XMLElement* e) {
    r_.allowOnly(e, {"id", "position", "normal"});
    InspectionPoint ip;
    ip.id = r_.text(e, "id");
    ip.position = r_.vec3(e, "position");
    ip.normal = r_.direction(e, "normal");
    for (const auto& other : world_.inspection_points) {
      if (other.id == ip.id) r_.fail(e, "duplicate inspection_point id '" + ip.id + "'");
    }
    world_.inspection_points.push_back(ip);
  }

  xml::Reader r_;
  std::string base_dir_;
  World world_;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "cannot open world file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<std::string> worldSearchPath() { return searchDirs("worlds", "AERONDT_WORLD_PATH"); }

std::string resolveWorldPath(const std::string& path_or_name) {
  return resolveIn(path_or_name, worldSearchPath(), "world");
}

std::string resolveVehiclePath(const std::string& path_or_name, const std::string& base_dir) {
  std::error_code ec;
  if (!base_dir.empty() && fs::path(path_or_name).is_relative()) {
    const std::string rel = (fs::path(base_dir) / path_or_name).string();
    if (fs::is_regular_file(rel, ec)) return rel;
    const std::string sib = (fs::path(base_dir) / ".." / "vehicles" / path_or_name).string();
    if (fs::is_regular_file(sib, ec)) return sib;
  }
  return resolveIn(path_or_name, searchDirs("vehicles", "AERONDT_VEHICLE_PATH"), "vehicle");
}

World loadWorldFromString(const std::string& xml_text, const std::string& source,
                          const std::string& base_dir) {
  return Loader(source, base_dir).load(xml_text);
}

World loadWorld(const std::string& path_or_name) {
  const std::string path = resolveWorldPath(path_or_name);
  return loadWorldFromString(readFile(path), path, fs::path(path).parent_path().string());
}

}  // namespace aerondt::sim
