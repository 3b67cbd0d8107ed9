#include "aerondt/sim/lidar.hpp"

#include "aerondt/core/error.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace aerondt::sim {

void validate(const ScanOptions& o) {
  AERONDT_THROW_UNLESS(o.points >= 100 && o.points <= 5000000, "--points", o.points,
                       "(expected 100..5000000)");
  AERONDT_THROW_UNLESS(
      std::isfinite(o.range_noise_m) && o.range_noise_m >= 0 && o.range_noise_m <= 0.5,
      "range noise", o.range_noise_m, "m (expected 0..0.5)");
  AERONDT_THROW_UNLESS(std::isfinite(o.dropout) && o.dropout >= 0 && o.dropout < 0.95, "dropout",
                       o.dropout, "(expected 0 <= dropout < 0.95)");
  AERONDT_THROW_UNLESS(o.min_range_m >= 0 && o.max_range_m > o.min_range_m && o.max_range_m <= 1000,
                       "range limits", o.min_range_m, o.max_range_m,
                       "m (expected 0 <= min < max <= 1000 m)");
}

ScanResult scanWorld(const World& world, const ScanOptions& o, const Deadline& deadline,
                     const ProgressFn& progress) {
  validate(o);
  AERONDT_THROW_UNLESS(!world.scan_poses.empty(), "world", world.name, "has no <scan_pose>");
  ScanResult r;
  r.points.reserve(static_cast<std::size_t>(o.points));
  r.first_viewpoint = world.scan_poses.front().position;
  r.first_orientation = Eigen::Quaterniond(
      Eigen::AngleAxisd(world.scan_poses.front().yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  double wsum = 0;
  for (const auto& p : world.scan_poses) wsum += p.weight;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t pi = 0; pi < world.scan_poses.size(); ++pi) {
    const ScanPose& sp = world.scan_poses[pi];
    const long rays = std::lround(static_cast<double>(o.points) * sp.weight / wsum / (1.0 - o.dropout));
    const double s0 = std::sin(sp.v_fov_min_deg * M_PI / 180.0);
    const double s1 = std::sin(sp.v_fov_max_deg * M_PI / 180.0);
    const double yaw = sp.yaw_deg * M_PI / 180.0;
    const Eigen::Vector3f vp = sp.position.cast<float>();
    for (long i = 0; i < rays; ++i) {
      if ((i & 4095) == 0) {
        if (deadline.expired()) {
          r.completed = false;
          return r;
        }
        if (progress) {
          progress((static_cast<double>(pi) + static_cast<double>(i) / rays) /
                       static_cast<double>(world.scan_poses.size()),
                   "scan " + sp.name);
        }
      }
      // Spherical Fibonacci lattice over the elevation band, jittered.
      const double sz = s0 + (s1 - s0) * (i + uni(rng)) / rays;
      const double az = yaw + golden * i + 0.002 * noise(rng);
      const double c = std::sqrt(std::max(0.0, 1.0 - sz * sz));
      const Eigen::Vector3d d(c * std::cos(az), c * std::sin(az), sz);
      ++r.rays;
      const Hit h = world.raycast(sp.position, d, o.max_range_m);
      if (h.primitive < 0 || h.t < o.min_range_m) continue;
      if (uni(rng) < o.dropout) continue;
      if (std::abs(h.normal.dot(d)) < o.grazing_cos) continue;
      const double range = h.t + o.range_noise_m * noise(rng);
      const Eigen::Vector3f p = (sp.position + range * d).cast<float>();
      r.points.push_back({p.x(), p.y(), p.z(), vp.x(), vp.y(), vp.z()});
    }
  }
  if (progress) progress(1.0, "scan done");
  return r;
}

void writePcd(const ScanResult& scan, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  const Eigen::Vector3d& v = scan.first_viewpoint;
  const Eigen::Quaterniond& q = scan.first_orientation;
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\n"
    << "VERSION 0.7\nFIELDS x y z vp_x vp_y vp_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\n"
    << "COUNT 1 1 1 1 1 1\nWIDTH " << scan.points.size() << "\nHEIGHT 1\n"
    << "VIEWPOINT " << v.x() << ' ' << v.y() << ' ' << v.z() << ' ' << q.w() << ' ' << q.x()
    << ' ' << q.y() << ' ' << q.z() << "\nPOINTS " << scan.points.size() << "\nDATA binary\n";
  const std::string header = h.str();
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  static_assert(sizeof(ScanPoint) == 24, "packed PCD layout");
  out.write(reinterpret_cast<const char*>(scan.points.data()),
            static_cast<std::streamsize>(scan.points.size() * sizeof(ScanPoint)));
  if (!out) throw std::runtime_error("write failed for '" + path + "'");
}

}  // namespace aerondt::sim
