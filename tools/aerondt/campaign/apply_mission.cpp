// The mission half of applying a draw (see apply_draw.hpp): the original
// mission with its includes inlined and its relative paths made absolute
// (a run folder is elsewhere), the Platform pointed at the run's world, the
// drawn Platform and Controller attributes and the drawn target errors.
#include "aerondt/core/error.hpp"
#include "campaign/apply_draw.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <tinyxml2.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace aerondt::campaign {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

namespace {

bool isPathAttribute(const std::string& n) {
  return n == "file" || n == "world" || n == "vehicle" || n == "path" ||
         (n.size() > 5 && n.compare(n.size() - 5, 5, "_file") == 0);
}

std::string absolutized(const std::string& name, const std::string& value, const fs::path& dir) {
  if (value.empty()) return value;
  const bool bare = value.find('/') == std::string::npos && value.find('.') == std::string::npos;
  if ((name == "world" || name == "vehicle") && bare) return value;  // a name on the search path
  const fs::path p(value);
  if (p.is_absolute()) return value;
  return fs::absolute(dir / p).lexically_normal().string();
}

void absolutizeElement(XMLElement* e, const fs::path& dir) {
  for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
    if (isPathAttribute(a->Name())) {
      e->SetAttribute(a->Name(), absolutized(a->Name(), a->Value(), dir).c_str());
    }
  }
  if (std::string(e->Name()) == "param" && e->Attribute("name") && e->Attribute("value") &&
      isPathAttribute(e->Attribute("name"))) {
    e->SetAttribute("value", absolutized(e->Attribute("name"), e->Attribute("value"), dir).c_str());
  }
}

/// Inlines every <Include> below `parent` (children of the included
/// <MissionPart>) and makes relative paths absolute, each against the folder
/// of the file it was written in.
void inlineIncludes(tinyxml2::XMLDocument& doc, XMLElement* parent, const fs::path& dir, int depth) {
  if (depth > 32) throw ConfigError(dir.string(), 0, "<Include> nested too deep");
  XMLElement* c = parent->FirstChildElement();
  while (c) {
    XMLElement* next = c->NextSiblingElement();
    if (std::string(c->Name()) != "Include") {
      absolutizeElement(c, dir);
      inlineIncludes(doc, c, dir, depth + 1);
      c = next;
      continue;
    }
    const fs::path file = dir / (c->Attribute("file") ? c->Attribute("file") : "");
    tinyxml2::XMLDocument part;
    if (part.LoadFile(file.string().c_str()) != tinyxml2::XML_SUCCESS || !part.RootElement()) {
      throw ConfigError(file.string(), 0, "cannot read the included file");
    }
    tinyxml2::XMLNode* after = c;
    for (const XMLElement* k = part.RootElement()->FirstChildElement(); k; k = k->NextSiblingElement()) {
      XMLElement* copy = k->DeepClone(&doc)->ToElement();
      parent->InsertAfterChild(after, copy);
      absolutizeElement(copy, file.parent_path());
      inlineIncludes(doc, copy, file.parent_path(), depth + 1);
      after = copy;
    }
    parent->DeleteChild(c);
    c = next;
  }
}

/// Removes a component parameter given as an attribute or as a <param> child.
void removeParam(XMLElement* e, const std::string& name) {
  e->DeleteAttribute(name.c_str());
  for (XMLElement* p = e->FirstChildElement("param"); p;) {
    XMLElement* next = p->NextSiblingElement("param");
    if (p->Attribute("name") && name == p->Attribute("name")) e->DeleteChild(p);
    p = next;
  }
}

void setParam(XMLElement* e, const std::string& name, const std::string& value) {
  removeParam(e, name);
  e->SetAttribute(name.c_str(), value.c_str());
}

std::string formatNumber(const ParamValue& base, double x) {
  if (std::holds_alternative<std::int64_t>(base)) return fmt::format("{}", static_cast<std::int64_t>(std::llround(x)));
  if (std::holds_alternative<bool>(base)) return x > 0.5 ? "true" : "false";
  return fmt::format("{}", x);
}

/// Applies variation v to the component parameter `name` (base: the value the
/// mission gives it, or its declared default).
std::string varied(const Variation& v, const std::string& vary_file, const ParamSet& ps,
                   const std::string& name, double x) {
  if (!ps.has(name)) {
    throw ConfigError(vary_file, v.line, fmt::format("on=\"{}\": the component has no parameter '{}'", toString(v.on), name));
  }
  const ParamValue& base = ps.values().at(name);
  if (v.dist == Dist::Fixed && !std::isfinite(v.a)) return v.text;  // a text <Set>
  if (const auto* b3 = std::get_if<Eigen::Vector3d>(&base)) {
    const Eigen::Vector3d r(detail::applyMode(v.mode, b3->x(), x), detail::applyMode(v.mode, b3->y(), x),
                            detail::applyMode(v.mode, b3->z(), x));
    return fmt::format("{} {} {}", r.x(), r.y(), r.z());
  }
  double b = 0.0;
  if (const auto* d = std::get_if<double>(&base)) b = *d;
  else if (const auto* i = std::get_if<std::int64_t>(&base)) b = static_cast<double>(*i);
  else if (const auto* f = std::get_if<bool>(&base)) b = *f ? 1.0 : 0.0;
  else if (v.mode != Mode::Set) {
    throw ConfigError(vary_file, v.line, "'" + name + "' is text: it can only be set");
  }
  return formatNumber(base, detail::applyMode(v.mode, b, x));
}

