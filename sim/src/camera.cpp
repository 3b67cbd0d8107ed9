// Ray-cast rendering. No OpenCV here: marker textures and PNG writing are in
// image_io.cpp.
#include "aerondt/sim/camera.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace aerondt::sim {

Eigen::Isometry3d cameraPoseFromBody(const Eigen::Vector3d& position, double roll, double pitch,
                                     double yaw) {
  const Eigen::Matrix3d R_wb = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  Eigen::Matrix3d R_bc;  // columns: camera x, y, z in body axes
  R_bc.col(0) = Eigen::Vector3d(0, -1, 0);
  R_bc.col(1) = Eigen::Vector3d(0, 0, -1);
  R_bc.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_wb * R_bc;
  T.translation() = position;
  return T;
}

GrayImage renderImage(const World& world, const CameraIntrinsics& K,
                      const Eigen::Isometry3d& T_wc, const RenderOptions& opts) {
  GrayImage img;
  img.width = K.width;
  img.height = K.height;
  img.pixels.assign(static_cast<std::size_t>(K.width) * static_cast<std::size_t>(K.height), 0);
  std::vector<MarkerTexture> textures;
  textures.reserve(world.markers.size());
  for (const auto& m : world.markers) textures.push_back(markerTexture(m.dictionary, m.id));
  std::mt19937_64 rng(opts.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Matrix3d R = T_wc.linear();
  const Eigen::Vector3d o = T_wc.translation();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d dc((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      const Eigen::Vector3d d = (R * dc).normalized();
      const Hit h = world.raycast(o, d, opts.max_range_m);
      double value = 0.0;
      if (h.primitive >= 0) {
        const double shade = opts.ambient + (1.0 - opts.ambient) * std::abs(h.normal.dot(d));
        double albedo = world.primitives[static_cast<std::size_t>(h.primitive)].material.albedo;
        for (std::size_t k = 0; k < world.markers.size(); ++k) {
          const Marker& m = world.markers[k];
          const Eigen::Vector3d z = m.R_world_marker.col(2);
          const double denom = d.dot(z);
          if (denom >= -1e-9) continue;  // seen from behind
          const double tm = (m.position - o).dot(z) / denom;
          if (tm <= 0 || tm > h.t + 3e-3) continue;  // hidden behind something
          const Eigen::Vector3d q = o + tm * d - m.position;
          const MarkerTexture& tex = textures[k];
          const double side = m.size_m * tex.modules / (tex.modules - 2.0);
          const double mu = q.dot(m.R_world_marker.col(0)) / side + 0.5;
          const double mv = 0.5 - q.dot(m.R_world_marker.col(1)) / side;
          if (mu < 0 || mu >= 1 || mv < 0 || mv >= 1) continue;
          const int col = std::min(tex.modules - 1, static_cast<int>(mu * tex.modules));
          const int row = std::min(tex.modules - 1, static_cast<int>(mv * tex.modules));
          albedo = tex.values[static_cast<std::size_t>(row * tex.modules + col)] > 127 ? 0.95 : 0.04;
          break;
        }
        value = 255.0 * albedo * shade;
      }
      value += opts.noise_std * noise(rng);
      img.pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(K.width) +
                 static_cast<std::size_t>(u)] =
          static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
    }
  }
  return img;
}

}  // namespace aerondt::sim
