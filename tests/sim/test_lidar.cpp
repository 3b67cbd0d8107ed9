// LiDAR scans: deterministic per seed, points on surfaces, options checked,
// PCD layout.
#include "aerondt/sim/lidar.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace aerondt::sim {
namespace {

TEST(Lidar, DeterministicForASeed) {
  const World w = loadWorld("paper_duct");
  ScanOptions o;
  o.points = 20000;
  const ScanResult a = scanWorld(w, o), b = scanWorld(w, o);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(0, std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(ScanPoint)));
  o.seed = 2;
  const ScanResult c = scanWorld(w, o);
  EXPECT_TRUE(c.points.size() != a.points.size() ||
              std::memcmp(a.points.data(), c.points.data(), a.points.size() * sizeof(ScanPoint)) != 0);
  // About the requested count (dropouts and grazing losses compensated in part).
  EXPECT_NEAR(static_cast<double>(a.points.size()), 20000.0, 2000.0);
}

TEST(Lidar, PointsLieOnSurfacesWithinNoise) {
  const World w = loadWorld("paper_duct");
  ScanOptions o;
  o.points = 5000;
  const ScanResult r = scanWorld(w, o);
  int off = 0;
  for (const auto& p : r.points) {
    const Closest c = w.closest(Eigen::Vector3d(p.x, p.y, p.z));
    if (std::abs(c.distance) > 5 * o.range_noise_m) ++off;
    // Every point carries the pose it was seen from.
    bool known = false;
    for (const auto& sp : w.scan_poses) {
      known = known || (Eigen::Vector3d(p.vp_x, p.vp_y, p.vp_z) - sp.position).norm() < 1e-5;
    }
    EXPECT_TRUE(known);
  }
  EXPECT_LT(off, static_cast<int>(r.points.size() / 1000 + 1));  // 5 sigma
}

TEST(Lidar, BadOptionsAreRejected) {
  ScanOptions o;
  o.points = 10;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = ScanOptions{};
  o.dropout = 1.2;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = ScanOptions{};
  o.range_noise_m = -0.1;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = ScanOptions{};
  o.max_range_m = 0.1;
  EXPECT_THROW(validate(o), std::invalid_argument);
  try {
    o = ScanOptions{};
    o.points = -5;
    validate(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--points -5"), std::string::npos);
  }
  World w = loadWorld("paper_duct");
  w.scan_poses.clear();
  EXPECT_THROW((void)scanWorld(w, ScanOptions{}), std::invalid_argument);
}

TEST(Lidar, WritesBinaryPcdWithViewpoints) {
  const World w = loadWorld("paper_duct");
  ScanOptions o;
  o.points = 1000;
  const ScanResult r = scanWorld(w, o);
  const std::string path = ::testing::TempDir() + "/aerondt_sim_scan.pcd";
  writePcd(r, path);
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  std::size_t data_bytes = 0;
  while (std::getline(in, line)) {
    header += line + "\n";
    if (line == "DATA binary") break;
  }
  EXPECT_NE(header.find("FIELDS x y z vp_x vp_y vp_z"), std::string::npos);
  EXPECT_NE(header.find("POINTS " + std::to_string(r.points.size())), std::string::npos);
  EXPECT_NE(header.find("VIEWPOINT 0.5 0 1.5 1 0 0 0"), std::string::npos) << header;
  const auto pos = in.tellg();
  in.seekg(0, std::ios::end);
  data_bytes = static_cast<std::size_t>(in.tellg() - pos);
  EXPECT_EQ(data_bytes, r.points.size() * 24);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace aerondt::sim
