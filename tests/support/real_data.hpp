// The real point clouds some tests read (AERONDT_REAL_DATA_DIR, a CMake cache
// variable; default ../shared/data/real beside the clone). Absent, such a test
// skips with a message naming the missing folder, and fails when CI=true, so
// CI cannot pass by skipping them.
//
//   TEST(RealClouds, Room) {
//     const std::string path = aerondt::test::realDataPath("room_scan1.pcd");
//     AERONDT_NEED_REAL_DATA(path);
//     ...
//   }
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace aerondt::test {

inline std::string realDataDir() { return AERONDT_REAL_DATA_DIR; }
inline std::string realDataPath(const std::string& name) { return realDataDir() + "/" + name; }
inline bool inCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}
inline std::string missingRealData(const std::string& path) {
  const bool dir = std::filesystem::is_directory(realDataDir());
  return (dir ? "real data file " + path + " is missing"
              : "real data folder " + realDataDir() + " is missing (needed: " + path + ")") +
         "; configure with -DAERONDT_REAL_DATA_DIR=<folder of the real clouds>" +
         (inCi() ? " (CI=true: a skipped real-data test is a failure)" : "");
}

}  // namespace aerondt::test

/// Skips the calling test (fails it when CI=true) if `path` does not exist.
/// Use in a TEST body (it returns from the function).
#define AERONDT_NEED_REAL_DATA(path)                                        \
  do {                                                                      \
    const std::string aerondt_rd_path_ = (path);                            \
    if (!std::filesystem::exists(aerondt_rd_path_)) {                       \
      const std::string aerondt_rd_msg_ =                                   \
          ::aerondt::test::missingRealData(aerondt_rd_path_);               \
      if (::aerondt::test::inCi()) FAIL() << aerondt_rd_msg_;               \
      GTEST_SKIP() << aerondt_rd_msg_;                                      \
    }                                                                       \
  } while (false)
