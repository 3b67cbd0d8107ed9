// The mission reference (missions/REFERENCE.md), generated from the
// declarations of the language elements and of every component in the
// Registry, so the documentation cannot drift from what the validator accepts.
#pragma once

#include "aerondt/plugin/registry.hpp"

#include <string>

namespace aerondt::mission {

/// Markdown: a short example, then every element and attribute (type, unit,
/// default, range, help), then the components of each kind.
[[nodiscard]] std::string missionReferenceMarkdown(const plugin::Registry& registry);

/// The example mission shown at the top of the reference (and in the README).
[[nodiscard]] const char* referenceExampleMission();

}  // namespace aerondt::mission
