// A pinhole camera that renders grayscale images of a world by ray casting:
// headlight Lambertian shading of each primitive's albedo, ArUco markers
// (drawn with OpenCV's marker generator) on the surfaces they are declared
// on, and seeded pixel noise. Camera frame is OpenCV's: z forward, x right,
// y down. Used by `aerondt sim render` and perception tests.
#pragma once

#include "aerondt/sim/world.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace aerondt::sim {

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 500.0, fy = 500.0;
  double cx = 319.5, cy = 239.5;
};

struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  ///< row-major
  [[nodiscard]] std::uint8_t at(int u, int v) const {
    return pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)];
  }
};

/// Marker bit pattern with a one-module white quiet zone: (bits+4)^2 values
/// (0 black, 255 white), row 0 = marker top (+y). From cv::aruco::drawMarker.
struct MarkerTexture {
  int modules = 0;
  std::vector<std::uint8_t> values;
};
[[nodiscard]] MarkerTexture markerTexture(const std::string& dictionary, int id);

/// T_world_camera (OpenCV axes) from a body-style pose: x forward, y left,
/// z up, roll/pitch/yaw in radians (R = Rz(yaw) Ry(pitch) Rx(roll)).
[[nodiscard]] Eigen::Isometry3d cameraPoseFromBody(const Eigen::Vector3d& position, double roll_rad,
                                                   double pitch_rad, double yaw_rad);

struct RenderOptions {
  unsigned seed = 1;
  double noise_std = 2.0;   ///< gray levels
  double ambient = 0.25;
  double max_range_m = 100.0;
};

[[nodiscard]] GrayImage renderImage(const World& world, const CameraIntrinsics& K,
                                    const Eigen::Isometry3d& T_world_camera,
                                    const RenderOptions& opts = {});
/// Writes a PNG; throws std::runtime_error naming the path on failure.
void writePng(const GrayImage& img, const std::string& path);

}  // namespace aerondt::sim
