// Targets from the four real PCL clouds in shared/data/real (issue 14),
// through the whole pipeline a user runs (`aerondt targets`: octomap_ingest
// with the frame options, then surface_targets), each cloud with the options
// the README's table gives. Per cloud: at least the counted number of targets
// on every visible wall (walls and counts found once by looking, see each
// test), every target within 5 mm of its local least-squares plane and its
// normal within 3 deg of that plane's, and the reasons summed.
#include "aerondt/interfaces/map_source.hpp"
#include "extractor_fixture.hpp"
#include "octomap_ingest.hpp"

#include "real_data.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <iostream>

namespace aerondt::test {
namespace {

using octomap_ingest::IngestConfig;
using octomap_ingest::UpAxis;

std::shared_ptr<WorldMap> ingest(const std::string& path, IngestConfig c, double resolution_m = 0.1) {
  c.resolution_m = resolution_m;
  octomap_ingest::OctomapIngest src(std::move(c));
  MapLoadResult r = src.load(path, Deadline::in(120), {});
  EXPECT_TRUE(r.ok()) << r.status;
  return r.map;
}

/// A wall as counted by looking: its outward normal and offset (n.p = d) in the map frame.
struct Wall {
  const char* name;
  Eigen::Vector3d normal;
  double offset_m;
  int at_least;
};

int onWall(const ExtractionResult& r, const Wall& w, double within_m = 0.15) {
  int n = 0;
  for (const Target& t : r.targets) {
    if (std::abs(w.normal.normalized().dot(t.position) - w.offset_m) < within_m &&
        angleDeg(t.normal, w.normal) < 10.0)
      ++n;
  }
  return n;
}

/// Every target on its local plane (5 mm) with its normal (3 deg): a
/// least-squares plane of the map's cleaned points within the fit radius the
/// target reports (`fit_radius_m`: the normal radius, wider where the scan's
/// noise needs it; at least `radius_m`), made robust here on its own terms:
/// three passes keeping the points within 3 sigma (from the median absolute
/// distance) of the previous plane, the first being the target's, so a desk
/// below a wall or a shelf beside it does not tilt the reference.
void expectOnLocalPlane(const WorldMap& map, const ExtractionResult& r, double radius_m) {
  for (const Target& t : r.targets) {
    double fit_r = radius_m;
    if (auto it = t.metadata.find("fit_radius_m"); it != t.metadata.end()) fit_r = std::stod(it->second);
    EXPECT_GE(fit_r, radius_m - 1e-9) << t.id;
    EXPECT_LE(fit_r, 4.0 * radius_m + 1e-9) << t.id << ": local means local";
    std::vector<Eigen::Vector3d> near;
    for (const auto& p : map.cloud.points) {
      if ((p.cast<double>() - t.position).squaredNorm() < fit_r * fit_r) near.push_back(p.cast<double>());
    }
    ASSERT_GE(near.size(), 4u) << t.id;
    // Starts from the target's own plane: a wrong normal still leaves most
    // of the wall within 3 sigma, and the refit finds the tilt.
    Eigen::Vector3d n = t.normal.normalized(), c = t.position;
    double rms = 0;
    std::size_t used = 0;
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<double> dist;
      for (const auto& p : near) dist.push_back(std::abs(n.dot(p - c)));
      std::vector<double> sorted = dist;
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
      const double band = std::max(3.0 * 1.4826 * sorted[sorted.size() / 2], 1e-4);
      Eigen::Vector3d c2 = Eigen::Vector3d::Zero();
      std::vector<const Eigen::Vector3d*> use;
      for (std::size_t i = 0; i < near.size(); ++i) {
        if (dist[i] <= band) use.push_back(&near[i]);
      }
      if (use.size() < 4) break;
      for (const auto* p : use) c2 += *p;
      c2 /= static_cast<double>(use.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const auto* p : use) cov += (*p - c2) * (*p - c2).transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / static_cast<double>(use.size()));
      n = es.eigenvectors().col(0);
      c = c2;
      rms = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
      used = use.size();
    }
    EXPECT_LT(std::abs(n.dot(t.position - c)), 0.005) << t.id << " at " << t.position.transpose();
    EXPECT_LT(std::min(angleDeg(n, t.normal), angleDeg(-n, t.normal)), 3.0)
        << t.id << " at " << t.position.transpose() << ": " << used << " of " << near.size()
        << " points within " << fit_r << " m, rms " << rms;
  }
}

void print(const char* name, const WorldMap& map, const ExtractionResult& r) {
  std::cout << name << ": " << map.cloud.size() << " points, " << r.targets.size() << " targets;";
  for (const auto& [k, n] : r.rejected_by_reason) std::cout << " " << k << "=" << n;
  std::cout << "\n";
  if (std::getenv("AERONDT_PRINT_TARGETS") != nullptr) {
    for (const Target& t : r.targets)
      std::cout << "  " << t.id << " " << t.position.transpose() << " n " << t.normal.transpose() << "\n";
  }
}

