// The world and vehicle half of applying a draw (see apply_draw.hpp).
#include "aerondt/core/error.hpp"
#include "aerondt/sim/world_loader.hpp"
#include "campaign/apply_draw.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

namespace aerondt::campaign::detail {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

double drawnValue(const Variation& v, const Draw& d) {
  return v.dist == Dist::Fixed ? v.a : d.value(v.name);
}

double drawnAzimuthRad(const Variation& v, const Draw& d) {
  // A <Set> of an offset or a tilt acts along the reference tangent (azimuth 0).
  if (!v.directional || v.dist == Dist::Fixed) return 0.0;
  return d.value(v.name + "_azimuth_deg") * M_PI / 180.0;
}

double applyMode(Mode m, double base, double x) {
  switch (m) {
    case Mode::Set: return x;
    case Mode::Scale: return base * x;
    case Mode::Add: return base + x;
  }
  return x;
}

Eigen::Vector3d tangent(const Eigen::Vector3d& n_in, double azimuth_rad) {
  const Eigen::Vector3d n = n_in.normalized();
  const Eigen::Vector3d ref = std::abs(n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d t1 = n.cross(ref).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  return std::cos(azimuth_rad) * t1 + std::sin(azimuth_rad) * t2;
}

namespace {

std::string num(double v) { return fmt::format("{}", v); }
std::string vec(const Eigen::Vector3d& v) { return fmt::format("{} {} {}", v.x(), v.y(), v.z()); }

[[noreturn]] void failAt(const Variation& v, const std::string& vary_file, const std::string& what) {
  throw ConfigError(vary_file, v.line, what);
}

/// "name=value, ..." over p, as the sim platform's vehicle_overrides.
void applyOverrides(sim::VehicleParams& p, const std::string& text) {
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto b = item.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    item = item.substr(b, item.find_last_not_of(" \t") - b + 1);
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw ConfigError("", 0, "vehicle_overrides item '" + item + "': expected name=value");
    if (!sim::setVehicleParam(p, item.substr(0, eq), std::stod(item.substr(eq + 1)))) {
      throw ConfigError("", 0, "vehicle_overrides: unknown vehicle parameter '" + item.substr(0, eq) + "'");
    }
  }
}

/// The world and vehicle the mission's Platform would fly, as SimPlatform::fromParams builds them.
sim::World baseWorld(const mission::Mission& m) {
  const ParamSet& ps = m.platform->params;
  sim::World world = sim::loadWorld(ps.text("world"));
  const std::string veh = ps.text("vehicle");
  if (!veh.empty()) {
    world.vehicle = sim::VehicleParams{};
    world.vehicle_file = sim::resolveVehiclePath(veh);
    sim::loadVehicleFile(world.vehicle_file, world.vehicle);
  }
  sim::VehicleParams& vp = world.vehicle;
  if (ps.real("fc_latency_s") >= 0) vp.fc_latency_s = ps.real("fc_latency_s");
  if (ps.real("magnet_release_straight_n") >= 0) vp.magnet_release_straight_n = ps.real("magnet_release_straight_n");
  if (ps.real("magnet_release_twisted_n") >= 0) vp.magnet_release_twisted_n = ps.real("magnet_release_twisted_n");
  applyOverrides(vp, ps.text("vehicle_overrides"));
  sim::Disturbance& dist = world.disturbance;
  if (ps.vec3("wind_mps").allFinite()) dist.wind_mps = ps.vec3("wind_mps");
  if (ps.real("gust_std_mps") >= 0) dist.gust_speed_std_mps = ps.real("gust_std_mps");
  if (ps.real("turbulence_force_n") >= 0) dist.turbulence_force_std_n = ps.real("turbulence_force_n");
  return world;
}

/// One inspected surface: the primitive under one or more targets. `point`
/// is their centroid (the pivot of a tilt), `normal` the first one's normal,
/// `targets` every target point on it.
struct Inspected {
  int primitive = -1;
  Eigen::Vector3d point, normal;
  std::vector<Eigen::Vector3d> targets;
};

std::vector<Inspected> inspectedSurfaces(const sim::World& w, const mission::Mission& m) {
  std::vector<Inspected> out;
  for (const auto& t : m.targets.listed) {
    const sim::Closest c = w.closest(t.position, 0.5);
    if (c.primitive < 0) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const Inspected& s) { return s.primitive == c.primitive; });
    if (it == out.end()) {
      out.push_back({c.primitive, t.position, t.normal.normalized(), {t.position}});
    } else {
      it->targets.push_back(t.position);
    }
  }
  for (Inspected& s : out) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& q : s.targets) sum += q;
    s.point = sum / static_cast<double>(s.targets.size());
  }
  return out;
}

