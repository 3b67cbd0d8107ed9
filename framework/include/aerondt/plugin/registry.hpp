// Registry of components by kind and name. A plugin's register function adds
// factories to it; the host creates components from it after validating the
// parameters against each component's declaration.
#pragma once

#include "aerondt/core/params.hpp"
#include "aerondt/interfaces/approach_planner.hpp"
#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/interfaces/map_source.hpp"
#include "aerondt/interfaces/mission_step.hpp"
#include "aerondt/interfaces/ndt_sensor.hpp"
#include "aerondt/interfaces/platform.hpp"
#include "aerondt/interfaces/target_extractor.hpp"

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace aerondt::plugin {

enum class Kind {
  MapSource,
  TargetExtractor,
  ApproachPlanner,
  InteractionController,
  Platform,
  NdtSensor,
  MissionStep
};
[[nodiscard]] const char* toString(Kind k);

template <class I> struct KindOf;
template <> struct KindOf<MapSource> { static constexpr Kind value = Kind::MapSource; };
template <> struct KindOf<TargetExtractor> { static constexpr Kind value = Kind::TargetExtractor; };
template <> struct KindOf<ApproachPlanner> { static constexpr Kind value = Kind::ApproachPlanner; };
template <> struct KindOf<InteractionController> {
  static constexpr Kind value = Kind::InteractionController;
};
template <> struct KindOf<Platform> { static constexpr Kind value = Kind::Platform; };
template <> struct KindOf<NdtSensor> { static constexpr Kind value = Kind::NdtSensor; };
template <> struct KindOf<MissionStep> { static constexpr Kind value = Kind::MissionStep; };

struct ComponentInfo {
  Kind kind = Kind::Platform;
  std::string name;               ///< unique per kind; for steps: the XML element
  std::string help;
  std::vector<ParamDecl> params;
  std::string plugin;             ///< filled by the host: plugin name
  std::string library;            ///< filled by the host: file it came from
};

template <class I>
using Factory = std::function<std::unique_ptr<I>(const ParamSet&)>;

class Registry {
 public:
  template <class I>
  void add(std::string name, std::string help, std::vector<ParamDecl> params, Factory<I> make) {
    ComponentInfo info{KindOf<I>::value, std::move(name), std::move(help), std::move(params),
                       current_plugin_, current_library_};
    auto& t = table<I>();
    if (t.count(info.name) != 0) {
      throw std::runtime_error(std::string("duplicate ") + toString(info.kind) + " component '" +
                               info.name + "' (already provided by plugin '" +
                               t.at(info.name).info.plugin + "')");
    }
    const std::string key = info.name;
    t.emplace(key, Entry<I>{std::move(info), std::move(make)});
  }

  [[nodiscard]] const ComponentInfo* find(Kind k, const std::string& name) const;

  template <class I>
  [[nodiscard]] const ComponentInfo* find(const std::string& name) const {
    const auto& t = table<I>();
    auto it = t.find(name);
    return it == t.end() ? nullptr : &it->second.info;
  }

  /// Creates a component: params completed with defaults and checked against
  /// the declaration. Throws std::runtime_error naming the component.
  template <class I>
  [[nodiscard]] std::unique_ptr<I> create(const std::string& name, const ParamSet& given) const {
    const auto& t = table<I>();
    auto it = t.find(name);
    if (it == t.end()) {
      throw std::runtime_error(std::string("no ") + toString(KindOf<I>::value) + " named '" +
                               name + "'" + suggest(KindOf<I>::value));
    }
    ParamSet p = completeParams(it->second.info, given);
    return it->second.make(p);
  }

  [[nodiscard]] std::vector<ComponentInfo> components() const;
  [[nodiscard]] std::vector<std::string> names(Kind k) const;

  /// Host use: stamps which plugin/library registers next.
  void setOrigin(std::string plugin, std::string library) {
    current_plugin_ = std::move(plugin);
    current_library_ = std::move(library);
  }
  /// Host use: removes everything a plugin registered (rollback on failure).
  void removePlugin(const std::string& plugin);

 private:
  template <class I> struct Entry {
    ComponentInfo info;
    Factory<I> make;
  };
  template <class I> using Table = std::map<std::string, Entry<I>>;

  template <class I> Table<I>& table() { return std::get<Table<I>>(tables_); }
  template <class I> const Table<I>& table() const { return std::get<Table<I>>(tables_); }

  static ParamSet completeParams(const ComponentInfo& info, const ParamSet& given);
  [[nodiscard]] std::string suggest(Kind k) const;

  std::tuple<Table<MapSource>, Table<TargetExtractor>, Table<ApproachPlanner>,
             Table<InteractionController>, Table<Platform>, Table<NdtSensor>, Table<MissionStep>>
      tables_;
  std::string current_plugin_ = "<static>";
  std::string current_library_ = "<static>";
};

}  // namespace aerondt::plugin
