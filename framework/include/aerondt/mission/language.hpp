// The mission language's own elements (Mission, component declarations,
// targets, guards, control flow) declared the same way plugins declare their
// components, so the validator and the generated reference
// (`aerondt mission-reference`, missions/REFERENCE.md) share one source.
#pragma once

#include "aerondt/core/params.hpp"

#include <optional>
#include <string>
#include <vector>

namespace aerondt::mission {

struct ElementDecl {
  std::string name;
  std::string section;   ///< "Mission", "Components", "Targets", "Guards", "Control flow"
  std::string help;
  std::string children;  ///< what may be nested inside, for the reference
  std::vector<ParamDecl> params;
};

/// Every built-in element, in reference order.
[[nodiscard]] const std::vector<ElementDecl>& languageElements();
[[nodiscard]] const ElementDecl* findLanguageElement(const std::string& name);

/// Names of string parameters that hold file paths (resolved against the
/// mission file's folder): file, world, vehicle, path, and *_file.
[[nodiscard]] bool isPathParam(const std::string& name);

/// Element names of component declarations and the attribute naming the component.
inline constexpr const char* kComponentAttribute = "component";

}  // namespace aerondt::mission
