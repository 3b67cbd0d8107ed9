// Declared parameters: every plugin component states the parameters it takes
// (name, type, unit, default, range, help) before it is instantiated, so a
// mission can be validated against the declarations and the reference docs
// generated from them.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace aerondt {

enum class ParamType { Double, Int, Bool, String, Vec3 };
[[nodiscard]] const char* toString(ParamType t);

using ParamValue = std::variant<double, std::int64_t, bool, std::string, Eigen::Vector3d>;

struct ParamDecl {
  std::string name;
  ParamType type = ParamType::Double;
  std::string unit;                  ///< SI unit, "" if dimensionless
  ParamValue default_value = 0.0;
  std::optional<double> min;         ///< numeric bounds (each Vec3 component)
  std::optional<double> max;
  std::string help;
  std::vector<std::string> choices;  ///< String only; empty = free text
  bool required = false;             ///< no default: must be given

  // Builders keep declarations short and readable in plugin code.
  static ParamDecl real(std::string name, double def, std::string unit, std::string help,
                        std::optional<double> min = {}, std::optional<double> max = {});
  static ParamDecl integer(std::string name, std::int64_t def, std::string help,
                           std::optional<double> min = {}, std::optional<double> max = {});
  static ParamDecl flag(std::string name, bool def, std::string help);
  static ParamDecl text(std::string name, std::string def, std::string help,
                        std::vector<std::string> choices = {});
  static ParamDecl vec3(std::string name, Eigen::Vector3d def, std::string unit, std::string help,
                        std::optional<double> min = {}, std::optional<double> max = {});
};

/// Parses `text` per `decl` and checks range/choices. Throws std::invalid_argument
/// with a message saying what was expected (the caller adds file and line).
[[nodiscard]] ParamValue parseParam(const ParamDecl& decl, std::string_view text);
[[nodiscard]] std::string formatParam(const ParamValue& v);

/// Values by name, completed with defaults from declarations.
class ParamSet {
 public:
  ParamSet() = default;
  /// Defaults of every declaration; required ones stay unset.
  static ParamSet defaults(const std::vector<ParamDecl>& decls);

  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  [[nodiscard]] bool has(const std::string& name) const { return values_.count(name) != 0; }
  [[nodiscard]] double real(const std::string& name) const;
  [[nodiscard]] std::int64_t integer(const std::string& name) const;
  [[nodiscard]] bool flag(const std::string& name) const;
  [[nodiscard]] const std::string& text(const std::string& name) const;
  [[nodiscard]] Eigen::Vector3d vec3(const std::string& name) const;
  [[nodiscard]] const std::map<std::string, ParamValue>& values() const { return values_; }

  /// Sets from strings, validating against decls; unknown names throw.
  void setFromText(const std::vector<ParamDecl>& decls, const std::string& name,
                   std::string_view text);

 private:
  std::map<std::string, ParamValue> values_;
};

}  // namespace aerondt
