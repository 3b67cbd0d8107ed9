// Reading PCD (every encoding) and PLY, and where the sensor origins come
// from: vp_* fields, else VIEWPOINT, else the given origin.
#include "cloud_io.hpp"
#include "fixtures.hpp"
#include "synthetic_scan.hpp"

#include "real_data.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace aerondt::octomap_ingest {
namespace {

using test::PcdEncoding;

// PCL writes ascii floats with 8 significant digits: 1e-6 relative on |p| <= 2 m
constexpr float kAsciiTolM = 1e-5f;

void expectSamePoints(const std::vector<Eigen::Vector3f>& want,
                      const std::vector<Eigen::Vector3f>& got, float tol) {
  ASSERT_EQ(want.size(), got.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_LE((want[i] - got[i]).norm(), tol) << "point " << i;
  }
}

class PcdEncodings : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdEncodings, ReadsBackThePointsAndTheViewpoint) {
  test::TempDir dir;
  const auto pts = test::smallRoomPoints(500, 1);
  const std::string f = dir.file("cloud.pcd");
  test::writePcd(f, pts, GetParam(), Eigen::Vector3f(0.5f, -0.25f, 1.0f));
  const CloudReadResult r = readCloud(f, Eigen::Vector3f::Zero(), OriginMode::Auto);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.points_in, pts.size());
  expectSamePoints(pts, r.cloud.points, GetParam() == PcdEncoding::Ascii ? kAsciiTolM : 0.0f);
  EXPECT_EQ(r.origin_source, "VIEWPOINT");
  ASSERT_EQ(r.cloud.origins.size(), 1u);
  EXPECT_TRUE(r.cloud.origins[0].isApprox(Eigen::Vector3f(0.5f, -0.25f, 1.0f)));
  EXPECT_TRUE(r.cloud.origin_index.empty());
}

TEST_P(PcdEncodings, PerPointViewpointsBecomeDeduplicatedOrigins) {
  test::TempDir dir;
  const PointCloud c = test::syntheticRoomScan(3000, 5, 2);
  const std::string f = dir.file("scan.pcd");
  test::writePcdWithViewpoints(f, c, GetParam());
  const CloudReadResult r = readCloud(f, Eigen::Vector3f::Zero(), OriginMode::Auto);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.origin_source, "vp fields");
  ASSERT_EQ(r.cloud.origins.size(), 5u);
  ASSERT_EQ(r.cloud.origin_index.size(), c.size());
  const float tol = GetParam() == PcdEncoding::Ascii ? kAsciiTolM * 10 : 0.0f;
  expectSamePoints(c.points, r.cloud.points, tol);
  for (std::size_t i = 0; i < c.size(); i += 97) {
    EXPECT_LE((r.cloud.originOf(i) - c.originOf(i)).norm(), tol) << "point " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PcdEncodings,
                         ::testing::Values(PcdEncoding::Ascii, PcdEncoding::Binary,
                                           PcdEncoding::BinaryCompressed));

TEST(CloudIo, GivenOriginWhenTheFileHasNone) {
  test::TempDir dir;
  const auto pts = test::smallRoomPoints(100, 3);
  const std::string f = dir.file("c.pcd");
  test::writePcd(f, pts, PcdEncoding::Binary);
  const CloudReadResult r = readCloud(f, Eigen::Vector3f(1, 2, 3), OriginMode::Auto);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.origin_source, "given");
  EXPECT_TRUE(r.cloud.origins.at(0).isApprox(Eigen::Vector3f(1, 2, 3)));
}

TEST(CloudIo, GivenModeOverridesTheFile) {
  test::TempDir dir;
  const PointCloud c = test::syntheticRoomScan(500, 3, 2);
  const std::string f = dir.file("scan.pcd");
  test::writePcdWithViewpoints(f, c, PcdEncoding::Binary);
  const CloudReadResult r = readCloud(f, Eigen::Vector3f(4, 4, 1), OriginMode::Given);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.origin_source, "given");
  ASSERT_EQ(r.cloud.origins.size(), 1u);
  EXPECT_TRUE(r.cloud.origin_index.empty());
}

TEST(CloudIo, ReadsAsciiAndBinaryPly) {
  for (bool binary : {false, true}) {
    test::TempDir dir;
    const auto pts = test::smallRoomPoints(300, 4);
    const std::string f = dir.file("c.ply");
    test::writePly(f, pts, binary);
    const CloudReadResult r = readCloud(f, Eigen::Vector3f::Zero(), OriginMode::Auto);
    ASSERT_TRUE(r.ok) << r.reason;
    expectSamePoints(pts, r.cloud.points, binary ? 0.0f : kAsciiTolM);
  }
}

TEST(CloudIo, ReadsTheRealClouds) {
  for (const char* name : {"room_scan1.pcd", "region_growing_tutorial.pcd"}) {
    const std::string path = aerondt::test::realDataPath(name);
    AERONDT_NEED_REAL_DATA(path);
    const CloudReadResult r = readCloud(path, Eigen::Vector3f::Zero(), OriginMode::Auto);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_GT(r.points_in, 100000u) << name;  // README: 112,586 and 108,104 points
  }
}

}  // namespace
}  // namespace aerondt::octomap_ingest
