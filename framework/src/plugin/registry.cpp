#include "aerondt/plugin/registry.hpp"

#include <fmt/format.h>

namespace aerondt::plugin {

const char* toString(Kind k) {
  switch (k) {
    case Kind::MapSource: return "MapSource";
    case Kind::TargetExtractor: return "TargetExtractor";
    case Kind::ApproachPlanner: return "ApproachPlanner";
    case Kind::InteractionController: return "InteractionController";
    case Kind::Platform: return "Platform";
    case Kind::NdtSensor: return "NdtSensor";
    case Kind::MissionStep: return "MissionStep";
  }
  return "?";
}

namespace {
template <class Tuple, class F>
void forEachTable(Tuple& t, F&& f) {
  std::apply([&](auto&... table) { (f(table), ...); }, t);
}
}  // namespace

const ComponentInfo* Registry::find(Kind k, const std::string& name) const {
  const ComponentInfo* out = nullptr;
  forEachTable(tables_, [&](const auto& table) {
    auto it = table.find(name);
    if (it != table.end() && it->second.info.kind == k) out = &it->second.info;
  });
  return out;
}

std::vector<ComponentInfo> Registry::components() const {
  std::vector<ComponentInfo> out;
  forEachTable(tables_, [&](const auto& table) {
    for (const auto& [name, e] : table) out.push_back(e.info);
  });
  return out;
}

std::vector<std::string> Registry::names(Kind k) const {
  std::vector<std::string> out;
  forEachTable(tables_, [&](const auto& table) {
    for (const auto& [name, e] : table)
      if (e.info.kind == k) out.push_back(name);
  });
  return out;
}

void Registry::removePlugin(const std::string& plugin) {
  forEachTable(tables_, [&](auto& table) {
    for (auto it = table.begin(); it != table.end();) {
      it = it->second.info.plugin == plugin ? table.erase(it) : std::next(it);
    }
  });
}

ParamSet Registry::completeParams(const ComponentInfo& info, const ParamSet& given) {
  ParamSet p = ParamSet::defaults(info.params);
  for (const auto& [name, value] : given.values()) {
    bool known = false;
    for (const auto& d : info.params) known = known || d.name == name;
    if (!known) {
      throw std::runtime_error(fmt::format("{} '{}' has no parameter '{}'",
                                           toString(info.kind), info.name, name));
    }
    p.set(name, value);
  }
  for (const auto& d : info.params) {
    if (d.required && !p.has(d.name)) {
      throw std::runtime_error(fmt::format("{} '{}' needs parameter '{}' ({})",
                                           toString(info.kind), info.name, d.name, d.help));
    }
  }
  return p;
}

std::string Registry::suggest(Kind k) const {
  const auto n = names(k);
  if (n.empty()) return " (none loaded: check `aerondt plugins`)";
  std::string s = " (available:";
  for (const auto& x : n) s += " " + x;
  return s + ")";
}

}  // namespace aerondt::plugin
