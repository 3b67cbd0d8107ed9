// Creates "surface_targets" through a Registry filled by the statically
// linked plugin, as the host would, with parameters given as text.
#pragma once

#include "aerondt/interfaces/target_extractor.hpp"
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <string>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_target_extractor();

namespace aerondt::test {

inline std::unique_ptr<TargetExtractor> makeExtractor(const std::map<std::string, std::string>& given) {
  plugin::Registry reg;
  aerondt_plugin_descriptor_target_extractor()->register_components(&reg);
  const plugin::ComponentInfo* info = reg.find<TargetExtractor>("surface_targets");
  if (info == nullptr) throw std::runtime_error("surface_targets not registered");
  ParamSet p;
  for (const auto& [k, v] : given) p.setFromText(info->params, k, v);
  auto e = reg.create<TargetExtractor>("surface_targets", p);
  e->activate(ComponentContext{});
  return e;
}

inline double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace aerondt::test