std::string vec(const Eigen::Vector3d& v) { return fmt::format("{} {} {}", v.x(), v.y(), v.z()); }

}  // namespace

void detail::writeMission(const CampaignInputs& in, const Draw& d, int index, const std::string& dir) {
  const mission::Mission& m = in.mission;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(in.mission_path.c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) {
    throw ConfigError(in.mission_path, 0, "cannot read the mission");
  }
  XMLElement* root = doc.RootElement();
  inlineIncludes(doc, root, fs::path(in.mission_path).parent_path(), 0);

  XMLElement* platform = root->FirstChildElement("Platform");
  XMLElement* controller = root->FirstChildElement("Controller");
  if (!platform) throw ConfigError(in.mission_path, 0, "no <Platform>");
  // The run's world and vehicle files hold every vehicle and disturbance
  // setting the Platform element made.
  setParam(platform, "world", "world.xml");
  for (const char* folded : {"vehicle", "vehicle_overrides", "fc_latency_s", "magnet_release_straight_n",
                             "magnet_release_twisted_n", "wind_mps", "gust_std_mps", "turbulence_force_n"}) {
    removeParam(platform, folded);
  }

  std::vector<Target> targets = m.targets.listed;
  bool targets_changed = false;
  for (const Variation& v : in.vary.items) {
    const double x = drawnValue(v, d);
    if (v.on == On::Platform || v.on == On::Controller) {
      XMLElement* e = v.on == On::Platform ? platform : controller;
      const auto& decl = v.on == On::Platform ? m.platform : m.controller;
      if (!e || !decl) throw ConfigError(in.vary.file, v.line, "the mission has no <Controller>");
      for (const auto& p : v.params) setParam(e, p, varied(v, in.vary.file, decl->params, p, x));
    } else if (v.on == On::Target) {
      if (targets.empty()) throw ConfigError(in.vary.file, v.line, "target errors need listed targets (inline or from targets files)");
      targets_changed = true;
      const double az = drawnAzimuthRad(v, d);
      for (Target& t : targets) {
        const Eigen::Vector3d n = t.normal.normalized();
        const std::string& p = v.params.front();
        if (p == "normal_offset_m") t.position += x * n;
        else if (p == "lateral_offset_m") t.position += x * tangent(n, az);
        else if (p == "normal_error_deg") t.normal = Eigen::AngleAxisd(x * M_PI / 180.0, tangent(n, az)) * n;
      }
    }
  }
  if (targets_changed) {
    // The listed targets, as wrong as the draw says, inline (targets files too).
    XMLElement* te = root->FirstChildElement("Targets");
    for (XMLElement* c = te->FirstChildElement(); c;) {
      XMLElement* next = c->NextSiblingElement();
      const std::string n = c->Name();
      if (n == "Target" || n == "TargetsFile") te->DeleteChild(c);
      c = next;
    }
    tinyxml2::XMLNode* after = nullptr;
    for (const Target& t : targets) {
      XMLElement* e = doc.NewElement("Target");
      e->SetAttribute("id", t.id.c_str());
      e->SetAttribute("position", vec(t.position).c_str());
      e->SetAttribute("normal", vec(t.normal).c_str());
      e->SetAttribute("surface", toString(t.surface));
      if (t.surface == SurfaceType::Cylinder) {
        e->SetAttribute("radius_m", fmt::format("{}", t.radius_m).c_str());
        e->SetAttribute("axis", vec(t.axis).c_str());
      }
      after = after ? te->InsertAfterChild(after, e) : te->InsertFirstChild(e);
    }
  }

  std::string note = fmt::format(
      " Run {} of a robustness campaign: {} with the draw of seed {} (VARY file {}).\n", index,
      in.mission_path, d.seed, in.vary.file);
  for (const auto& [name, value] : d.values) note += fmt::format("       {} = {}\n", name, value);
  // (No double hyphens in an XML comment: the command itself is in draw.json.)
  note += fmt::format("     Fly it again alone: aerondt run on this file, this folder as the output, seed {} ", d.seed);
  tinyxml2::XMLComment* comment = doc.NewComment(note.c_str());
  if (doc.FirstChild() && doc.FirstChild()->ToDeclaration()) doc.InsertAfterChild(doc.FirstChild(), comment);
  else doc.InsertFirstChild(comment);
  const std::string path = (fs::path(dir) / "mission.xml").string();
  if (doc.SaveFile(path.c_str()) != tinyxml2::XML_SUCCESS) throw ConfigError(path, 0, "cannot write the run's mission");
}

RunFiles writeRunFiles(const CampaignInputs& in, const Draw& d, int index, const std::string& dir) {
  fs::create_directories(dir);
  detail::writeWorldAndVehicle(in, d, dir);
  detail::writeMission(in, d, index, dir);
  const fs::path p = fs::absolute(dir);
  return {p.string(), (p / "mission.xml").string(), (p / "world.xml").string(), (p / "vehicle.xml").string()};
}

}  // namespace aerondt::campaign