/// The tilt applied to a surface about `axis` through its targets' centroid:
/// the drawn angle, but no more than moves any of its targets by
/// kMaxTiltDisplacementM. A tilt stands for the surface under a target being
/// at another angle than believed; on a surface with one target (the paper's
/// wall) that is all it does. A 10 m pipe carrying four targets tilted by 20
/// deg about one of them instead moved the others by up to 1.4 m: off the
/// map the mission flies on and off every other target, a different plant,
/// not a map error (the envelope's own bound on those: 0.15 m, 10 deg).
constexpr double kMaxTiltDisplacementM = 0.15;
double tiltAppliedRad(const Inspected& s, const Eigen::Vector3d& axis, double drawn_rad) {
  double lever = 0.0;
  for (const auto& q : s.targets) {
    const Eigen::Vector3d r = q - s.point;
    lever = std::max(lever, (r - r.dot(axis) * axis).norm());
  }
  if (!(lever > 1e-9)) return drawn_rad;
  // a point at `lever` from the axis moves 2 lever sin(theta/2)
  const double limit = 2.0 * std::asin(std::min(1.0, kMaxTiltDisplacementM / (2.0 * lever)));
  return std::copysign(std::min(std::abs(drawn_rad), limit), drawn_rad);
}

XMLElement* child(tinyxml2::XMLDocument& doc, XMLElement* parent, const char* name) {
  XMLElement* e = parent->FirstChildElement(name);
  if (!e) e = parent->InsertEndChild(doc.NewElement(name))->ToElement();
  return e;
}

XMLElement* findPrimitive(XMLElement* root, const std::string& name) {
  for (XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string n = e->Name();
    if ((n == "plane" || n == "box" || n == "cylinder") && e->Attribute("name") && name == e->Attribute("name")) return e;
  }
  return nullptr;
}

Eigen::Vector3d rpyDeg(const Eigen::Matrix3d& R) {  // inverse of the loader's Rz Ry Rx
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw) * 180.0 / M_PI;
}

void writeVehicle(const sim::VehicleParams& vp, const std::string& path, const std::string& note) {
  tinyxml2::XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  doc.InsertEndChild(doc.NewComment(note.c_str()));
  XMLElement* root = doc.NewElement("vehicle");
  root->SetAttribute("name", vp.name.c_str());
  doc.InsertEndChild(root);
  for (const auto& info : sim::vehicleParamTable()) {
    XMLElement* p = doc.NewElement("param");
    p->SetAttribute("name", info.name);
    p->SetAttribute("value", num(vp.*(info.member)).c_str());
    root->InsertEndChild(p);
  }
  if (doc.SaveFile(path.c_str()) != tinyxml2::XML_SUCCESS) throw ConfigError(path, 0, "cannot write the vehicle file");
}

}  // namespace

