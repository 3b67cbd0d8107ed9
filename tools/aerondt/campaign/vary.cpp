#include "campaign/vary.hpp"

#include "aerondt/core/error.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace aerondt::campaign {

namespace {

using tinyxml2::XMLElement;

[[noreturn]] void fail(const std::string& file, const XMLElement* e, const std::string& what) {
  throw ConfigError(file, e ? e->GetLineNum() : 0,
                    e ? "<" + std::string(e->Name()) + ">: " + what : what);
}

std::string attr(const XMLElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? std::string(v) : std::string();
}

double number(const std::string& file, const XMLElement* e, const char* name) {
  const std::string s = attr(e, name);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0' || !std::isfinite(v)) {
    fail(file, e, "attribute '" + std::string(name) + "' = '" + s + "': expected a finite number");
  }
  return v;
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string w; ss >> w;) out.push_back(w);
  return out;
}

bool isDirectional(const std::string& p) {
  return p == "lateral_offset_m" || p == "normal_error_deg" || p == "surface_lateral_offset_m" ||
         p == "surface_tilt_deg";
}

// Portable draws: the standard distributions may differ between library
// versions, the bits of mt19937_64 do not.
double unit(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
double gaussian(std::mt19937_64& g) {
  const double u1 = std::max(unit(g), 1e-300), u2 = unit(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace

const std::vector<std::string>& worldParams() {
  static const std::vector<std::string> p = {
      "gust_std_mps", "gust_time_constant_s", "turbulence_force_n", "turbulence_decay_length_m",
      "wind_x_mps", "wind_y_mps", "wind_z_mps", "surface_stiffness_npm", "surface_damping_nspm",
      "surface_friction", "ferromagnetic", "surface_normal_offset_m", "surface_lateral_offset_m",
      "surface_tilt_deg"};
  return p;
}

const std::vector<std::string>& targetParams() {
  static const std::vector<std::string> p = {"normal_offset_m", "lateral_offset_m",
                                             "normal_error_deg"};
  return p;
}

const char* toString(On on) {
  switch (on) {
    case On::Vehicle: return "vehicle";
    case On::Platform: return "platform";
    case On::World: return "world";
    case On::Target: return "target";
    case On::Controller: return "controller";
  }
  return "?";
}

double Draw::value(const std::string& column) const {
  for (const auto& [n, v] : values)
    if (n == column) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

VarySpec parseVary(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw ConfigError(source, doc.ErrorLineNum(), std::string("XML: ") + doc.ErrorStr());
  }
  const XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "Vary") fail(source, root, "root element must be <Vary>");
  VarySpec spec;
  spec.file = source;
  spec.name = attr(root, "name");
  for (const auto* a = root->FirstAttribute(); a; a = a->Next()) {
    if (std::string(a->Name()) != "name") fail(source, root, "unknown attribute '" + std::string(a->Name()) + "'");
  }
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string kind = e->Name();
    if (kind != "Draw" && kind != "Set") fail(source, e, "unknown element (expected <Draw> or <Set>)");
    const bool draw = kind == "Draw";
    static const std::vector<std::string> draw_attrs = {
        "name", "on", "param", "mode", "dist", "min", "max", "mean", "std", "probability"};
    static const std::vector<std::string> set_attrs = {"on", "param", "value"};
    const auto& allowed = draw ? draw_attrs : set_attrs;
    for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
      if (std::find(allowed.begin(), allowed.end(), a->Name()) == allowed.end()) {
        std::string list;
        for (const auto& s : allowed) list += (list.empty() ? "" : ", ") + s;
        fail(source, e, "unknown attribute '" + std::string(a->Name()) + "' (expected " + list + ")");
      }
    }
    Variation v;
    v.line = e->GetLineNum();
    const std::string on = attr(e, "on");
    if (on == "vehicle") v.on = On::Vehicle;
    else if (on == "platform") v.on = On::Platform;
    else if (on == "world") v.on = On::World;
    else if (on == "target") v.on = On::Target;
    else if (on == "controller") v.on = On::Controller;
    else fail(source, e, "attribute 'on' = '" + on + "': expected vehicle, platform, world, target or controller");
    v.params = words(attr(e, "param"));
    if (v.params.empty()) fail(source, e, "attribute 'param' is required (one or more names)");
    const std::vector<std::string>* vocab = v.on == On::World   ? &worldParams()
                                            : v.on == On::Target ? &targetParams()
                                                                 : nullptr;
    for (const auto& p : v.params) {
      if (vocab && std::find(vocab->begin(), vocab->end(), p) == vocab->end()) {
        std::string list;
        for (const auto& s : *vocab) list += (list.empty() ? "" : ", ") + s;
        fail(source, e, "on=\"" + on + "\": unknown param '" + p + "' (expected " + list + ")");
      }
      if (isDirectional(p)) v.directional = true;
    }
    if (v.directional && v.params.size() != 1) {
      fail(source, e, "a lateral offset or a tilt is drawn with its own direction: one param only");
    }
    if (!draw) {
      v.dist = Dist::Fixed;
      v.text = attr(e, "value");
      if (v.text.empty()) fail(source, e, "attribute 'value' is required");
      char* end = nullptr;
      v.a = std::strtod(v.text.c_str(), &end);
      if (end == v.text.c_str() || *end != '\0') v.a = std::numeric_limits<double>::quiet_NaN();
      if ((v.on == On::World || v.on == On::Target || v.on == On::Vehicle) && !std::isfinite(v.a)) {
        fail(source, e, "attribute 'value' = '" + v.text + "': expected a number");
      }
      spec.items.push_back(v);
      continue;
    }
    v.name = attr(e, "name");
    if (v.name.empty()) fail(source, e, "attribute 'name' is required (the campaign.csv column)");
    for (const char c : v.name) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
        fail(source, e, "attribute 'name' = '" + v.name + "': letters, digits and '_' only");
      }
    }
    for (const auto& other : spec.items) {
      if (other.name == v.name) fail(source, e, "duplicate name '" + v.name + "'");
    }
    const std::string mode = e->Attribute("mode") ? attr(e, "mode") : "set";
    if (mode == "set") v.mode = Mode::Set;
    else if (mode == "scale") v.mode = Mode::Scale;
    else if (mode == "add") v.mode = Mode::Add;
    else fail(source, e, "attribute 'mode' = '" + mode + "': expected set, scale or add");
    const std::string dist = attr(e, "dist");
    if (dist == "uniform") {
      v.dist = Dist::Uniform;
      v.a = number(source, e, "min");
      v.b = number(source, e, "max");
      if (!(v.a <= v.b)) fail(source, e, "min must not exceed max");
    } else if (dist == "normal") {
      v.dist = Dist::Normal;
      v.a = number(source, e, "mean");
      v.b = number(source, e, "std");
      if (!(v.b >= 0)) fail(source, e, "std must be >= 0");
      if (e->Attribute("min")) v.clamp_min = number(source, e, "min");
      if (e->Attribute("max")) v.clamp_max = number(source, e, "max");
    } else if (dist == "flag") {
      v.dist = Dist::Flag;
      v.probability = number(source, e, "probability");
      if (!(v.probability >= 0 && v.probability <= 1)) fail(source, e, "probability must be in 0..1");
      if (v.mode != Mode::Set) fail(source, e, "a flag is set (0 or 1), not scaled or added");
    } else {
      fail(source, e, "attribute 'dist' = '" + dist + "': expected uniform, normal or flag");
    }
    if (v.directional && v.mode != Mode::Set) {
      fail(source, e, "offsets and tilts are drawn as values (mode=\"set\")");
    }
    spec.items.push_back(v);
  }
  return spec;
}

VarySpec loadVaryFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "cannot open the VARY file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseVary(ss.str(), path);
}

std::vector<std::string> drawColumns(const VarySpec& spec) {
  std::vector<std::string> c;
  for (const auto& v : spec.items) {
    if (v.dist == Dist::Fixed) continue;
    c.push_back(v.name);
    if (v.directional) c.push_back(v.name + "_azimuth_deg");
  }
  return c;
}

Draw drawRun(const VarySpec& spec, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  Draw d;
  d.seed = seed;
  for (const auto& v : spec.items) {
    double x = v.a;
    switch (v.dist) {
      case Dist::Fixed: continue;
      case Dist::Uniform: x = v.a + (v.b - v.a) * unit(g); break;
      case Dist::Normal: x = std::clamp(v.a + v.b * gaussian(g), v.clamp_min, v.clamp_max); break;
      case Dist::Flag: x = unit(g) < v.probability ? 1.0 : 0.0; break;
    }
    d.values.emplace_back(v.name, x);
    if (v.directional) d.values.emplace_back(v.name + "_azimuth_deg", 360.0 * unit(g));
  }
  return d;
}

}  // namespace aerondt::campaign