const std::map<std::string, std::string> kRoomParams = {{"sample_voxel_m", "0.05"},
                                                        {"normal_radius_m", "0.15"},
                                                        {"spacing_m", "0.5"},
                                                        {"max_residual_m", "0.01"},
                                                        {"plane_distance_m", "0.02"},
                                                        {"cylinder_distance_m", "0.02"}};

TEST(RealScans, RoomScan1) {
  const std::string path = realDataPath("room_scan1.pcd");
  AERONDT_NEED_REAL_DATA(path);
  const auto map = ingest(path, {});
  ASSERT_TRUE(map);
  const ExtractionResult r = makeExtractor(kRoomParams)->extract(*map, Deadline::in(120), {});
  ASSERT_TRUE(r.ok()) << r.status;
  print("room_scan1", *map, r);
  expectOnLocalPlane(*map, r, 0.15);
  // Walls counted by looking at a top view of the cloud (points in x-y,
  // coloured by z, 1 m grid; the scanner at 0,0): a room of about 5 x 4.6 m
  // with its west wall at x = -2.6, south wall at y = -1.5 and north wall at
  // y = 3.1-3.2 (a cabinet front 0.4 m before part of it); to the east it
  // opens into sparse far returns (3-15 m, rings too far apart for a
  // footprint). The plane models found agree (AERONDT_TARGETS_DEBUG=1). The
  // counts are under what the run gives (6, 9, 7).
  for (const Wall& w : {Wall{"west", {1, 0, 0}, -2.6, 2}, Wall{"south", {0, 1, 0}, -1.5, 5},
                        Wall{"north", {0, -1, 0}, -3.15, 3}}) {
    EXPECT_GE(onWall(r, w), w.at_least) << w.name << " wall";
  }
  EXPECT_GT(r.rejected_by_reason.at("inclination"), 50);  // floor and ceiling
}

TEST(RealScans, KinectFrameWithItsUpAxis) {
  // Camera frame z forward, y down; its VIEWPOINT (w=0, x=1: 180 deg about x)
  // turns y up, so --up y.
  const std::string path = realDataPath("kinect_capture0002.pcd");
  AERONDT_NEED_REAL_DATA(path);
  IngestConfig c;
  c.frame.up = UpAxis::PlusY;
  const auto map = ingest(path, c);
  ASSERT_TRUE(map);
  auto params = kRoomParams;
  params["sample_voxel_m"] = "0.03";
  params["normal_radius_m"] = "0.09";
  // Dense candidates: each patch below is a few decimetres wide.
  params["spacing_m"] = "0.1";
  const ExtractionResult r = makeExtractor(params)->extract(*map, Deadline::in(120), {});
  ASSERT_TRUE(r.ok()) << r.status;
  print("kinect_capture0002", *map, r);
  expectOnLocalPlane(*map, r, 0.09);
  // Walls counted by looking: the frame's depth and normal images (640 x 480,
  // normals from pixel neighbours), then every pixel labelled by the plane
  // models AERONDT_TARGETS_DEBUG=1 prints (map frame x, z, -y of the
  // camera's). In view: (1) the back wall, upper centre and right of the
  // image, 2.3-3.0 m away behind a desk; (2) the front of a box standing on
  // the floor, about 0.47 x 0.5 m at 1.9-2.0 m; (3) the desk's front, 0.15 m
  // behind the box's, in two patches (0.36 x 0.22 m behind the box's top,
  // 0.42 x 0.36 m at the lower right). Not walls: the floor (a probe cannot
  // reach it: inclination), a bookcase at the left (shelf edges and book
  // spines, no patch of the footprint's size), a plant. Kinect depth is
  // quantized in steps of ~1.8 cm at 2.5 m (the terraces of the normal
  // image): the wall's RMS about its local plane is 1-1.3 cm.
  const Wall back{"back wall", {-0.305, -0.950, -0.069}, -2.490, 10};
  const Wall box{"box front", {-0.343, -0.939, -0.024}, -1.896, 3};
  const Wall desk{"desk front", {-0.302, -0.951, -0.074}, -2.043, 1};
  // The stand-off (cage sphere 0.35 m at 0.5 m) must lie in known free space,
  // and one frame knows only its frustum (57 x 43 deg): at 2 m from the
  // camera a sphere fits only within 0.5 m of the optical axis, below the
  // wall's visible part and clear of the desk. With unknown space occupied
  // (the default) only the box's front keeps its stand-off in view; the run
  // gives 5 there.
  EXPECT_GE(onWall(r, box, 0.06), box.at_least) << box.name;
  ASSERT_TRUE(r.rejected_by_reason.count("inclination"));
  for (const auto& q : r.rejected) {
    if (q.reason == "inclination") {
      EXPECT_GT(std::abs(q.normal.z()), 0.5);
    }
  }
  // Unknown space taken as free (a user who knows the room is open around
  // the frame): every surface above gets targets; the run gives 17, 7, 1.
  params["unknown_is_occupied"] = "false";
  const ExtractionResult open = makeExtractor(params)->extract(*map, Deadline::in(120), {});
  ASSERT_TRUE(open.ok()) << open.status;
  print("kinect_capture0002, unknown free", *map, open);
  expectOnLocalPlane(*map, open, 0.09);
  for (const Wall& w : {back, box, desk}) EXPECT_GE(onWall(open, w, 0.06), w.at_least) << w.name;
  // The same candidates (same seed and spacing): what the open run accepts
  // the default run turned away for its stand-off or corridor only, never
  // for noise.
  int matched = 0;
  for (const Target& t : open.targets) {
    for (const auto& q : r.rejected) {
      if ((q.position - t.position).norm() > 1e-6) continue;
      ++matched;
      EXPECT_TRUE(q.reason == "standoff_blocked" || q.reason == "corridor_blocked")
          << t.id << " at " << t.position.transpose() << ": " << q.reason << " (" << q.detail << ")";
    }
  }
  EXPECT_EQ(matched + static_cast<int>(r.targets.size()), static_cast<int>(open.targets.size()));
}

