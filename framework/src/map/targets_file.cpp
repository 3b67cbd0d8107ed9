// The targets file (format in aerondt/map/targets_file.hpp): read with every
// error naming file, line, element, attribute and value; written atomically
// so a mission never reads a half-written file.
#include "aerondt/map/targets_file.hpp"

#include "aerondt/core/error.hpp"

#include <tinyxml2.h>
#include <unistd.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace aerondt {
namespace {

constexpr const char* kVersion = "1";

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  std::vector<Target> read() {
    tinyxml2::XMLDocument doc;
    const tinyxml2::XMLError rc = doc.LoadFile(path_.c_str());
    if (rc == tinyxml2::XML_ERROR_FILE_NOT_FOUND || rc == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED) {
      throw ConfigError(path_, 0, "cannot open targets file");
    }
    if (rc != tinyxml2::XML_SUCCESS) {
      throw ConfigError(path_, doc.ErrorLineNum(),
                        std::string("malformed XML: ") + doc.ErrorStr());
    }
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (root == nullptr) throw ConfigError(path_, 0, "empty targets file");
    if (std::string_view(root->Name()) != "targets") {
      throw fail(root, std::string("root element is <") + root->Name() + ">, expected <targets>");
    }
    checkAttributes(root, {"version", "source", "frame", "source_offset", "T_map_source"});
    if (const char* v = root->Attribute("version"); v != nullptr && std::string_view(v) != kVersion) {
      throw fail(root, std::string("<targets> version=\"") + v + "\" is not supported (expected \"" +
                           kVersion + "\")");
    }
    if (const char* f = root->Attribute("frame"); f != nullptr && std::string_view(f) != "world") {
      throw fail(root, std::string("<targets> frame=\"") + f + "\" is not supported (expected \"world\")");
    }

    std::vector<Target> out;
    std::set<std::string> ids;
    for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      if (std::string_view(e->Name()) != "target") {
        throw fail(e, std::string("unknown element <") + e->Name() + "> in <targets> (expected <target>)");
      }
      Target t = readTarget(e);
      if (!ids.insert(t.id).second) {
        throw fail(e, "<target> id=\"" + t.id + "\" is used more than once");
      }
      out.push_back(std::move(t));
    }
    return out;
  }

 private:
  ConfigError fail(const tinyxml2::XMLElement* e, const std::string& what) const {
    return ConfigError(path_, e->GetLineNum(), what);
  }

  void checkAttributes(const tinyxml2::XMLElement* e, std::initializer_list<std::string_view> known) const {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      bool ok = false;
      for (auto k : known) ok = ok || (k == a->Name());
      if (!ok) {
        std::string list;
        for (auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        throw fail(e, std::string("<") + e->Name() + "> has unknown attribute " + a->Name() + "=\"" +
                          a->Value() + "\" (known: " + list + ")");
      }
    }
  }

  static bool parseNumber(std::string_view s, double& v) {
    const char* first = s.data();
    const char* last = s.data() + s.size();
    if (first != last && *first == '+') ++first;
    auto [p, ec] = std::from_chars(first, last, v);
    return ec == std::errc() && p == last && std::isfinite(v);
  }

  /// Splits on whitespace and commas.
  static std::vector<std::string_view> split(std::string_view s) {
    std::vector<std::string_view> parts;
    std::size_t i = 0;
    auto sep = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ','; };
    while (i < s.size()) {
      while (i < s.size() && sep(s[i])) ++i;
      std::size_t j = i;
      while (j < s.size() && !sep(s[j])) ++j;
      if (j > i) parts.push_back(s.substr(i, j - i));
      i = j;
    }
    return parts;
  }

  const char* required(const tinyxml2::XMLElement* e, const char* name) const {
    const char* v = e->Attribute(name);
    if (v == nullptr) {
      throw fail(e, std::string("<") + e->Name() + "> is missing attribute " + name);
    }
    return v;
  }

  double number(const tinyxml2::XMLElement* e, const char* name, const char* text) const {
    double v = 0;
    const auto parts = split(text);
    if (parts.size() != 1 || !parseNumber(parts[0], v)) {
      throw fail(e, std::string("<") + e->Name() + "> " + name + "=\"" + text +
                        "\" is not a finite number");
    }
    return v;
  }

  Eigen::Vector3d vec3(const tinyxml2::XMLElement* e, const char* name, const char* text) const {
    const auto parts = split(text);
    Eigen::Vector3d v;
    bool ok = parts.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) ok = parseNumber(parts[i], v[static_cast<Eigen::Index>(i)]);
    if (!ok) {
      throw fail(e, std::string("<") + e->Name() + "> " + name + "=\"" + text +
                        "\" is not three finite numbers \"x y z\"");
    }
    return v;
  }

  Eigen::Vector3d unitVec3(const tinyxml2::XMLElement* e, const char* name, const char* text) const {
    Eigen::Vector3d v = vec3(e, name, text);
    if (v.norm() < 1e-9) {
      throw fail(e, std::string("<") + e->Name() + "> " + name + "=\"" + text +
                        "\" is a zero vector (a direction is needed)");
    }
    return v.normalized();
  }

  Target readTarget(const tinyxml2::XMLElement* e) const {
    checkAttributes(e, {"id", "position", "normal", "surface", "radius_m", "axis", "source"});
    Target t;
    t.id = required(e, "id");
    if (t.id.empty()) throw fail(e, "<target> id=\"\" is empty");
    t.position = vec3(e, "position", required(e, "position"));
    t.normal = unitVec3(e, "normal", required(e, "normal"));
    t.source = "file";
    if (const char* s = e->Attribute("source")) {
      if (std::string_view(s).empty()) throw fail(e, "<target> source=\"\" is empty");
      t.source = s;
    }
    if (const char* s = e->Attribute("surface")) {
      const std::string_view sv(s);
      if (sv == "plane") t.surface = SurfaceType::Plane;
      else if (sv == "cylinder") t.surface = SurfaceType::Cylinder;
      else if (sv == "unknown") t.surface = SurfaceType::Unknown;
      else throw fail(e, std::string("<target> surface=\"") + s + "\" is not one of plane, cylinder, unknown");
    }
    const char* radius = e->Attribute("radius_m");
    const char* axis = e->Attribute("axis");
    if (t.surface == SurfaceType::Cylinder) {
      t.radius_m = number(e, "radius_m", required(e, "radius_m"));
      if (t.radius_m <= 0) {
        throw fail(e, std::string("<target> radius_m=\"") + radius + "\" must be > 0 for a cylinder");
      }
      t.axis = unitVec3(e, "axis", required(e, "axis"));
    } else if (radius != nullptr || axis != nullptr) {
      throw fail(e, std::string("<target> id=\"") + t.id + "\" has " + (radius ? "radius_m" : "axis") +
                        " but surface is not \"cylinder\"");
    }
    for (const tinyxml2::XMLElement* m = e->FirstChildElement(); m != nullptr; m = m->NextSiblingElement()) {
      if (std::string_view(m->Name()) != "meta") {
        throw fail(m, std::string("unknown element <") + m->Name() + "> in <target> (expected <meta>)");
      }
      checkAttributes(m, {"key", "value"});
      const std::string key = required(m, "key");
      if (key.empty()) throw fail(m, "<meta> key=\"\" is empty");
      if (!t.metadata.emplace(key, required(m, "value")).second) {
        throw fail(m, "<meta> key=\"" + key + "\" appears twice in target " + t.id);
      }
    }
    return t;
  }

  std::string path_;
};

