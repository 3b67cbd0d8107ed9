// Strict tinyxml2 reading for world and vehicle files: every element and
// attribute must be known, values are parsed with their expected form, and
// every error names the file, line, element, attribute and value.
#pragma once

#include "aerondt/core/error.hpp"

#include <Eigen/Core>
#include <tinyxml2.h>

#include <initializer_list>
#include <optional>
#include <string>

namespace aerondt::sim::xml {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[nodiscard]] const std::string& file() const { return file_; }

  [[noreturn]] void fail(const tinyxml2::XMLElement* e, const std::string& what) const;
  /// Every attribute of e must be in `allowed`.
  void allowOnly(const tinyxml2::XMLElement* e, std::initializer_list<const char*> allowed) const;
  [[nodiscard]] std::string text(const tinyxml2::XMLElement* e, const char* attr) const;  ///< required
  [[nodiscard]] std::optional<std::string> optText(const tinyxml2::XMLElement* e, const char* attr) const;
  [[nodiscard]] double real(const tinyxml2::XMLElement* e, const char* attr,
                            std::optional<double> def = {}, std::optional<double> min = {},
                            std::optional<double> max = {}) const;
  [[nodiscard]] int integer(const tinyxml2::XMLElement* e, const char* attr,
                            std::optional<int> def = {}) const;
  [[nodiscard]] bool flag(const tinyxml2::XMLElement* e, const char* attr,
                          std::optional<bool> def = {}) const;
  [[nodiscard]] Eigen::Vector3d vec3(const tinyxml2::XMLElement* e, const char* attr,
                                     std::optional<Eigen::Vector3d> def = {}) const;
  /// A vector that must have non-zero length; returned normalised.
  [[nodiscard]] Eigen::Vector3d direction(const tinyxml2::XMLElement* e, const char* attr) const;
  [[nodiscard]] Eigen::Vector2d vec2(const tinyxml2::XMLElement* e, const char* attr,
                                     std::optional<Eigen::Vector2d> def = {}) const;

 private:
  [[noreturn]] void badValue(const tinyxml2::XMLElement* e, const char* attr, const char* value,
                             const std::string& expected) const;
  std::string file_;
};

/// Parses a document; throws ConfigError with the parser's line on bad XML.
void parse(tinyxml2::XMLDocument& doc, const std::string& text, const std::string& file);

}  // namespace aerondt::sim::xml
