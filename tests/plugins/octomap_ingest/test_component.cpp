// MapSource "octomap_ingest" as other plugins get it: from the registry,
// with declared parameters, loading scans and OctoMaps.
#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"

#include "fixtures.hpp"
#include "synthetic_scan.hpp"

#include "real_data.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <filesystem>
#include <map>

extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_octomap_ingest();

namespace aerondt {
namespace {

using test::PcdEncoding;

struct OctomapIngestSource : ::testing::Test {
  OctomapIngestSource() { aerondt_plugin_descriptor_octomap_ingest()->register_components(&reg); }
  std::unique_ptr<MapSource> make(ParamSet p) { return reg.create<MapSource>("octomap_ingest", p); }
  plugin::Registry reg;
  test::TempDir dir;
};

std::map<std::string, double> statsOf(const MapLoadResult& r) {
  return {r.stats.begin(), r.stats.end()};
}

TEST_F(OctomapIngestSource, IsRegisteredWithItsParameters) {
  const plugin::ComponentInfo* info = reg.find<MapSource>("octomap_ingest");
  ASSERT_NE(info, nullptr);
  bool has_resolution = false;
  for (const auto& d : info->params) has_resolution = has_resolution || d.name == "resolution_m";
  EXPECT_TRUE(has_resolution);
}

TEST_F(OctomapIngestSource, LoadsAMultiOriginScanIntoAMapWithFreeSpace) {
  const PointCloud scan = test::syntheticRoomScan(20000, 4, 3);
  const auto f = dir.file("scan.pcd");
  test::writePcdWithViewpoints(f, scan, PcdEncoding::BinaryCompressed);
  ParamSet p;
  p.set("resolution_m", 0.1);
  p.set("out_bt", dir.file("map.bt"));
  std::vector<double> progress;
  const MapLoadResult r = make(p)->load(
      f, Deadline::in(60), [&](double x, const std::string&) { progress.push_back(x); });
  ASSERT_TRUE(r.ok()) << r.status.reason();
  ASSERT_NE(r.map, nullptr);
  EXPECT_EQ(r.map->source, f);
  EXPECT_EQ(r.map->cloud.size(), scan.size());
  EXPECT_EQ(r.map->cloud.origins.size(), 4u);
  ASSERT_NE(r.map->octree, nullptr);
  EXPECT_DOUBLE_EQ(r.map->octree->getResolution(), 0.1);
  // the origins were in free space and every wall point is in an occupied voxel
  for (const auto& o : r.map->cloud.origins) {
    const auto* n = r.map->octree->search(o.x(), o.y(), o.z());
    ASSERT_NE(n, nullptr);
    EXPECT_FALSE(r.map->octree->isNodeOccupied(n));
  }
  // (a hit voxel may be cleared again by grazing rays of the other scans, as
  // in any OctoMap: most, not all, wall points stay occupied)
  std::size_t sampled = 0, occupied = 0;
  for (std::size_t i = 0; i < scan.size(); i += 11) {
    const auto& q = r.map->cloud.points[i];
    const auto* n = r.map->octree->search(q.x(), q.y(), q.z());
    ASSERT_NE(n, nullptr);
    ++sampled;
    occupied += r.map->octree->isNodeOccupied(n) ? 1 : 0;
  }
  EXPECT_GE(double(occupied), 0.9 * double(sampled));
  EXPECT_TRUE(r.map->bounds.contains(scan.points[0].cast<double>()));
  const auto s = statsOf(r);
  EXPECT_EQ(s.at("points_in"), double(scan.size()));
  EXPECT_EQ(s.at("points_kept"), double(scan.size()));
  EXPECT_GT(s.at("occupied_voxels"), 0.0);
  EXPECT_GT(s.at("free_voxels"), s.at("occupied_voxels"));
  ASSERT_FALSE(progress.empty());
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);

