// Loader and Host against real shared libraries (tests/framework/fixtures):
// each failure mode is reported with the library and its cause, and the host
// keeps working with what did load.
#include "aerondt/plugin/host.hpp"
#include "aerondt/plugin/loader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace aerondt::plugin {
namespace {

namespace fs = std::filesystem;

const std::string kDir = AERONDT_FIXTURE_PLUGIN_DIR;

std::string lib(const std::string& name) {
  return (fs::path(kDir) / ("libaerondt_plugin_fixture_" + name + ".so")).string();
}

const RejectedLibrary* rejection(const Loader& l, const std::string& name) {
  for (const auto& r : l.rejected())
    if (r.library == lib(name)) return &r;
  return nullptr;
}

const LoadedPlugin* loadedPlugin(const Loader& l, const std::string& name) {
  for (const auto& p : l.loaded())
    if (p.name == name) return &p;
  return nullptr;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

class HostWithFixtures : public ::testing::Test {
 protected:
  Host host{{kDir}};
  Loader& loader = host.loader();
};

TEST_F(HostWithFixtures, LoadsTheGoodPluginsInFileOrder) {
  ASSERT_EQ(loader.loaded().size(), 3u);
  EXPECT_EQ(loader.loaded()[0].name, "builtin");
  EXPECT_EQ(loader.loaded()[1].name, "fixture_good");
  EXPECT_EQ(loader.loaded()[2].name, "fixture_dup");
  const LoadedPlugin* good = loadedPlugin(loader, "fixture_good");
  EXPECT_EQ(good->version, "1.2.3");
  EXPECT_EQ(good->sdk_version, AERONDT_SDK_VERSION_STRING);
  EXPECT_EQ(good->kinds, "NdtSensor");
  EXPECT_EQ(good->library, lib("a_good"));
  EXPECT_EQ(loader.rejected().size(), 7u);
}

TEST_F(HostWithFixtures, GoodPluginComponentsWorkDespiteTheRejections) {
  const ComponentInfo* info = host.registry().find<NdtSensor>("FixtureSensor");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->plugin, "fixture_good");
  EXPECT_EQ(info->library, lib("a_good"));
  ParamSet p;
  p.set("scale_mm", 0.5);
  auto sensor = host.registry().create<NdtSensor>("FixtureSensor", p);
  RawNdtReading raw;
  raw.samples.resize(12);
  EXPECT_DOUBLE_EQ(sensor->process(raw).thickness_mm, 6.0);  // code from the library ran
}

TEST_F(HostWithFixtures, FactoryThrowingInsideAPluginIsAnErrorNotACrash) {
  try {
    (void)host.registry().create<NdtSensor>("FixtureFailingSensor", {});
    FAIL() << "factory did not throw";
  } catch (const std::runtime_error& e) {  // type shared across the RTLD_LOCAL boundary
    EXPECT_CONTAINS(e.what(), "calibration file missing");
  }
  ParamSet p;  // the host still creates the other components
  EXPECT_NE(host.registry().create<NdtSensor>("FixtureSensor", p), nullptr);
}

TEST_F(HostWithFixtures, WrongAbiNamesBothVersions) {
  const RejectedLibrary* r = rejection(loader, "b_bad_abi");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->status.code(), StatusCode::InvalidInput);
  EXPECT_CONTAINS(r->status.reason(), "ABI version mismatch");
  EXPECT_CONTAINS(r->status.reason(), "ABI 99");
  EXPECT_CONTAINS(r->status.reason(), "ABI " + std::to_string(AERONDT_PLUGIN_ABI_VERSION));
}

TEST_F(HostWithFixtures, OtherSdkMajorVersionIsRejectedNamingBothVersions) {
  const RejectedLibrary* r = rejection(loader, "h_bad_sdk");
  ASSERT_NE(r, nullptr);
  EXPECT_CONTAINS(r->status.reason(), "SDK version mismatch");
  EXPECT_CONTAINS(r->status.reason(), "SDK 99.0.0");
  EXPECT_CONTAINS(r->status.reason(), std::string("SDK ") + AERONDT_SDK_VERSION_STRING);
  EXPECT_EQ(loadedPlugin(loader, "fixture_bad_sdk"), nullptr);
}

TEST(SdkVersion, SameMajorAndBelowOneSameMinor) {
  EXPECT_TRUE(sdkCompatible("1.2.0", "1.5.3"));
  EXPECT_TRUE(sdkCompatible("0.1.0", "0.1.7"));
  EXPECT_FALSE(sdkCompatible("0.1.0", "0.2.0"));
  EXPECT_FALSE(sdkCompatible("2.0.0", "1.9.0"));
  EXPECT_FALSE(sdkCompatible("", "1.0.0"));
  EXPECT_FALSE(sdkCompatible("one.two", "1.0.0"));
}