/// Shortest text that reads back to the same double.
std::string num(double v) {
  std::array<char, 32> buf{};
  auto [p, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec != std::errc()) return "nan";
  return std::string(buf.data(), p);
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

}  // namespace

std::vector<Target> readTargetsFile(const std::string& path) { return Reader(path).read(); }

void writeTargetsFile(const std::string& path, const std::vector<Target>& targets,
                      const std::string& source) {
  writeTargetsFile(path, targets, source, Eigen::Vector3d::Zero(), Eigen::Matrix4d::Identity());
}

void writeTargetsFile(const std::string& path, const std::vector<Target>& targets,
                      const std::string& source, const Eigen::Vector3d& source_offset,
                      const Eigen::Matrix4d& T_map_source) {
  std::set<std::string> ids;
  for (const Target& t : targets) {
    AERONDT_THROW_UNLESS(!t.id.empty(), "writeTargetsFile: a target has an empty id");
    AERONDT_THROW_UNLESS(ids.insert(t.id).second, "writeTargetsFile: duplicate target id", t.id);
    AERONDT_THROW_UNLESS(t.position.allFinite() && t.normal.allFinite() && t.normal.norm() >= 1e-9,
                         "writeTargetsFile: target", t.id, "position", t.position.transpose(),
                         "normal", t.normal.transpose());
  }

  tinyxml2::XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  tinyxml2::XMLElement* root = doc.NewElement("targets");
  root->SetAttribute("version", kVersion);
  root->SetAttribute("source", source.c_str());
  root->SetAttribute("frame", "world");
  if (!source_offset.isZero(0.0) || !T_map_source.isIdentity(0.0)) {
    // Full precision: a UTM offset needs more digits than a position.
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", source_offset.x(), source_offset.y(),
                  source_offset.z());
    root->SetAttribute("source_offset", buf);
    std::string m;
    for (int k = 0; k < 16; ++k) {
      std::snprintf(buf, sizeof buf, "%s%.17g", k ? " " : "", T_map_source(k / 4, k % 4));
      m += buf;
    }
    root->SetAttribute("T_map_source", m.c_str());
  }
  doc.InsertEndChild(root);
  for (const Target& t : targets) {
    tinyxml2::XMLElement* e = doc.NewElement("target");
    e->SetAttribute("id", t.id.c_str());
    e->SetAttribute("position", vec(t.position).c_str());
    e->SetAttribute("normal", vec(t.normal.normalized()).c_str());
    e->SetAttribute("surface", toString(t.surface));
    if (t.surface == SurfaceType::Cylinder) {
      e->SetAttribute("radius_m", num(t.radius_m).c_str());
      const Eigen::Vector3d axis = t.axis.norm() > 1e-9 ? t.axis.normalized() : Eigen::Vector3d::UnitZ();
      e->SetAttribute("axis", vec(axis).c_str());
    }
    e->SetAttribute("source", t.source.c_str());
    for (const auto& [k, v] : t.metadata) {
      tinyxml2::XMLElement* m = doc.NewElement("meta");
      m->SetAttribute("key", k.c_str());
      m->SetAttribute("value", v.c_str());
      e->InsertEndChild(m);
    }
    root->InsertEndChild(e);
  }

  // Temp file in the same directory, flushed to disk, then renamed over the
  // target: readers see the old file or the new one, never a partial one.
  namespace fs = std::filesystem;
  const fs::path final_path(path);
  const fs::path tmp = final_path.string() + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error("cannot write targets file " + tmp.string());
  const bool saved = doc.SaveFile(f) == tinyxml2::XML_SUCCESS;
  const bool flushed = saved && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  std::error_code ec;
  if (!saved || !flushed || !closed) {
    fs::remove(tmp, ec);
    throw std::runtime_error("failed writing targets file " + tmp.string());
  }
  fs::rename(tmp, final_path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path + ": " + ec.message());
  }
}

}  // namespace aerondt
