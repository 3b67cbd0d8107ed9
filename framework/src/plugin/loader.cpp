// Plugin loader: finds libaerondt_plugin_*.so files, opens them with
// RTLD_NOW | RTLD_LOCAL, checks the ABI handshake and registers their
// components. Every failure is recorded (library + cause) and loading goes on.
//
// Libraries are never dlclose()d once their code has run: the factories,
// vtables, type_info and string literals of the components they registered
// live in them, and components or copies of factories may outlive the Loader
// (e.g. in Host, the Registry is destroyed after the Loader). So a loaded
// plugin stays mapped for the life of the process.
#include "aerondt/plugin/loader.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <system_error>

namespace fs = std::filesystem;

namespace aerondt::plugin {

namespace {

// Any function of the framework library: dladdr() on it names the .so file.
void frameworkAnchor() {}

constexpr const char* kPrefix = "libaerondt_plugin_";
constexpr const char* kSuffix = ".so";

std::string normalized(const std::string& p) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) return fs::path(p).lexically_normal().string();
  return out.string();
}

bool isPluginFileName(const std::string& name) {
  const std::size_t np = std::strlen(kPrefix);
  const std::size_t ns = std::strlen(kSuffix);
  return name.size() > np + ns && name.compare(0, np, kPrefix) == 0 &&
         name.compare(name.size() - ns, ns, kSuffix) == 0;
}

std::string dlError() {
  const char* e = dlerror();
  return e != nullptr ? std::string(e) : std::string("unknown dlopen error");
}

}  // namespace

std::optional<std::pair<int, int>> parseSdkVersion(const std::string& v) {
  int major = 0, minor = 0;
  char dot = 0;
  std::istringstream in(v);
  if (!(in >> major >> dot >> minor) || dot != '.' || major < 0 || minor < 0) return std::nullopt;
  return std::make_pair(major, minor);
}

bool sdkCompatible(const std::string& plugin_sdk, const std::string& host_sdk) {
  const auto p = parseSdkVersion(plugin_sdk);
  const auto h = parseSdkVersion(host_sdk);
  if (!p || !h) return false;
  if (p->first != h->first) return false;
  // Semantic versioning: before 1.0 every minor release may break the SDK.
  return h->first != 0 || p->second == h->second;
}

Loader::Loader(Registry& registry) : registry_(registry) {}

// Intentionally leaves the libraries loaded (see the file comment).
Loader::~Loader() = default;

std::vector<std::string> Loader::defaultSearchPath() {
  std::vector<std::string> out;
  std::set<std::string> seen;
  const auto push = [&](const std::string& dir) {
    if (dir.empty()) return;
    const std::string n = normalized(dir);
    if (seen.insert(n).second) out.push_back(n);
  };
  if (const char* env = std::getenv("AERONDT_PLUGIN_PATH")) {
    const std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t colon = s.find(':', start);
      const std::size_t end = colon == std::string::npos ? s.size() : colon;
      push(s.substr(start, end - start));
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  // Build and install trees both keep plugins in lib/aerondt/plugins, beside
  // libaerondt_framework.so. Only listed if it exists (a bare SDK has none).
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&frameworkAnchor), &info) != 0 && info.dli_fname != nullptr) {
    const fs::path lib = normalized(info.dli_fname);
    const fs::path dir = lib.parent_path() / "aerondt" / "plugins";
    std::error_code ec;
    if (fs::is_directory(dir, ec)) push(dir.string());
  }
  return out;
}

void Loader::loadAll(const std::vector<std::string>& dirs) {
  std::set<std::string> seen_dirs;
  for (const auto& d : dirs) {
    if (d.empty()) continue;
    const std::string dir = normalized(d);
    if (!seen_dirs.insert(dir).second) continue;
    std::error_code ec;
    if (fs::is_regular_file(dir, ec)) {  // a library given directly
      (void)loadLibrary(dir);               // recorded in rejected_ if it fails
      continue;
    }
    if (!fs::is_directory(dir, ec)) {
      (void)reject(dir, Status::ioError("plugin directory does not exist"));
      continue;
    }
    std::vector<std::string> files;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (isPluginFileName(name)) files.push_back(it->path().string());
    }
    if (ec) {
      (void)reject(dir, Status::ioError("cannot list plugin directory: " + ec.message()));
      continue;
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) (void)loadLibrary(f);
  }
}

Status Loader::reject(std::string library, Status why) {
  rejected_.push_back({std::move(library), why});
  return why;
}