TEST_F(HostWithFixtures, MissingEntrySymbolIsNotAPlugin) {
  const RejectedLibrary* r = rejection(loader, "c_no_entry");
  ASSERT_NE(r, nullptr);
  EXPECT_CONTAINS(r->status.reason(), "not an aerondt plugin");
  EXPECT_CONTAINS(r->status.reason(), AERONDT_PLUGIN_ENTRY_SYMBOL);
}

TEST_F(HostWithFixtures, ThrowingRegisterFunctionIsRolledBack) {
  const RejectedLibrary* r = rejection(loader, "d_throws");
  ASSERT_NE(r, nullptr);
  EXPECT_CONTAINS(r->status.reason(), "fixture_throws");
  EXPECT_CONTAINS(r->status.reason(), "fixture cannot find its calibration table");
  EXPECT_EQ(host.registry().find<NdtSensor>("HalfRegisteredSensor"), nullptr);
  EXPECT_EQ(loadedPlugin(loader, "fixture_throws"), nullptr);
}

TEST_F(HostWithFixtures, DuplicatePluginNameNamesTheFirstLibrary) {
  const RejectedLibrary* r = rejection(loader, "e_dup2");
  ASSERT_NE(r, nullptr);
  EXPECT_CONTAINS(r->status.reason(), "duplicate plugin name 'fixture_dup'");
  EXPECT_CONTAINS(r->status.reason(), lib("e_dup1"));
  EXPECT_NE(host.registry().find<NdtSensor>("DupSensor1"), nullptr);
  EXPECT_EQ(host.registry().find<NdtSensor>("DupSensor2"), nullptr);
}

TEST_F(HostWithFixtures, DuplicateComponentRollsBackTheWholePlugin) {
  const RejectedLibrary* r = rejection(loader, "f_dup_component");
  ASSERT_NE(r, nullptr);
  EXPECT_CONTAINS(r->status.reason(), "duplicate NdtSensor component 'FixtureSensor'");
  EXPECT_CONTAINS(r->status.reason(), "'fixture_good'");
  EXPECT_EQ(host.registry().find<NdtSensor>("UniqueBeforeClash"), nullptr);
  EXPECT_EQ(host.registry().find<NdtSensor>("FixtureSensor")->plugin, "fixture_good");
}

TEST_F(HostWithFixtures, MissingDependencyNamesTheMissingLibrary) {
  const RejectedLibrary* r = rejection(loader, "g_missing_dep");
  ASSERT_NE(r, nullptr);
  EXPECT_CONTAINS(r->status.reason(), "cannot load library");
  EXPECT_CONTAINS(r->status.reason(), "libaerondt_fixture_dep.so");
  EXPECT_CONTAINS(r->status.reason(), "cannot open shared object file");
}

TEST_F(HostWithFixtures, MissingFileAndDirectoryAreReported) {
  const Status nope = loader.loadLibrary(kDir + "/libaerondt_plugin_nope.so");
  EXPECT_EQ(nope.code(), StatusCode::IoError);
  EXPECT_EQ(nope.reason(), "file not found");
  EXPECT_EQ(loader.rejected().back().status, nope);
  EXPECT_EQ(loader.rejected().back().library, kDir + "/libaerondt_plugin_nope.so");
  loader.loadAll({kDir + "/no_such_dir"});
  EXPECT_CONTAINS(loader.rejected().back().library, "no_such_dir");
  EXPECT_CONTAINS(loader.rejected().back().status.reason(), "does not exist");
}

TEST_F(HostWithFixtures, SameLibraryTwiceIsLoadedOnce) {
  const auto n_loaded = loader.loaded().size();
  const auto n_rejected = loader.rejected().size();
  EXPECT_TRUE(loader.loadLibrary(lib("a_good")).ok());
  loader.loadAll({kDir + "/./"});
  EXPECT_EQ(loader.loaded().size(), n_loaded);
  // The failing ones fail again, for the same reasons (the good ones are skipped).
  EXPECT_EQ(loader.rejected().size(), 2 * n_rejected);
}

