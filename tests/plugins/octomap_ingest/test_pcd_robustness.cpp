// PCD reading against what PCL gets right and wrong (issue 14): comments
// before the header are accepted, however many (PCL reads such files);
// ASCII rows with too few values (PCL makes the missing ones 0, a point at
// the origin) and a non-finite VIEWPOINT (PCL leaves the origin undefined,
// different from run to run) are rejected with the file and the line.
#include "fixtures.hpp"
#include "octomap_ingest.hpp"

#include <gtest/gtest.h>

#include <string>

namespace aerondt::octomap_ingest {
namespace {

std::string header(std::size_t points, const std::string& viewpoint = "0 0 0 1 0 0 0") {
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
         std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT " + viewpoint + "\nPOINTS " +
         std::to_string(points) + "\nDATA ascii\n";
}

std::string rows(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += std::to_string(0.01 * double(i % 50)) + " " + std::to_string(0.02 * double(i / 50)) + " 1\n";
  }
  return s;
}

MapLoadResult load(const std::string& path) {
  ParamSet p;
  p.set("resolution_m", 0.1);
  OctomapIngest src(p);
  return src.load(path, Deadline::in(60.0), {});
}

TEST(PcdRobustness, HundredCommentLinesBeforeTheHeaderAreAccepted) {
  test::TempDir dir;
  std::string comments;
  for (int i = 0; i < 100; ++i) comments += "# exported by some tool, line " + std::to_string(i) + "\n";
  const auto f = dir.file("commented.pcd");
  test::writeText(f, comments + header(200) + rows(200));
  const MapLoadResult r = load(f);
  ASSERT_TRUE(r.ok()) << r.status;
  EXPECT_EQ(r.map->cloud.size(), 200u);
}

TEST(PcdRobustness, ShortAsciiRowIsRejectedWithFileAndLine) {
  test::TempDir dir;
  const auto f = dir.file("short.pcd");
  std::string data = rows(100);
  // Row 37 loses its z: line 10 header lines + 37 = 47 of the file.
  std::size_t at = 0;
  for (int i = 0; i < 36; ++i) at = data.find('\n', at) + 1;
  const std::size_t end = data.find('\n', at);
  data.replace(at, end - at, "0.5 0.5");
  test::writeText(f, header(100) + data);
  const MapLoadResult r = load(f);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status.code(), StatusCode::InvalidInput);
  const std::string& why = r.status.reason();
  EXPECT_NE(why.find(f), std::string::npos) << why;
  EXPECT_NE(why.find("line 47"), std::string::npos) << why;
  EXPECT_NE(why.find("2 values"), std::string::npos) << why;
}

TEST(PcdRobustness, NonFiniteViewpointIsRejectedWithFileAndLine) {
  test::TempDir dir;
  for (const std::string vp : {"nan 0 0 1 0 0 0", "0 0 0 1 inf 0 0", "0 0 0 0 0 0 0", "0 0 1"}) {
    const auto f = dir.file("vp.pcd");
    test::writeText(f, "# c\n" + header(100, vp) + rows(100));
    const MapLoadResult r = load(f);
    ASSERT_FALSE(r.ok()) << vp;
    EXPECT_NE(r.status.reason().find(f), std::string::npos) << r.status.reason();
    EXPECT_NE(r.status.reason().find("line 9: VIEWPOINT"), std::string::npos) << r.status.reason();
  }
}

TEST(PcdRobustness, TruncatedLastRowIsReportedAsTruncation) {
  test::TempDir dir;
  const auto f = dir.file("cut.pcd");
  std::string data = rows(100);
  data.resize(data.size() - 3);  // "... 1\n" of the last row loses its z
  test::writeText(f, header(100) + data);
  const MapLoadResult r = load(f);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status.reason().find("truncated"), std::string::npos) << r.status.reason();
}

}  // namespace
}  // namespace aerondt::octomap_ingest
