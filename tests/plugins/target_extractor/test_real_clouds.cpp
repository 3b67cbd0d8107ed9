// surface_targets on the real PCL clouds in shared/data/real (skipped when
// absent): extraction runs, targets sit on the scan with normals facing the
// scanner, and the wall targets of room_scan1 agree with their neighbours.
#include "extractor_fixture.hpp"
#include "synthetic_scene.hpp"

#include "real_data.hpp"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <iostream>

namespace aerondt::test {
namespace {

struct Loaded {
  std::shared_ptr<WorldMap> map;
  pcl::PointCloud<pcl::PointXYZ>::Ptr raw{new pcl::PointCloud<pcl::PointXYZ>};
};

/// Loads a PCD with its VIEWPOINT as sensor origin; OctoMap at 0.1 m.
/// `scale` converts the file's units to metres.
std::optional<Loaded> load(const std::string& name, float scale = 1.0f) {
  const std::string path = realDataPath(name);
  if (!std::filesystem::exists(path)) return std::nullopt;
  Loaded l;
  if (pcl::io::loadPCDFile(path, *l.raw) != 0) return std::nullopt;
  for (auto& p : l.raw->points) p.getVector3fMap() *= scale;
  l.map = std::make_shared<WorldMap>();
  l.map->source = path;
  for (const auto& p : l.raw->points) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) l.map->cloud.points.emplace_back(p.x, p.y, p.z);
  }
  l.map->cloud.origins.push_back(l.raw->sensor_origin_.head<3>() * scale);
  buildOctree(*l.map, 0.1);
  return l;
}

const std::map<std::string, std::string> kRealParams = {{"sample_voxel_m", "0.05"},
                                                        {"normal_radius_m", "0.15"},
                                                        {"spacing_m", "0.5"},
                                                        {"max_residual_m", "0.01"},
                                                        {"plane_distance_m", "0.02"},
                                                        {"cylinder_distance_m", "0.02"}};

void expectOnScanFacingOrigin(const Loaded& l, const ExtractionResult& r) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(l.raw);
  const Eigen::Vector3d origin = l.map->cloud.origins[0].cast<double>();
  for (const Target& t : r.targets) {
    std::vector<int> idx(1);
    std::vector<float> d2(1);
    ASSERT_EQ(tree.nearestKSearch(pcl::PointXYZ(float(t.position.x()), float(t.position.y()), float(t.position.z())),
                                  1, idx, d2),
              1);
    // On the scan: within a sample voxel's half diagonal of a real return.
    EXPECT_LT(std::sqrt(d2[0]), 0.05) << t.id;
    EXPECT_GT(t.normal.dot(origin - t.position), 0.0) << t.id << " faces away from the scanner";
    EXPECT_LE(std::abs(t.normal.z()), 0.5 + 1e-9) << t.id;
  }
}

TEST(RealClouds, RoomScan1WallTargets) {
  AERONDT_NEED_REAL_DATA(realDataPath("room_scan1.pcd"));
  const auto l = load("room_scan1.pcd");
  ASSERT_TRUE(l) << "room_scan1.pcd cannot be read";
  const ExtractionResult r = makeExtractor(kRealParams)->extract(*l->map, Deadline::in(60), {});
  std::cout << "room_scan1: " << r.targets.size() << " targets;";
  for (const auto& [k, n] : r.rejected_by_reason) std::cout << " " << k << "=" << n;
  std::cout << "\n";
  ASSERT_TRUE(r.ok()) << r.status.reason();
  EXPECT_GE(r.targets.size(), 10u);
  expectOnScanFacingOrigin(*l, r);
  // Consistent normals: targets on the same fitted wall share its normal.
  int planes = 0;
  for (const Target& t : r.targets) planes += t.surface == SurfaceType::Plane ? 1 : 0;
  EXPECT_GE(planes, static_cast<int>(r.targets.size()) * 8 / 10);
  for (std::size_t i = 0; i < r.targets.size(); ++i) {
    for (std::size_t j = i + 1; j < r.targets.size(); ++j) {
      const Target &a = r.targets[i], &b = r.targets[j];
      // Neighbours on one plane (close, and each on the other's plane) agree within 10 deg.
      if ((a.position - b.position).norm() < 0.8 && std::abs(a.normal.dot(b.position - a.position)) < 0.02 &&
          std::abs(b.normal.dot(a.position - b.position)) < 0.02) {
        EXPECT_LT(angleDeg(a.normal, b.normal), 10.0) << a.id << " vs " << b.id;
      }
    }
  }
  ASSERT_TRUE(r.rejected_by_reason.count("inclination"));  // the floor
}

TEST(RealClouds, RegionGrowingTutorialRuns) {
  // Its coordinates are millimetres (extent 5.2 x 7.6 x 1.9 thousand units,
  // 12.8-14.7 thousand from the viewpoint): scaled to metres.
  AERONDT_NEED_REAL_DATA(realDataPath("region_growing_tutorial.pcd"));
  const auto l = load("region_growing_tutorial.pcd", 0.001f);
  ASSERT_TRUE(l) << "region_growing_tutorial.pcd cannot be read";
  auto params = kRealParams;
  params["sample_voxel_m"] = "0.02";
  params["normal_radius_m"] = "0.06";
  params["spacing_m"] = "0.15";
  const ExtractionResult r = makeExtractor(params)->extract(*l->map, Deadline::in(60), {});
  std::cout << "region_growing_tutorial: " << r.targets.size() << " targets;";
  for (const auto& [k, n] : r.rejected_by_reason) std::cout << " " << k << "=" << n;
  std::cout << "\n";
  ASSERT_TRUE(r.ok()) << r.status.reason();
  EXPECT_FALSE(r.rejected.empty());
  expectOnScanFacingOrigin(*l, r);
}

}  // namespace
}  // namespace aerondt::test