TEST(RealScans, RegionGrowingTutorialInMillimetres) {
  const std::string path = realDataPath("region_growing_tutorial.pcd");
  AERONDT_NEED_REAL_DATA(path);
  IngestConfig c;
  c.scale = 0.001;
  const auto map = ingest(path, c);
  ASSERT_TRUE(map);
  auto params = kRoomParams;
  params["sample_voxel_m"] = "0.02";
  params["normal_radius_m"] = "0.06";
  params["spacing_m"] = "0.15";
  const ExtractionResult r = makeExtractor(params)->extract(*map, Deadline::in(120), {});
  ASSERT_TRUE(r.ok()) << r.status;
  print("region_growing_tutorial", *map, r);
  expectOnLocalPlane(*map, r, 0.06);
  // Walls counted from the plane models (AERONDT_TARGETS_DEBUG=1) and a top
  // view: two vertical walls in view, n = (0.44 -0.90 0) at d = -7.07 m and
  // n = (-0.90 -0.43 0) at d = -2.40 m; the rest is the floor (normal -z in
  // this file's frame, 14 m below the viewpoint: no --up changes that) and
  // clutter. The run puts 3 and 1 targets on them.
  for (const Wall& w : {Wall{"left", {0.438, -0.899, 0}, -7.066, 2}, Wall{"right", {-0.902, -0.432, 0}, -2.396, 1}}) {
    EXPECT_GE(onWall(r, w), w.at_least) << w.name << " wall";
  }
}

TEST(RealScans, TerrainWithAutoOffset) {
  // UTM: easting ~5e5, northing ~5.4e6 m; --offset auto moves it by its
  // (rounded) bounding-box centre before voxelising; the airborne sensor
  // is put 300 m above that centre. Ground is no place for a wall probe:
  // every candidate is turned away by inclination (or sparseness).
  const std::string path = realDataPath("terrain_csite2_utm.pcd");
  AERONDT_NEED_REAL_DATA(path);
  IngestConfig c;
  c.frame.offset_auto = true;
  c.origin = Eigen::Vector3f(0, 0, 300);
  const auto map = ingest(path, c, 1.0);  // km-sized: 1 m voxels keep it to a second
  ASSERT_TRUE(map);
  EXPECT_GT(map->source_offset.x(), 1e5);
  EXPECT_GT(map->source_offset.y(), 1e6);
  // A map point goes back to the file's frame exactly (double offset).
  const Eigen::Vector3d p = map->cloud.points.front().cast<double>();
  EXPECT_NEAR((map->sourceFromMap(p) - p - map->source_offset).norm(), 0.0, 1e-9);
  auto params = kRoomParams;
  params["sample_voxel_m"] = "0.5";
  params["normal_radius_m"] = "1.5";
  params["spacing_m"] = "5";
  params["probe_footprint_radius_m"] = "1";
  const ExtractionResult r = makeExtractor(params)->extract(*map, Deadline::in(120), {});
  ASSERT_TRUE(r.ok()) << r.status;
  print("terrain_csite2_utm", *map, r);
  expectOnLocalPlane(*map, r, 1.5);
  EXPECT_GT(r.rejected.size(), 100u);
  EXPECT_GT(r.rejected_by_reason.count("inclination") ? r.rejected_by_reason.at("inclination") : 0, 50);
}

}  // namespace
}  // namespace aerondt::test