  // the written .bt loads back as a map with the same occupied voxels
  ParamSet q;
  const MapLoadResult bt = make(q)->load(dir.file("map.bt"), Deadline::in(60), {});
  ASSERT_TRUE(bt.ok()) << bt.status.reason();
  ASSERT_NE(bt.map->octree, nullptr);
  EXPECT_TRUE(bt.map->cloud.points.empty());
  EXPECT_DOUBLE_EQ(bt.map->resolution_m, 0.1);
  EXPECT_EQ(statsOf(bt).at("occupied_voxels"), s.at("occupied_voxels"));
  EXPECT_EQ(statsOf(bt).at("free_voxels"), s.at("free_voxels"));
}

TEST_F(OctomapIngestSource, VoxelDownsamplingAndOutlierRemovalReduceTheCloud) {
  auto pts = test::smallRoomPoints(6000, 8);
  pts.emplace_back(1.0f, 1.0f, 1.0f);  // an isolated speck in the middle of the room
  const auto f = dir.file("c.pcd");
  test::writePcd(f, pts, PcdEncoding::Binary);
  ParamSet p;
  p.set("resolution_m", 0.1);
  p.set("voxel_m", 0.05);
  p.set("outlier_k", std::int64_t(8));
  p.set("outlier_std", 2.0);
  p.set("build_octree", false);
  const MapLoadResult r = make(p)->load(f, Deadline::in(60), {});
  ASSERT_TRUE(r.ok()) << r.status.reason();
  const auto s = statsOf(r);
  EXPECT_GT(s.at("merged_voxel"), 0.0);
  EXPECT_GE(s.at("dropped_outlier"), 1.0);
  EXPECT_EQ(s.at("points_kept"), double(r.map->cloud.size()));
  EXPECT_EQ(r.map->octree, nullptr);
  for (const auto& q : r.map->cloud.points) {
    EXPECT_GT((q - Eigen::Vector3f(1, 1, 1)).norm(), 0.05f) << "the speck survived";
  }
}

TEST_F(OctomapIngestSource, CropBoxKeepsOnlyPointsInside) {
  const auto f = dir.file("c.pcd");
  const auto pts = test::smallRoomPoints(3000, 8);
  test::writePcd(f, pts, PcdEncoding::Binary);
  const auto below = std::count_if(pts.begin(), pts.end(),
                                   [](const Eigen::Vector3f& q) { return q.z() < -0.999f; });
  ASSERT_GE(below, 1000);  // the floor at z = -1 is every third point
  ParamSet p;
  p.set("crop", true);
  p.set("crop_min", Eigen::Vector3d(-3, -3, -0.999));
  p.set("crop_max", Eigen::Vector3d(3, 3, 3));
  p.set("build_octree", false);
  const MapLoadResult r = make(p)->load(f, Deadline::in(60), {});
  ASSERT_TRUE(r.ok()) << r.status.reason();
  for (const auto& q : r.map->cloud.points) EXPECT_GE(q.z(), -0.999f);
  EXPECT_EQ(statsOf(r).at("dropped_crop"), double(below));
}

TEST_F(OctomapIngestSource, StockInsertionModeGivesTheSameMap) {
  const PointCloud scan = test::syntheticRoomScan(8000, 2, 4);
  const auto f = dir.file("scan.pcd");
  test::writePcdWithViewpoints(f, scan, PcdEncoding::Binary);
  ParamSet p;
  p.set("resolution_m", 0.1);
  const auto fast = make(p)->load(f, Deadline::in(60), {});
  p.set("insertion", std::string("stock"));
  const auto stock = make(p)->load(f, Deadline::in(60), {});
  ASSERT_TRUE(fast.ok() && stock.ok()) << fast.status.reason() << stock.status.reason();
  EXPECT_EQ(statsOf(fast).at("occupied_voxels"), statsOf(stock).at("occupied_voxels"));
  EXPECT_EQ(statsOf(fast).at("free_voxels"), statsOf(stock).at("free_voxels"));
}

TEST_F(OctomapIngestSource, ExpiredDeadlineIsAResult) {
  const auto f = dir.file("c.pcd");
  test::writePcd(f, test::smallRoomPoints(3000, 8), PcdEncoding::Binary);
  const MapLoadResult r = make({})->load(f, Deadline::in(-1), {});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status.reason().find("deadline"), std::string::npos) << r.status.reason();
}

TEST_F(OctomapIngestSource, LoadsTheRealRoomScan) {
  const std::string path = aerondt::test::realDataPath("room_scan1.pcd");
  AERONDT_NEED_REAL_DATA(path);
  ParamSet p;
  p.set("resolution_m", 0.2);  // coarse: keeps the test fast
  const MapLoadResult r = make(p)->load(path, Deadline::in(60), {});
  ASSERT_TRUE(r.ok()) << r.status.reason();
  EXPECT_GT(r.map->cloud.size(), 100000u);
  EXPECT_GT(statsOf(r).at("free_voxels"), statsOf(r).at("occupied_voxels"));
}

}  // namespace
}  // namespace aerondt

namespace aerondt {
namespace {

TEST_F(OctomapIngestSource, TheRegionGrowingCloudIsInMillimetres) {
  // PCL's region_growing_tutorial.pcd holds a ~5 m scene in mm, ~15 m from
  // its viewpoint: in metres it is outside any octree, and the error says so
  const std::string path = aerondt::test::realDataPath("region_growing_tutorial.pcd");
  AERONDT_NEED_REAL_DATA(path);
  ParamSet p;
  p.set("resolution_m", 0.1);
  const MapLoadResult as_m = make(p)->load(path, Deadline::in(60), {});
  EXPECT_FALSE(as_m.ok());
  EXPECT_NE(as_m.status.reason().find("millimetres"), std::string::npos) << as_m.status.reason();
  p.set("scale", 0.001);
  const MapLoadResult as_mm = make(p)->load(path, Deadline::in(60), {});
  ASSERT_TRUE(as_mm.ok()) << as_mm.status.reason();
  EXPECT_LT(as_mm.map->bounds.sizes().maxCoeff(), 30.0);
  EXPECT_GT(statsOf(as_mm).at("occupied_voxels"), 1000.0);
}

}  // namespace
}  // namespace aerondt
