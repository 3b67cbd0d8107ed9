// Parameters declared once: ParamBindings<Config> ties each ParamDecl to the
// field of Config it fills (as OMPL's declareParam ties a name to its
// setter), so one list gives both the declarations a mission is validated
// against and the code that reads a ParamSet into the config. A name is
// written in one place, so a misspelled name cannot reach run time.
//
//   struct Gains { double k = 1; PdConfig pd; unsigned window = 5; Mode mode{}; };
//   ParamBindings<Gains> gainParams() {
//     ParamBindings<Gains> b;
//     b.real("k", &Gains::k, 1.0, "1/s", "position gain", 0.0, 100.0)
//         .real("k_yaw", [](Gains& g) -> auto& { return g.pd.k_yaw; }, 3.0, "1/s", "yaw gain")
//         .integer("window", &Gains::window, 5, "readings averaged", 1, 64)
//         .choice("mode", &Gains::mode, "fast", "speed",
//                 {{"fast", Mode::Fast}, {"slow", Mode::Slow}});
//     return b;
//   }
//   registry.add<I>("gains", "help", gainParams().declarations(),
//                   [](const ParamSet& p) { return make(gainParams().read(p)); });
//
// A target is a data member pointer (&Config::field), a callable returning a
// reference to the field (nested fields), or a setter callable(Config&, value).
// A field may have another type than the parameter: any integral type for an
// integer (checked: a value that does not fit throws), float for a real, an
// Eigen 3-vector of any scalar for a vec3, an enum for a choice. Values derived
// from several parameters belong in a small step after apply()/read().
#pragma once

#include "aerondt/core/params.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace aerondt {

namespace detail {

// Non-template parts (params.cpp): the messages match ParamSet's own.
/// Throws std::logic_error if `decls` already declares `name` (a programming error).
void checkNewParamName(const std::vector<ParamDecl>& decls, const std::string& name);
/// `given` completed with the defaults of `decls`; throws std::invalid_argument
/// for a name `decls` does not declare and for a required one that is missing.
[[nodiscard]] ParamSet completeParamSet(const std::vector<ParamDecl>& decls, const ParamSet& given);
[[noreturn]] void throwParamDoesNotFit(const std::string& name, std::int64_t value);
[[noreturn]] void throwParamNotAChoice(const ParamDecl& decl, const std::string& value);

template <class Config, class Target>
using BoundField = std::remove_cvref_t<std::invoke_result_t<const Target&, Config&>>;

template <class Field, class V>
void assignParam(Field& field, const V& v, const std::string& name) {
  if constexpr (std::is_same_v<Field, V>) {
    field = v;
  } else if constexpr (std::is_same_v<V, std::int64_t> && std::is_integral_v<Field> &&
                       !std::is_same_v<Field, bool>) {
    if (!std::in_range<Field>(v)) throwParamDoesNotFit(name, v);
    field = static_cast<Field>(v);
  } else if constexpr (std::is_same_v<V, double> && std::is_floating_point_v<Field>) {
    field = static_cast<Field>(v);
  } else if constexpr (std::is_same_v<V, Eigen::Vector3d>) {
    field = v.template cast<typename Field::Scalar>();
  } else {
    static_assert(std::is_same_v<Field, V>, "the bound field cannot hold this parameter type");
  }
}

/// Writes `v` through `target`: a setter(Config&, value), else the field it refers to.
template <class Config, class Target, class V>
void setThrough(const Target& target, Config& c, const V& v, const std::string& name) {
  if constexpr (std::is_invocable_v<const Target&, Config&, const V&>) {
    std::invoke(target, c, v);
  } else {
    assignParam(std::invoke(target, c), v, name);
  }
}

}  // namespace detail