Status Loader::loadLibrary(const std::string& path_in) {
  const std::string path = normalized(path_in);
  for (const auto& p : loaded_) {
    if (p.library == path) return {};  // same file twice on the path: once is enough
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) return reject(path, Status::ioError("file not found"));
  if (!fs::is_regular_file(path, ec)) return reject(path, Status::ioError("not a regular file"));
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    // Typical: a dependency library is missing ("libfoo.so: cannot open shared
    // object file") or an undefined symbol (built against another SDK).
    const std::string e = dlError();
    std::string why = "cannot load library: ";
    if (e.find("cannot open shared object file") != std::string::npos) {
      why = "cannot load library (missing dependency): ";
    } else if (e.find("undefined symbol") != std::string::npos) {
      why =
          "cannot load library (undefined symbol: built against another aerondt SDK or "
          "missing a library to link?): ";
    }
    return reject(path, Status::ioError(why + e));
  }
  dlerror();
  void* sym = dlsym(handle, AERONDT_PLUGIN_ENTRY_SYMBOL);
  if (sym == nullptr) {
    dlclose(handle);  // none of its code was called
    return reject(path, Status::invalidInput(fmt::format(
                            "not an aerondt plugin: no '{}' symbol (declare it with AERONDT_PLUGIN "
                            "and build with aerondt_add_plugin)",
                            AERONDT_PLUGIN_ENTRY_SYMBOL)));
  }
  const auto entry = reinterpret_cast<aerondt_plugin_entry_fn>(sym);
  const aerondt_plugin_descriptor* d = nullptr;
  try {
    d = entry();
  } catch (const std::exception& e) {
    handles_.push_back(handle);
    return reject(path, Status::invalidInput(std::string("entry point threw: ") + e.what()));
  } catch (...) {
    handles_.push_back(handle);
    return reject(path, Status::invalidInput("entry point threw a non-standard exception"));
  }
  Status ok = accept(d, path, handle);
  // Keep it mapped even when rejected after its code ran (exception objects,
  // static destructors registered with atexit may point into it).
  handles_.push_back(handle);
  return ok;
}

Status Loader::loadStatic(const aerondt_plugin_descriptor* d, const std::string& origin) {
  return accept(d, origin, nullptr);
}

Status Loader::accept(const aerondt_plugin_descriptor* d, const std::string& library,
                      void* /*handle*/) {
  // Every rejection of a library that is there but not a usable plugin.
  const auto reject = [&](std::string why) {
    return this->reject(library, Status::invalidInput(std::move(why)));
  };
  if (d == nullptr) return reject("entry point returned no descriptor (null)");
  // abi_version is the first field in every ABI version, so it is safe to read
  // before anything else.
  if (d->abi_version != AERONDT_PLUGIN_ABI_VERSION) {
    return reject(
        fmt::format("plugin ABI version mismatch: library has ABI {}, this host "
                    "needs ABI {} (rebuild the plugin against this SDK, {})",
                    d->abi_version, AERONDT_PLUGIN_ABI_VERSION, AERONDT_SDK_VERSION_STRING));
  }
  if (d->descriptor_size != sizeof(aerondt_plugin_descriptor) ||
      d->descriptor_align != alignof(aerondt_plugin_descriptor)) {
    return reject(
        fmt::format("plugin descriptor layout mismatch: library has size {} align {}, "
                    "host expects size {} align {}",
                    d->descriptor_size, d->descriptor_align, sizeof(aerondt_plugin_descriptor),
                    alignof(aerondt_plugin_descriptor)));
  }
  if (d->name == nullptr || d->name[0] == '\0') return reject("descriptor has no plugin name");
  const std::string sdk = d->sdk_version != nullptr ? d->sdk_version : "";
  if (!sdkCompatible(sdk, AERONDT_SDK_VERSION_STRING)) {
    return reject(fmt::format(
        "plugin '{}': SDK version mismatch: built against aerondt SDK {}, this host is SDK {} "
        "(the major version, and below 1.0 the minor version, must match; rebuild the plugin "
        "against this SDK)",
        d->name, sdk.empty() ? "<none>" : sdk, AERONDT_SDK_VERSION_STRING));
  }
  if (d->register_components == nullptr) {
    return reject(fmt::format("plugin '{}': descriptor has no register function", d->name));
  }
  LoadedPlugin lp;
  lp.name = d->name;
  lp.version = d->version != nullptr ? d->version : "";
  lp.sdk_version = d->sdk_version != nullptr ? d->sdk_version : "";
  lp.kinds = d->kinds != nullptr ? d->kinds : "";
  lp.library = library;
  for (const auto& p : loaded_) {
    if (p.name == lp.name) {
      return reject(
          fmt::format("duplicate plugin name '{}': already provided by {}", lp.name, p.library));
    }
  }

  bool failed = false;
  std::string error;
  registry_.setOrigin(lp.name, library);
  try {
    d->register_components(&registry_);
  } catch (const std::exception& e) {
    failed = true;
    error = e.what();
  } catch (...) {
    failed = true;
    error = "non-standard exception";
  }
  registry_.setOrigin("<static>", "<static>");
  if (failed) {
    registry_.removePlugin(lp.name);  // nothing half-registered stays behind
    return reject(fmt::format("plugin '{}' failed to register its components: {}", lp.name, error));
  }
  loaded_.push_back(std::move(lp));
  return {};
}

}  // namespace aerondt::plugin
