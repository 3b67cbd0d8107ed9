#include "xml_util.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace aerondt::sim::xml {

namespace {
bool parseDoubles(const char* s, double* out, int n) {
  std::istringstream in(s);
  for (int i = 0; i < n; ++i) {
    if (!(in >> out[i]) || !std::isfinite(out[i])) return false;
  }
  std::string rest;
  return !(in >> rest);
}
}  // namespace

void Reader::fail(const tinyxml2::XMLElement* e, const std::string& what) const {
  throw ConfigError(file_, e ? e->GetLineNum() : 0,
                    (e ? std::string("<") + e->Name() + ">: " : std::string()) + what);
}

void Reader::badValue(const tinyxml2::XMLElement* e, const char* attr, const char* value,
                      const std::string& expected) const {
  fail(e, std::string("attribute '") + attr + "' = '" + (value ? value : "") + "': expected " +
              expected);
}

void Reader::allowOnly(const tinyxml2::XMLElement* e,
                       std::initializer_list<const char*> allowed) const {
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    bool ok = false;
    for (const char* n : allowed) ok = ok || std::string(n) == a->Name();
    if (!ok) {
      std::string list;
      for (const char* n : allowed) list += std::string(list.empty() ? "" : ", ") + n;
      fail(e, std::string("unknown attribute '") + a->Name() + "' (allowed: " + list + ")");
    }
  }
}

std::optional<std::string> Reader::optText(const tinyxml2::XMLElement* e, const char* attr) const {
  const char* v = e->Attribute(attr);
  if (!v) return std::nullopt;
  return std::string(v);
}

std::string Reader::text(const tinyxml2::XMLElement* e, const char* attr) const {
  const char* v = e->Attribute(attr);
  if (!v || !*v) fail(e, std::string("missing required attribute '") + attr + "'");
  return v;
}

double Reader::real(const tinyxml2::XMLElement* e, const char* attr, std::optional<double> def,
                    std::optional<double> min, std::optional<double> max) const {
  const char* v = e->Attribute(attr);
  if (!v) {
    if (def) return *def;
    fail(e, std::string("missing required attribute '") + attr + "' (a number)");
  }
  double x = 0;
  if (!parseDoubles(v, &x, 1)) badValue(e, attr, v, "a finite number");
  if ((min && x < *min) || (max && x > *max)) {
    std::ostringstream s;
    s << "a number in [" << (min ? std::to_string(*min) : "-inf") << ", "
      << (max ? std::to_string(*max) : "inf") << "]";
    badValue(e, attr, v, s.str());
  }
  return x;
}

int Reader::integer(const tinyxml2::XMLElement* e, const char* attr, std::optional<int> def) const {
  const char* v = e->Attribute(attr);
  if (!v) {
    if (def) return *def;
    fail(e, std::string("missing required attribute '") + attr + "' (an integer)");
  }
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (end == v || *end != '\0' || x < 0 || x > 100000) badValue(e, attr, v, "an integer >= 0");
  return static_cast<int>(x);
}

bool Reader::flag(const tinyxml2::XMLElement* e, const char* attr, std::optional<bool> def) const {
  const char* v = e->Attribute(attr);
  if (!v) {
    if (def) return *def;
    fail(e, std::string("missing required attribute '") + attr + "' (true/false)");
  }
  const std::string s(v);
  if (s == "true" || s == "1") return true;
  if (s == "false" || s == "0") return false;
  badValue(e, attr, v, "true or false");
}

Eigen::Vector3d Reader::vec3(const tinyxml2::XMLElement* e, const char* attr,
                             std::optional<Eigen::Vector3d> def) const {
  const char* v = e->Attribute(attr);
  if (!v) {
    if (def) return *def;
    fail(e, std::string("missing required attribute '") + attr + "' (three numbers \"x y z\")");
  }
  double x[3];
  if (!parseDoubles(v, x, 3)) badValue(e, attr, v, "three numbers \"x y z\"");
  return {x[0], x[1], x[2]};
}

Eigen::Vector3d Reader::direction(const tinyxml2::XMLElement* e, const char* attr) const {
  const Eigen::Vector3d d = vec3(e, attr);
  if (d.norm() < 1e-9) badValue(e, attr, e->Attribute(attr), "a non-zero direction");
  return d.normalized();
}

Eigen::Vector2d Reader::vec2(const tinyxml2::XMLElement* e, const char* attr,
                             std::optional<Eigen::Vector2d> def) const {
  const char* v = e->Attribute(attr);
  if (!v) {
    if (def) return *def;
    fail(e, std::string("missing required attribute '") + attr + "' (two numbers)");
  }
  double x[2];
  if (!parseDoubles(v, x, 2)) badValue(e, attr, v, "two numbers \"a b\"");
  return {x[0], x[1]};
}

void parse(tinyxml2::XMLDocument& doc, const std::string& text, const std::string& file) {
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw ConfigError(file, doc.ErrorLineNum(),
                      std::string("malformed XML: ") + (doc.ErrorStr() ? doc.ErrorStr() : "?"));
  }
}

}  // namespace aerondt::sim::xml
