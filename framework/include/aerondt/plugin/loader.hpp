// Finds and loads plugin libraries. Search path: AERONDT_PLUGIN_PATH (colon
// separated), then the build tree, then the install tree. Libraries are opened
// with RTLD_LOCAL; every failure is recorded with the library and its cause
// and loading goes on with the next one.
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"

#include <memory>
#include <string>
#include <vector>

namespace aerondt::plugin {

struct LoadedPlugin {
  std::string name;
  std::string version;
  std::string sdk_version;
  std::string library;     ///< absolute path
  std::string kinds;
};

struct RejectedLibrary {
  std::string library;
  /// Why: IoError (missing file or dependency, unreadable directory),
  /// InvalidInput (not a plugin, ABI / layout / SDK mismatch, duplicate name,
  /// its register function threw).
  Status status;
};

/// True when a plugin built against SDK `plugin_sdk` ("MAJOR.MINOR[.PATCH]")
/// may be loaded by a host of SDK `host_sdk`: the same major version and,
/// below 1.0 (where every minor release may break the SDK), the same minor.
/// A missing or malformed version is incompatible.
[[nodiscard]] bool sdkCompatible(const std::string& plugin_sdk, const std::string& host_sdk);

class Loader {
 public:
  explicit Loader(Registry& registry);
  /// Does not dlclose: a loaded library stays mapped for the life of the
  /// process, since components and factories made from it may outlive the Loader.
  ~Loader();
  Loader(const Loader&) = delete;
  Loader& operator=(const Loader&) = delete;

  /// Default directories: $AERONDT_PLUGIN_PATH, build tree, install tree.
  [[nodiscard]] static std::vector<std::string> defaultSearchPath();
  /// Loads every `libaerondt_plugin_*.so` in the directories.
  void loadAll(const std::vector<std::string>& dirs);
  /// Loads one library. Not ok (and recorded in rejected()) on any failure.
  Status loadLibrary(const std::string& path);
  /// Registers a statically linked plugin (tests, embedded hosts).
  Status loadStatic(const aerondt_plugin_descriptor* d, const std::string& origin = "<static>");

  [[nodiscard]] const std::vector<LoadedPlugin>& loaded() const { return loaded_; }
  [[nodiscard]] const std::vector<RejectedLibrary>& rejected() const { return rejected_; }

 private:
  Status accept(const aerondt_plugin_descriptor* d, const std::string& library, void* handle);
  Status reject(std::string library, Status why);
  Registry& registry_;
  std::vector<LoadedPlugin> loaded_;
  std::vector<RejectedLibrary> rejected_;
  std::vector<void*> handles_;
};

}  // namespace aerondt::plugin
