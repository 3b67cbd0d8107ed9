// Camera rendering: markers drawn where they are declared, detectable by
// OpenCV's ArUco detector at the projected pixel; deterministic noise.
#include "aerondt/sim/camera.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>

namespace aerondt::sim {
namespace {

TEST(Camera, MarkerIsDetectedWhereItProjects) {
  const World w = loadWorld("paper_duct");
  const CameraIntrinsics K;
  // 0.5 m in front of marker 1 (at y = -0.30, z = 1.50), looking along +x.
  const Eigen::Isometry3d T = cameraPoseFromBody(Eigen::Vector3d(1.5, -0.2, 1.45), 0, 0, 0);
  const GrayImage img = renderImage(w, K, T);
  cv::Mat m(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::aruco::detectMarkers(m, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), corners, ids);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0], 1);
  // Expected centre: project the marker position.
  const Eigen::Vector3d pc = T.inverse() * Eigen::Vector3d(1.999, -0.30, 1.50);
  const double u = K.fx * pc.x() / pc.z() + K.cx, v = K.fy * pc.y() / pc.z() + K.cy;
  cv::Point2f c(0, 0);
  for (const auto& p : corners[0]) c += p * 0.25f;
  EXPECT_NEAR(c.x, u, 2.0);
  EXPECT_NEAR(c.y, v, 2.0);
  // Side length 0.12 m at 0.5 m -> 120 px.
  EXPECT_NEAR(cv::norm(corners[0][0] - corners[0][1]), K.fx * 0.12 / pc.z(), 3.0);
  // OpenCV's first corner is the marker's top-left: world +y side, top.
  EXPECT_LT(corners[0][0].x, c.x);
  EXPECT_LT(corners[0][0].y, c.y);
}

TEST(Camera, DeterministicAndShaded) {
  const World w = loadWorld("paper_duct");
  CameraIntrinsics K;
  K.width = 64;
  K.height = 48;
  K.cx = 31.5;
  K.cy = 23.5;
  K.fx = K.fy = 50;
  const Eigen::Isometry3d T = cameraPoseFromBody(Eigen::Vector3d(0.5, 0, 1.4), 0, 0, 0);
  const GrayImage a = renderImage(w, K, T), b = renderImage(w, K, T);
  EXPECT_EQ(a.pixels, b.pixels);
  // Duct face straight ahead, facing the camera: albedo 0.7 fully lit.
  EXPECT_NEAR(a.at(32, 24), 0.70 * 255, 8);
}

}  // namespace
}  // namespace aerondt::sim
