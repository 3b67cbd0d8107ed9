// Host: a Registry filled with the built-in components (mission steps) and
// every plugin found on the search path. What the `aerondt` command and an
// embedding application start from.
#pragma once

#include "aerondt/plugin/loader.hpp"
#include "aerondt/plugin/registry.hpp"

#include <memory>
#include <string>
#include <vector>

namespace aerondt::plugin {

class Host {
 public:
  /// Registers built-ins, then loads plugins from `dirs` (default search path if empty).
  explicit Host(const std::vector<std::string>& dirs = {});
  Host(const Host&) = delete;
  Host& operator=(const Host&) = delete;

  [[nodiscard]] Registry& registry() { return registry_; }
  [[nodiscard]] const Registry& registry() const { return registry_; }
  [[nodiscard]] Loader& loader() { return loader_; }

 private:
  Registry registry_;
  Loader loader_;
};

}  // namespace aerondt::plugin