void writeWorldAndVehicle(const CampaignInputs& in, const Draw& d, const std::string& dir) {
  const mission::Mission& m = in.mission;
  sim::World world = baseWorld(m);
  const sim::World nominal = world;
  sim::VehicleParams& vp = world.vehicle;
  sim::Disturbance& dist = world.disturbance;
  const std::vector<Inspected> inspected = inspectedSurfaces(world, m);
  std::map<int, bool> material_changed, pose_changed;

  for (const Variation& v : in.vary.items) {
    const double x = drawnValue(v, d);
    if (v.on == On::Vehicle) {
      for (const auto& p : v.params) {
        const sim::VehicleParamInfo* info = sim::findVehicleParam(p);
        if (!info) failAt(v, in.vary.file, "unknown vehicle parameter '" + p + "' (see sim/vehicles/elios3.xml)");
        vp.*(info->member) = applyMode(v.mode, vp.*(info->member), x);
      }
      continue;
    }
    if (v.on != On::World) continue;
    for (const auto& p : v.params) {
      if (p == "gust_std_mps") dist.gust_speed_std_mps = applyMode(v.mode, dist.gust_speed_std_mps, x);
      else if (p == "gust_time_constant_s") dist.gust_time_constant_s = applyMode(v.mode, dist.gust_time_constant_s, x);
      else if (p == "turbulence_force_n") dist.turbulence_force_std_n = applyMode(v.mode, dist.turbulence_force_std_n, x);
      else if (p == "turbulence_decay_length_m") dist.turbulence_decay_length_m = applyMode(v.mode, dist.turbulence_decay_length_m, x);
      else if (p == "wind_x_mps") dist.wind_mps.x() = applyMode(v.mode, dist.wind_mps.x(), x);
      else if (p == "wind_y_mps") dist.wind_mps.y() = applyMode(v.mode, dist.wind_mps.y(), x);
      else if (p == "wind_z_mps") dist.wind_mps.z() = applyMode(v.mode, dist.wind_mps.z(), x);
      else {
        // A property of the inspected surfaces.
        if (inspected.empty()) {
          failAt(v, in.vary.file, "'" + p + "' varies the surfaces under the mission's listed targets, and this mission lists none");
        }
        for (const Inspected& s : inspected) {
          sim::Primitive& pr = world.primitives[static_cast<std::size_t>(s.primitive)];
          sim::Material& mat = pr.material;
          if (p == "surface_stiffness_npm") mat.stiffness_npm = applyMode(v.mode, mat.stiffness_npm, x);
          else if (p == "surface_damping_nspm") mat.damping_nspm = applyMode(v.mode, mat.damping_nspm, x);
          else if (p == "surface_friction") mat.friction = applyMode(v.mode, mat.friction, x);
          else if (p == "ferromagnetic") mat.ferromagnetic = x > 0.5;
          if (p == "surface_stiffness_npm" || p == "surface_damping_nspm" || p == "surface_friction" || p == "ferromagnetic") {
            material_changed[s.primitive] = true;
            continue;
          }
          // Pose: moved along the target normal or across it, or tilted
          // about a tangent axis through the target point.
          Eigen::Vector3d shift = Eigen::Vector3d::Zero();
          Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
          if (p == "surface_normal_offset_m") shift = x * s.normal;
          else if (p == "surface_lateral_offset_m") shift = x * tangent(s.normal, drawnAzimuthRad(v, d));
          else if (p == "surface_tilt_deg") {
            const Eigen::Vector3d axis = tangent(s.normal, drawnAzimuthRad(v, d));
            R = Eigen::AngleAxisd(tiltAppliedRad(s, axis, x * M_PI / 180.0), axis).toRotationMatrix();
          }
          const Eigen::Vector3d pivot = s.point;
          pr.center = pivot + R * (pr.center + shift - pivot);
          pr.normal = R * pr.normal;
          pr.axis = R * pr.axis;
          pr.rotation = R * pr.rotation;
          pose_changed[s.primitive] = true;
        }
      }
    }
  }
  sim::validateVehicleParams(vp, fmt::format("{}: the drawn vehicle of seed {}", in.vary.file, d.seed));
  if (!(vp.mass_kg > 0.1)) throw ConfigError(in.vary.file, 0, "drawn mass below 0.1 kg");

  const fs::path out(dir);
  writeVehicle(vp, (out / "vehicle.xml").string(),
               fmt::format(" The vehicle of this campaign run (seed {}): {} with the run's draw applied. ",
                           d.seed, nominal.vehicle_file.empty() ? "the built-in defaults" : nominal.vehicle_file));

  // The world: the original file, its vehicle replaced, the disturbances and
  // the inspected surfaces rewritten.
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(nominal.file.c_str()) != tinyxml2::XML_SUCCESS) throw ConfigError(nominal.file, 0, "cannot read the world file");
  XMLElement* root = doc.RootElement();
  root->InsertFirstChild(doc.NewComment(fmt::format(" Campaign run (seed {}): {} with the run's draw applied. ", d.seed, nominal.file).c_str()));
  while (XMLElement* e = root->FirstChildElement("vehicle")) root->DeleteChild(e);
  XMLElement* veh = doc.NewElement("vehicle");
  veh->SetAttribute("file", "vehicle.xml");
  root->InsertAfterChild(root->FirstChild(), veh);
  {
    XMLElement* de = child(doc, root, "disturbance");
    de->DeleteChildren();
    XMLElement* w = doc.NewElement("wind");
    w->SetAttribute("velocity_mps", vec(dist.wind_mps).c_str());
    XMLElement* g = doc.NewElement("gusts");
    g->SetAttribute("speed_std_mps", num(dist.gust_speed_std_mps).c_str());
    g->SetAttribute("time_constant_s", num(dist.gust_time_constant_s).c_str());
    XMLElement* t = doc.NewElement("turbulence");
    t->SetAttribute("force_std_n", num(dist.turbulence_force_std_n).c_str());
    t->SetAttribute("decay_length_m", num(dist.turbulence_decay_length_m).c_str());
    t->SetAttribute("time_constant_s", num(dist.turbulence_time_constant_s).c_str());
    de->InsertEndChild(w);
    de->InsertEndChild(g);
    de->InsertEndChild(t);
  }
  for (const Inspected& s : inspected) {
    const sim::Primitive& pr = world.primitives[static_cast<std::size_t>(s.primitive)];
    XMLElement* e = findPrimitive(root, pr.name);
    if (!e) throw ConfigError(nominal.file, pr.line, "primitive '" + pr.name + "' not found again");
    if (material_changed.count(s.primitive)) {
      // An inline copy, so that other primitives of the same material keep theirs.
      e->DeleteAttribute("material");
      e->DeleteChildren();
      const sim::Material& mat = pr.material;
      XMLElement* me = doc.NewElement("material");
      me->SetAttribute("name", mat.name.c_str());
      me->SetAttribute("wall_thickness_mm", num(mat.wall_thickness_m * 1e3).c_str());
      me->SetAttribute("speed_of_sound_mps", num(mat.speed_of_sound_mps).c_str());
      me->SetAttribute("attenuation_np_per_m", num(mat.attenuation_np_per_m).c_str());
      me->SetAttribute("ferromagnetic", mat.ferromagnetic ? "true" : "false");
      me->SetAttribute("stiffness_npm", num(mat.stiffness_npm).c_str());
      me->SetAttribute("damping_nspm", num(mat.damping_nspm).c_str());
      me->SetAttribute("friction", num(mat.friction).c_str());
      me->SetAttribute("albedo", num(mat.albedo).c_str());
      e->InsertEndChild(me);
    }
    if (pose_changed.count(s.primitive)) {
      switch (pr.shape) {
        case sim::Shape::Plane:
          e->SetAttribute("point", vec(pr.center).c_str());
          e->SetAttribute("normal", vec(pr.normal).c_str());
          break;
        case sim::Shape::Box:
          e->SetAttribute("center", vec(pr.center).c_str());
          e->SetAttribute("rpy_deg", vec(rpyDeg(pr.rotation)).c_str());
          break;
        case sim::Shape::Cylinder:
          e->SetAttribute("center", vec(pr.center).c_str());
          e->SetAttribute("axis", vec(pr.axis).c_str());
          break;
      }
    }
  }
  const std::string world_path = (out / "world.xml").string();
  if (doc.SaveFile(world_path.c_str()) != tinyxml2::XML_SUCCESS) throw ConfigError(world_path, 0, "cannot write the world file");
  (void)sim::loadWorld(world_path);  // the simulator must accept what we wrote
}

}  // namespace aerondt::campaign::detail