template <class Config>
class ParamBindings {
 public:
  template <class Target>
  ParamBindings& real(std::string name, Target target, double def, std::string unit,
                      std::string help, std::optional<double> min = {},
                      std::optional<double> max = {}) {
    return bind(ParamDecl::real(std::move(name), def, std::move(unit), std::move(help), min, max),
                std::move(target), &ParamSet::real);
  }
  template <class Target>
  ParamBindings& integer(std::string name, Target target, std::int64_t def, std::string help,
                         std::optional<double> min = {}, std::optional<double> max = {}) {
    return bind(ParamDecl::integer(std::move(name), def, std::move(help), min, max),
                std::move(target), &ParamSet::integer);
  }
  template <class Target>
  ParamBindings& flag(std::string name, Target target, bool def, std::string help) {
    return bind(ParamDecl::flag(std::move(name), def, std::move(help)), std::move(target),
                &ParamSet::flag);
  }
  template <class Target>
  ParamBindings& text(std::string name, Target target, std::string def, std::string help,
                      std::vector<std::string> choices = {}) {
    return bind(
        ParamDecl::text(std::move(name), std::move(def), std::move(help), std::move(choices)),
        std::move(target), &ParamSet::text);
  }
  template <class Target>
  ParamBindings& vec3(std::string name, Target target, Eigen::Vector3d def, std::string unit,
                      std::string help, std::optional<double> min = {},
                      std::optional<double> max = {}) {
    return bind(ParamDecl::vec3(std::move(name), def, std::move(unit), std::move(help), min, max),
                std::move(target), &ParamSet::vec3);
  }
  /// A string parameter whose choices are the names of `mapping`, stored as the
  /// value each name maps to (an enum): declared as text with those choices.
  template <class Target>
  ParamBindings& choice(
      std::string name, Target target, std::string def, std::string help,
      std::vector<std::pair<std::string, detail::BoundField<Config, Target>>> mapping) {
    std::vector<std::string> names;
    for (const auto& m : mapping) names.push_back(m.first);
    ParamDecl d = ParamDecl::text(std::move(name), std::move(def), std::move(help), names);
    if (!isChoice(d, std::get<std::string>(d.default_value))) {
      throw std::logic_error("parameter '" + d.name + "': default '" +
                             std::get<std::string>(d.default_value) + "' is not a choice");
    }
    return add(std::move(d), [t = std::move(target), map = std::move(mapping)](
                                 const ParamDecl& decl, const ParamSet& p, Config& c) {
      const std::string& v = p.text(decl.name);
      for (const auto& [key, value] : map) {
        if (key == v) return detail::assignParam(std::invoke(t, c), value, decl.name);
      }
      detail::throwParamNotAChoice(decl, v);
    });
  }
  /// Marks the parameter bound last as required: it has no default and must be given.
  ParamBindings& required() {
    if (!decls_.empty()) decls_.back().required = true;
    return *this;
  }

  [[nodiscard]] const std::vector<ParamDecl>& declarations() const { return decls_; }

  /// Fills the bound fields of `c` from `p`; a parameter `p` does not hold takes
  /// its declared default. Throws std::invalid_argument for a name that is not
  /// declared here, a missing required parameter or a value of the wrong type.
  /// Ranges and choices are checked where text is parsed (ParamSet::setFromText).
  void apply(const ParamSet& p, Config& c) const {
    const ParamSet all = detail::completeParamSet(decls_, p);
    for (std::size_t i = 0; i < decls_.size(); ++i) fills_[i](decls_[i], all, c);
  }
  /// A default-constructed Config with apply(p) done.
  [[nodiscard]] Config read(const ParamSet& p) const {
    Config c{};
    apply(p, c);
    return c;
  }

 private:
  using Fill = std::function<void(const ParamDecl&, const ParamSet&, Config&)>;

  template <class Target, class Get>
  ParamBindings& bind(ParamDecl d, Target target, Get get) {
    return add(std::move(d), [t = std::move(target), get](const ParamDecl& decl,
                                                          const ParamSet& p, Config& c) {
      detail::setThrough(t, c, (p.*get)(decl.name), decl.name);
    });
  }
  ParamBindings& add(ParamDecl d, Fill fill) {
    detail::checkNewParamName(decls_, d.name);
    decls_.push_back(std::move(d));
    fills_.push_back(std::move(fill));
    return *this;
  }
  static bool isChoice(const ParamDecl& d, const std::string& v) {
    for (const auto& c : d.choices)
      if (c == v) return true;
    return false;
  }

  std::vector<ParamDecl> decls_;
  std::vector<Fill> fills_;  ///< parallel to decls_
};

}  // namespace aerondt
