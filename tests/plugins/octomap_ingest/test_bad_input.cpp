// Bad input at the boundary: a clear reason naming the file and the cause,
// never a crash or an exception out of load(); bad parameters are a
// ConfigError naming the parameter.
#include "aerondt/core/error.hpp"

#include "fixtures.hpp"
#include "octomap_ingest.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace aerondt::octomap_ingest {
namespace {

using test::PcdEncoding;

ParamSet params(double resolution_m = 0.1) {
  ParamSet p;
  p.set("resolution_m", resolution_m);
  return p;
}

MapLoadResult load(const std::string& path, const ParamSet& p = params()) {
  OctomapIngest src(p);
  return src.load(path, Deadline::in(60.0), {});
}

void expectFailure(const MapLoadResult& r, const std::string& path, const std::string& cause,
                   StatusCode code = StatusCode::InvalidInput) {
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status.code(), code) << r.status;
  EXPECT_EQ(r.map, nullptr);
  EXPECT_NE(r.status.reason().find(path), std::string::npos) << r.status.reason();
  EXPECT_NE(r.status.reason().find(cause), std::string::npos) << r.status.reason();
}

class BadInput : public ::testing::Test {
 protected:
  test::TempDir dir;
};

TEST_F(BadInput, MissingFile) {
  const auto f = dir.file("nope.pcd");
  expectFailure(load(f), f, "does not exist", StatusCode::IoError);
}

TEST_F(BadInput, WrongExtension) {
  const auto f = dir.file("cloud.xyz");
  test::writeText(f, "1 2 3\n");
  expectFailure(load(f), f, "unsupported extension '.xyz'");
}

TEST_F(BadInput, ZeroByteFile) {
  const auto f = dir.file("zero.pcd");
  test::writeText(f, "");
  expectFailure(load(f), f, "empty");
}

TEST_F(BadInput, EmptyCloud) {
  const auto f = dir.file("empty.pcd");
  test::writePcd(f, {}, PcdEncoding::Binary);
  expectFailure(load(f), f, "0 points");
}

TEST_F(BadInput, AllNaN) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto f = dir.file("nan.pcd");
  test::writePcd(f, std::vector<Eigen::Vector3f>(50, Eigen::Vector3f(nan, 1, nan)),
                 PcdEncoding::Binary, Eigen::Vector3f::Zero(), false);
  expectFailure(load(f), f, "all 50 points are NaN or infinite");
}

TEST_F(BadInput, LyingIsDenseStillDropsNonFinitePoints) {
  auto pts = test::smallRoomPoints(400, 2);
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < pts.size(); i += 10) pts[i].y() = (i % 20 == 0) ? inf : NAN;
  for (auto enc : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    const auto f = dir.file("dense.pcd");
    test::writePcd(f, pts, enc, Eigen::Vector3f::Zero(), /*is_dense=*/true);
    const MapLoadResult r = load(f);
    ASSERT_TRUE(r.ok()) << r.status.reason();
    EXPECT_EQ(r.map->cloud.size(), 360u);
    for (const auto& p : r.map->cloud.points) ASSERT_TRUE(p.allFinite());
    bool found = false;
    for (const auto& [k, v] : r.stats) {
      if (k == "dropped_nonfinite") {
        EXPECT_EQ(v, 40.0);
        found = true;
      }
    }
    EXPECT_TRUE(found);
  }
}

TEST_F(BadInput, TruncatedBinaryPcd) {
  const auto f = dir.file("cut.pcd");
  test::writePcd(f, test::smallRoomPoints(2000, 1), PcdEncoding::Binary);
  test::truncateFile(f, 0.6);
  expectFailure(load(f), f, "truncated");
}

TEST_F(BadInput, TruncatedCompressedPcd) {
  const auto f = dir.file("cut.pcd");
  test::writePcd(f, test::smallRoomPoints(2000, 1), PcdEncoding::BinaryCompressed);
  test::truncateFile(f, 0.6);
  expectFailure(load(f), f, "truncated");
}

TEST_F(BadInput, TruncatedAsciiPcd) {
  const auto f = dir.file("cut.pcd");
  test::writePcd(f, test::smallRoomPoints(2000, 1), PcdEncoding::Ascii);
  test::truncateFile(f, 0.5);
  expectFailure(load(f), f, "truncated");
}

TEST_F(BadInput, GarbageWithPcdExtension) {
  const auto f = dir.file("garbage.pcd");
  test::writeText(f, std::string(3000, '\x7f') + "\n\x01\x02 not a cloud");
  expectFailure(load(f), f, "PCD");
}

TEST_F(BadInput, CorruptCompressedBlockSize) {
  const auto f = dir.file("bad.pcd");
  test::writeText(f,
                  "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 10\n"
                  "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10\nDATA binary_compressed\n" +
                      std::string("\x10\x00\x00\x00\x99\x00\x00\x00", 8) + std::string(16, 'a'));
  expectFailure(load(f), f, "corrupt");
}

TEST_F(BadInput, GarbagePly) {
  const auto f = dir.file("garbage.ply");
  test::writeText(f, "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nend_header\n1\n");
  const MapLoadResult r = load(f);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status.reason().find(f), std::string::npos) << r.status.reason();
}

TEST_F(BadInput, GarbageOctomap) {
  for (const char* name : {"bad.bt", "bad.ot"}) {
    const auto f = dir.file(name);
    test::writeText(f, "# Octomap OcTree binary file\nnonsense\n");
    const MapLoadResult r = load(f);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.status.reason().find(f), std::string::npos) << r.status.reason();
  }
}

TEST_F(BadInput, HugeCoordinates) {
  auto pts = test::smallRoomPoints(100, 1);
  pts[17] = Eigen::Vector3f(3e7f, 0, 0);
  const auto f = dir.file("huge.pcd");
  test::writePcd(f, pts, PcdEncoding::Binary);
  expectFailure(load(f), f, "absurd");
}

TEST_F(BadInput, AbsurdExtent) {
  auto pts = test::smallRoomPoints(100, 1);
  pts[3] = Eigen::Vector3f(20000.0f, 0, 0);  // 20 km: a unit error, not a room
  const auto f = dir.file("far.pcd");
  test::writePcd(f, pts, PcdEncoding::Binary);
  expectFailure(load(f), f, "extent");
}

TEST_F(BadInput, CropBoxWithNothingInside) {
  const auto f = dir.file("c.pcd");
  test::writePcd(f, test::smallRoomPoints(100, 1), PcdEncoding::Binary);
  ParamSet p = params();
  p.set("crop", true);
  p.set("crop_min", Eigen::Vector3d(10, 10, 10));
  p.set("crop_max", Eigen::Vector3d(11, 11, 11));
  expectFailure(load(f, p), f, "crop box");
}

TEST(BadParams, ZeroOrNegativeResolutionIsAConfigError) {
  for (double r : {0.0, -0.05, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      OctomapIngest src(params(r));
      ADD_FAILURE() << "resolution " << r << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("resolution_m"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos) << e.what();
    }
  }
}

TEST(BadParams, InvertedCropBoxIsAConfigError) {
  ParamSet p = params();
  p.set("crop", true);
  p.set("crop_min", Eigen::Vector3d(1, 1, 1));
  p.set("crop_max", Eigen::Vector3d(0, 2, 2));
  EXPECT_THROW(OctomapIngest src(p), ConfigError);
}

}  // namespace
}  // namespace aerondt::octomap_ingest
