#include "aerondt/core/params.hpp"
#include "aerondt/core/param_bindings.hpp"
#include "aerondt/core/error.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace aerondt {

const char* toString(ParamType t) {
  switch (t) {
    case ParamType::Double: return "double";
    case ParamType::Int: return "int";
    case ParamType::Bool: return "bool";
    case ParamType::String: return "string";
    case ParamType::Vec3: return "vec3";
  }
  return "?";
}

ParamDecl ParamDecl::real(std::string name, double def, std::string unit, std::string help,
                          std::optional<double> min, std::optional<double> max) {
  ParamDecl d;
  d.name = std::move(name);
  d.type = ParamType::Double;
  d.default_value = def;
  d.unit = std::move(unit);
  d.help = std::move(help);
  d.min = min;
  d.max = max;
  return d;
}

// The other builders: a real's fields with another type and default.
ParamDecl ParamDecl::integer(std::string name, std::int64_t def, std::string help,
                             std::optional<double> min, std::optional<double> max) {
  ParamDecl d = real(std::move(name), 0.0, "", std::move(help), min, max);
  d.type = ParamType::Int;
  d.default_value = def;
  return d;
}

ParamDecl ParamDecl::flag(std::string name, bool def, std::string help) {
  ParamDecl d = real(std::move(name), 0.0, "", std::move(help));
  d.type = ParamType::Bool;
  d.default_value = def;
  return d;
}

ParamDecl ParamDecl::text(std::string name, std::string def, std::string help,
                          std::vector<std::string> choices) {
  ParamDecl d = real(std::move(name), 0.0, "", std::move(help));
  d.type = ParamType::String;
  d.default_value = std::move(def);
  d.choices = std::move(choices);
  return d;
}

ParamDecl ParamDecl::vec3(std::string name, Eigen::Vector3d def, std::string unit,
                          std::string help, std::optional<double> min,
                          std::optional<double> max) {
  ParamDecl d = real(std::move(name), 0.0, std::move(unit), std::move(help), min, max);
  d.type = ParamType::Vec3;
  d.default_value = def;
  return d;
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool parseDouble(std::string_view s, double& out) {
  s = trim(s);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

std::string rangeText(const ParamDecl& d) {
  if (d.min && d.max) return fmt::format(" in [{}, {}]", *d.min, *d.max);
  if (d.min) return fmt::format(" >= {}", *d.min);
  if (d.max) return fmt::format(" <= {}", *d.max);
  return "";
}

void checkRange(const ParamDecl& d, double v, std::string_view text) {
  if ((d.min && v < *d.min) || (d.max && v > *d.max)) {
    throw std::invalid_argument(fmt::format("'{}' = '{}' is out of range: expected {}{}{}",
                                            d.name, text, toString(d.type), rangeText(d),
                                            d.unit.empty() ? "" : " " + d.unit));
  }
}

}  // namespace

ParamValue parseParam(const ParamDecl& d, std::string_view text) {
  const auto bad = [&](const char* expected) {
    return std::invalid_argument(
        fmt::format("'{}' = '{}' is not {}{}", d.name, text, expected, rangeText(d)));
  };
  switch (d.type) {
    case ParamType::Double: {
      double v = 0;
      if (!parseDouble(text, v)) throw bad("a finite number");
      checkRange(d, v, text);
      return v;
    }
    case ParamType::Int: {
      const std::string_view s = trim(text);
      std::int64_t v = 0;
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (s.empty() || ec != std::errc() || p != s.data() + s.size()) throw bad("an integer");
      checkRange(d, static_cast<double>(v), text);
      return v;
    }
    case ParamType::Bool: {
      const std::string_view s = trim(text);
      if (s == "true" || s == "1" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "0" || s == "no" || s == "off") return false;
      throw bad("a boolean (true|false)");
    }
    case ParamType::String: {
      std::string s(trim(text));
      if (!d.choices.empty()) {
        for (const auto& c : d.choices)
          if (c == s) return s;
        detail::throwParamNotAChoice(d, std::string(text));
      }
      return s;
    }
    case ParamType::Vec3: {
      std::string s(trim(text));
      for (char& c : s)
        if (c == ',') c = ' ';
      std::istringstream in(s);
      std::string a, b, c, extra;
      in >> a >> b >> c >> extra;
      Eigen::Vector3d v;
      if (!parseDouble(a, v.x()) || !parseDouble(b, v.y()) || !parseDouble(c, v.z()) ||
          !extra.empty()) {
        throw bad("three numbers \"x y z\"");
      }
      for (int i = 0; i < 3; ++i) checkRange(d, v[i], text);
      return v;
    }
  }
  throw bad("valid");
}

std::string formatParam(const ParamValue& v) {
  struct V {
    std::string operator()(double x) const { return fmt::format("{}", x); }
    std::string operator()(std::int64_t x) const { return std::to_string(x); }
    std::string operator()(bool x) const { return x ? "true" : "false"; }
    std::string operator()(const std::string& x) const { return x; }
    std::string operator()(const Eigen::Vector3d& x) const {
      return fmt::format("{} {} {}", x.x(), x.y(), x.z());
    }
  };
  return std::visit(V{}, v);
}

ParamSet ParamSet::defaults(const std::vector<ParamDecl>& decls) {
  ParamSet p;
  for (const auto& d : decls)
    if (!d.required) p.set(d.name, d.default_value);
  return p;
}

namespace {
template <class T>
const T& getAs(const std::map<std::string, ParamValue>& m, const std::string& name,
               const char* type) {
  auto it = m.find(name);
  if (it == m.end()) throw std::out_of_range("parameter '" + name + "' is not set");
  const T* v = std::get_if<T>(&it->second);
  AERONDT_THROW_UNLESS(v != nullptr, "parameter", name, "is not a", type);
  return *v;
}
}  // namespace

double ParamSet::real(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) {
    if (const auto* i = std::get_if<std::int64_t>(&it->second)) return static_cast<double>(*i);
  }
  return getAs<double>(values_, name, "double");
}
std::int64_t ParamSet::integer(const std::string& name) const {
  return getAs<std::int64_t>(values_, name, "int");
}
bool ParamSet::flag(const std::string& name) const { return getAs<bool>(values_, name, "bool"); }
const std::string& ParamSet::text(const std::string& name) const {
  return getAs<std::string>(values_, name, "string");
}
Eigen::Vector3d ParamSet::vec3(const std::string& name) const {
  return getAs<Eigen::Vector3d>(values_, name, "vec3");
}