TEST(Loader, GarbageFileNamedLikeAPluginIsRejected) {
  const fs::path dir =
      fs::temp_directory_path() / ("aerondt_garbage_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "libaerondt_plugin_garbage.so") << "this is not an ELF file\n";
    std::ofstream(dir / "README.txt") << "ignored: not named like a plugin\n";
  }
  Registry reg;
  Loader l(reg);
  l.loadAll({dir.string()});
  fs::remove_all(dir);
  ASSERT_EQ(l.rejected().size(), 1u);
  EXPECT_CONTAINS(l.rejected()[0].library, "libaerondt_plugin_garbage.so");
  EXPECT_CONTAINS(l.rejected()[0].status.reason(), "cannot load library");
  EXPECT_TRUE(l.loaded().empty());
}

TEST(Loader, SameDirectoryGivesTheSameResultEveryTime) {
  Registry r1, r2;
  Loader a(r1), b(r2);
  a.loadAll({kDir});
  b.loadAll({kDir});
  ASSERT_EQ(a.loaded().size(), b.loaded().size());
  ASSERT_EQ(a.rejected().size(), b.rejected().size());
  for (std::size_t i = 0; i < a.rejected().size(); ++i) {
    EXPECT_EQ(a.rejected()[i].library, b.rejected()[i].library);
    EXPECT_EQ(a.rejected()[i].status, b.rejected()[i].status);
  }
}

aerondt_plugin_descriptor validDescriptor() {
  aerondt_plugin_descriptor d{};
  d.abi_version = AERONDT_PLUGIN_ABI_VERSION;
  d.descriptor_size = sizeof(aerondt_plugin_descriptor);
  d.descriptor_align = alignof(aerondt_plugin_descriptor);
  d.name = "static_one";
  d.version = "0.0.1";
  d.sdk_version = AERONDT_SDK_VERSION_STRING;
  d.kinds = "";
  d.register_components = [](Registry*) {};
  return d;
}

TEST(Loader, StaticDescriptorsGetTheSameChecks) {
  Registry reg;
  Loader l(reg);
  auto d = validDescriptor();
  d.descriptor_size += 8;
  EXPECT_FALSE(l.loadStatic(&d, "bigger").ok());
  EXPECT_CONTAINS(l.rejected().back().status.reason(), "layout mismatch");
  EXPECT_CONTAINS(l.rejected().back().status.reason(), std::to_string(d.descriptor_size));
  d = validDescriptor();
  d.descriptor_align = 1;
  EXPECT_FALSE(l.loadStatic(&d, "unaligned").ok());
  EXPECT_CONTAINS(l.rejected().back().status.reason(), "align 1");
  d = validDescriptor();
  d.abi_version = 0;
  EXPECT_FALSE(l.loadStatic(&d, "old").ok());
  EXPECT_CONTAINS(l.rejected().back().status.reason(), "ABI 0");
  EXPECT_FALSE(l.loadStatic(nullptr, "null").ok());
  d = validDescriptor();
  d.register_components = nullptr;
  EXPECT_FALSE(l.loadStatic(&d, "noreg").ok());
  EXPECT_EQ(l.rejected().back().library, "noreg");
  d = validDescriptor();
  EXPECT_TRUE(l.loadStatic(&d, "ok").ok());
  EXPECT_EQ(l.loaded().back().library, "ok");
  EXPECT_FALSE(l.loadStatic(&d, "again").ok());  // same name
  EXPECT_CONTAINS(l.rejected().back().status.reason(), "already provided by ok");
}

TEST(Loader, DefaultSearchPathReadsTheEnvironmentFirstWithoutRepeats) {
  const char* old = std::getenv("AERONDT_PLUGIN_PATH");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("AERONDT_PLUGIN_PATH", (kDir + "::/tmp/aerondt_x:" + kDir + "/").c_str(), 1);
  const auto path = Loader::defaultSearchPath();
  if (old != nullptr) {
    ::setenv("AERONDT_PLUGIN_PATH", saved.c_str(), 1);
  } else {
    ::unsetenv("AERONDT_PLUGIN_PATH");
  }
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path[0], kDir);
  EXPECT_EQ(path[1], "/tmp/aerondt_x");
  // Then, if it exists, lib/aerondt/plugins beside libaerondt_framework.so.
  EXPECT_LE(path.size(), 3u);
  if (path.size() == 3u) {
    EXPECT_CONTAINS(path[2], "aerondt/plugins");
  }
}

TEST(Host, EmptyDirectoryListUsesTheDefaultPathAndAlwaysHasTheBuiltins) {
  Host h({kDir + "/no_such_dir"});
  ASSERT_FALSE(h.loader().loaded().empty());
  EXPECT_EQ(h.loader().loaded()[0].name, "builtin");
  EXPECT_EQ(h.loader().loaded()[0].kinds, "MissionStep");
  EXPECT_EQ(h.loader().rejected().size(), 1u);
}

}  // namespace
}  // namespace aerondt::plugin
