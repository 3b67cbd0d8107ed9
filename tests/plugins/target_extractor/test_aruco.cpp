// ArUco targets from images synthesized with OpenCV's own marker generation,
// warped into cameras of known intrinsics and pose (works without the sim).
#include "extractor_fixture.hpp"
#include "synthetic_scene.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>

namespace aerondt::test {
namespace {

namespace fs = std::filesystem;

struct Marker {
  int id;
  Eigen::Vector3d centre;
  Eigen::Vector3d x_axis, y_axis;  ///< in the wall; z = x cross y points out of the face
};

struct Cam {
  int width = 800, height = 600;
  double f = 600, cx = 400, cy = 300;
  Eigen::Matrix4d T_world_camera = Eigen::Matrix4d::Identity();
};

/// OpenCV camera (z forward, x right, y down) at `eye` looking at `at`.
Cam lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& at) {
  Cam c;
  const Eigen::Vector3d z = (at - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  c.T_world_camera.topLeftCorner<3, 3>() << x, y, z;
  c.T_world_camera.topRightCorner<3, 1>() = eye;
  return c;
}

cv::Point2f project(const Cam& c, const Eigen::Vector3d& p_world) {
  const Eigen::Matrix3d R = c.T_world_camera.topLeftCorner<3, 3>();
  const Eigen::Vector3d p = R.transpose() * (p_world - c.T_world_camera.topRightCorner<3, 1>());
  return {static_cast<float>(c.f * p.x() / p.z() + c.cx), static_cast<float>(c.f * p.y() / p.z() + c.cy)};
}

/// Renders the markers (with a white quiet zone) onto a grey wall image.
cv::Mat render(const Cam& c, const std::vector<Marker>& markers, double length_m) {
  cv::Mat img(c.height, c.width, CV_8UC1, cv::Scalar(150));
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const int side = 240, pad = 48, canvas_px = side + 2 * pad;
  for (const Marker& m : markers) {
    cv::Mat canvas(canvas_px, canvas_px, CV_8UC1, cv::Scalar(255));
    cv::Mat tag;
    cv::aruco::drawMarker(dict, m.id, side, tag, 1);
    tag.copyTo(canvas(cv::Rect(pad, pad, side, side)));
    const double h = 0.5 * length_m * canvas_px / side;  // canvas half-extent, m
    const std::vector<cv::Point2f> src = {{0, 0}, {float(canvas_px), 0}, {float(canvas_px), float(canvas_px)},
                                          {0, float(canvas_px)}};
    const std::vector<cv::Point2f> dst = {project(c, m.centre - h * m.x_axis + h * m.y_axis),
                                          project(c, m.centre + h * m.x_axis + h * m.y_axis),
                                          project(c, m.centre + h * m.x_axis - h * m.y_axis),
                                          project(c, m.centre - h * m.x_axis - h * m.y_axis)};
    cv::warpPerspective(canvas, img, cv::getPerspectiveTransform(src, dst), img.size(), cv::INTER_LINEAR,
                        cv::BORDER_TRANSPARENT);
  }
  return img;
}

class ArucoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("aerondt_aruco_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void writeImages(const std::vector<Cam>& cams, const std::vector<Marker>& markers, double length_m) {
    nlohmann::json j = nlohmann::json::array();
    for (std::size_t i = 0; i < cams.size(); ++i) {
      const std::string name = "img" + std::to_string(i) + ".png";
      ASSERT_TRUE(cv::imwrite((dir_ / name).string(), render(cams[i], markers, length_m)));
      std::vector<double> T;
      for (int r = 0; r < 4; ++r) {
        for (int k = 0; k < 4; ++k) T.push_back(cams[i].T_world_camera(r, k));
      }
      j.push_back({{"image", name}, {"width", cams[i].width}, {"height", cams[i].height}, {"fx", cams[i].f},
                   {"fy", cams[i].f}, {"cx", cams[i].cx}, {"cy", cams[i].cy}, {"T_world_camera", T}});
    }
    std::ofstream(dir_ / "cameras.json") << j.dump(1);
  }

  ExtractionResult run(const std::string& length = "0.15") {
    return makeExtractor({{"sample_voxel_m", "0.03"},
                          {"normal_radius_m", "0.1"},
                          {"surface_targets", "false"},
                          {"images_dir", dir_.string()},
                          {"aruco_marker_length_m", length}})
        ->extract(*sharedDefaultScan(), Deadline::never(), {});
  }

  fs::path dir_;
};

TEST_F(ArucoTest, MarkersBecomeTargetsOnTheWall) {
  // Marker 3 on the wall x = 3 (face toward -x), marker 7 on the wall y = 2.5 (face -y).
  const std::vector<Marker> markers = {{3, {3.0, 0.5, 1.6}, {0, -1, 0}, {0, 0, 1}},
                                       {7, {-1.0, 2.5, 1.3}, {1, 0, 0}, {0, 0, 1}}};
  writeImages({lookAt({1.8, 0.2, 1.4}, {3.0, 0.5, 1.6}), lookAt({2.0, 1.2, 1.8}, {3.0, 0.5, 1.6}),
               lookAt({-0.7, 1.3, 1.5}, {-1.0, 2.5, 1.3})},
              markers, 0.15);
  const ExtractionResult r = run();
  ASSERT_TRUE(r.ok()) << r.status.reason();
  ASSERT_EQ(r.targets.size(), 2u);
  for (const Target& t : r.targets) {
    const Marker& m = t.id == "M3" ? markers[0] : markers[1];
    ASSERT_TRUE(t.id == "M3" || t.id == "M7") << t.id;
    EXPECT_EQ(t.source, "aruco");
    // Snapping puts the target on the fitted wall plane; what is left is the
    // in-plane error of the marker pose (sub-pixel corners: a few mm at 1-1.5 m).
    EXPECT_LT((t.position - m.centre).norm(), 0.01) << t.id << " " << t.position.transpose();
    EXPECT_LT(angleDeg(t.normal, m.x_axis.cross(m.y_axis)), 5.0) << t.id;
    EXPECT_EQ(t.surface, SurfaceType::Plane);
    EXPECT_EQ(t.metadata.at("marker_id"), t.id.substr(1));
  }
  EXPECT_EQ(r.targets[0].id == "M3" ? r.targets[0].metadata.at("views") : r.targets[1].metadata.at("views"), "2");
}

TEST_F(ArucoTest, WrongMarkerLengthIsFlaggedBySnapDistance) {
  // Declaring 0.30 m for a 0.15 m marker doubles its estimated distance: the
  // pose lands ~1.2 m behind the wall and snapping flags it.
  const std::vector<Marker> markers = {{3, {3.0, 0.5, 1.6}, {0, -1, 0}, {0, 0, 1}}};
  writeImages({lookAt({1.8, 0.2, 1.4}, {3.0, 0.5, 1.6})}, markers, 0.15);
  const ExtractionResult r = run("0.30");
  ASSERT_TRUE(r.ok()) << r.status.reason();
  ASSERT_EQ(r.targets.size() + r.rejected.size(), 1u);
  if (!r.targets.empty()) {
    ASSERT_EQ(r.targets[0].metadata.count("flags"), 1u);
    EXPECT_NE(r.targets[0].metadata.at("flags").find("snap_too_far"), std::string::npos);
  } else {
    EXPECT_EQ(r.rejected[0].reason, "no_surface");
  }
}

TEST_F(ArucoTest, BadCamerasFileIsAReason) {
  std::ofstream(dir_ / "cameras.json") << "[{\"image\": \"a.png\", \"fx\": 600}]";
  const ExtractionResult r = run();
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status.reason().find("cameras.json"), std::string::npos) << r.status.reason();
  EXPECT_NE(r.status.reason().find("fy"), std::string::npos) << r.status.reason();
  fs::remove(dir_ / "cameras.json");
  const ExtractionResult r2 = run();
  EXPECT_FALSE(r2.ok());
  EXPECT_NE(r2.status.reason().find("cameras.json"), std::string::npos) << r2.status.reason();
}

}  // namespace
}  // namespace aerondt::test