namespace {
const ParamDecl* findDecl(const std::vector<ParamDecl>& decls, const std::string& name) {
  for (const auto& d : decls)
    if (d.name == name) return &d;
  return nullptr;
}

[[noreturn]] void throwUnknownParam(const std::vector<ParamDecl>& decls, const std::string& name) {
  std::string known;
  for (const auto& d : decls) known += (known.empty() ? "" : ", ") + d.name;
  throw std::invalid_argument(fmt::format("unknown parameter '{}' (known: {})", name,
                                          known.empty() ? "none" : known));
}
}  // namespace

void ParamSet::setFromText(const std::vector<ParamDecl>& decls, const std::string& name,
                           std::string_view text) {
  if (const ParamDecl* d = findDecl(decls, name)) {
    set(name, parseParam(*d, text));
    return;
  }
  throwUnknownParam(decls, name);
}

namespace detail {

void checkNewParamName(const std::vector<ParamDecl>& decls, const std::string& name) {
  if (findDecl(decls, name) != nullptr)
    throw std::logic_error(fmt::format("parameter '{}' is declared twice", name));
}

ParamSet completeParamSet(const std::vector<ParamDecl>& decls, const ParamSet& given) {
  ParamSet all = ParamSet::defaults(decls);
  for (const auto& [name, value] : given.values()) {
    if (findDecl(decls, name) == nullptr) throwUnknownParam(decls, name);
    all.set(name, value);
  }
  for (const auto& d : decls) {
    if (d.required && !all.has(d.name))
      throw std::invalid_argument(fmt::format("parameter '{}' is required ({})", d.name, d.help));
  }
  return all;
}

void throwParamDoesNotFit(const std::string& name, std::int64_t value) {
  throw std::invalid_argument(
      fmt::format("parameter '{}' = {} is out of range of the field it sets", name, value));
}

void throwParamNotAChoice(const ParamDecl& decl, const std::string& value) {
  std::string all;
  for (const auto& c : decl.choices) all += (all.empty() ? "" : "|") + c;
  throw std::invalid_argument(
      fmt::format("'{}' = '{}' is not one of {}", decl.name, value, all));
}

}  // namespace detail

}  // namespace aerondt
