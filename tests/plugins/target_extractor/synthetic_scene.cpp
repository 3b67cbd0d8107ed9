#include "synthetic_scene.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <random>

namespace aerondt::test {

double Scene::distance(const Eigen::Vector3d& p, Eigen::Vector3d* normal, int* which) const {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  int w = -1;
  for (int a = 0; a < 3; ++a) {
    const double lo = p[a] - room_min[a];
    const double hi = room_max[a] - p[a];
    if (std::abs(lo) < best) {
      best = std::abs(lo);
      n = Eigen::Vector3d::Unit(a);
      w = 2 * a;
    }
    if (std::abs(hi) < best) {
      best = std::abs(hi);
      n = -Eigen::Vector3d::Unit(a);
      w = 2 * a + 1;
    }
  }
  for (std::size_t k = 0; k < pipes.size(); ++k) {
    const Pipe& c = pipes[k];
    const Eigen::Vector3d q = p - c.point;
    const Eigen::Vector3d radial = q - c.axis * c.axis.dot(q);
    const double d = std::abs(radial.norm() - c.radius_m);
    if (d < best) {
      best = d;
      n = radial.normalized();
      w = 6 + static_cast<int>(k);
    }
  }
  if (normal) *normal = n;
  if (which) *which = w;
  return best;
}

double Scene::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  double t_best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {  // leaving the room box from inside
    if (std::abs(d[a]) < 1e-12) continue;
    const double t = ((d[a] > 0 ? room_max[a] : room_min[a]) - o[a]) / d[a];
    if (t > 0) t_best = std::min(t_best, t);
  }
  for (const Pipe& c : pipes) {
    const Eigen::Vector3d q = o - c.point;
    const Eigen::Vector3d dp = d - c.axis * c.axis.dot(d);
    const Eigen::Vector3d qp = q - c.axis * c.axis.dot(q);
    const double A = dp.squaredNorm(), B = 2 * dp.dot(qp), C = qp.squaredNorm() - c.radius_m * c.radius_m;
    const double disc = B * B - 4 * A * C;
    if (A < 1e-12 || disc < 0) continue;
    const double t = (-B - std::sqrt(disc)) / (2 * A);
    if (t > 0) t_best = std::min(t_best, t);
  }
  return std::isfinite(t_best) ? t_best : -1;
}

Scene defaultScene() {
  Scene s;
  s.pipes.push_back({{1.2, 0.8, 0}, {0, 0, 1}, 0.15});
  s.pipes.push_back({{0, -1.8, 1.2}, {1, 0, 0}, 0.10});
  s.pipes.push_back({{-2.0, 1.5, 0}, {0, 0, 1}, 0.03});
  return s;
}

void buildOctree(WorldMap& map, double resolution_m) {
  auto tree = std::make_shared<octomap::OcTree>(resolution_m);
  for (std::size_t o = 0; o < std::max<std::size_t>(1, map.cloud.origins.size()); ++o) {
    octomap::Pointcloud pc;
    for (std::size_t i = 0; i < map.cloud.size(); ++i) {
      const std::size_t oi = map.cloud.origin_index.empty() ? 0 : map.cloud.origin_index[i];
      if (oi != o) continue;
      const auto& p = map.cloud.points[i];
      pc.push_back(p.x(), p.y(), p.z());
    }
    const Eigen::Vector3f org = map.cloud.origins.empty() ? Eigen::Vector3f::Zero() : map.cloud.origins[o];
    tree->insertPointCloud(pc, octomap::point3d(org.x(), org.y(), org.z()), -1, false, true);
  }
  tree->updateInnerOccupancy();
  map.octree = tree;
  map.resolution_m = resolution_m;
  double x0, y0, z0, x1, y1, z1;
  tree->getMetricMin(x0, y0, z0);
  tree->getMetricMax(x1, y1, z1);
  map.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1));
}

std::shared_ptr<WorldMap> scan(const Scene& s, const std::vector<Eigen::Vector3d>& origins, int rays,
                               double noise_sigma_m, double octree_resolution_m, unsigned seed) {
  auto map = std::make_shared<WorldMap>();
  map->source = "synthetic";
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma_m);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t o = 0; o < origins.size(); ++o) {
    map->cloud.origins.push_back(origins[o].cast<float>());
    for (int i = 0; i < rays; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / rays;
      const double r = std::sqrt(1.0 - z * z);
      const double phi = golden * i + 0.37 * static_cast<double>(o);
      const Eigen::Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
      const double t = s.cast(origins[o], d);
      if (t <= 0) continue;
      map->cloud.points.push_back((origins[o] + d * (t + noise(rng))).cast<float>());
      map->cloud.origin_index.push_back(static_cast<std::uint32_t>(o));
    }
  }
  if (octree_resolution_m > 0) buildOctree(*map, octree_resolution_m);
  return map;
}

std::shared_ptr<const WorldMap> sharedDefaultScan() {
  static const std::shared_ptr<const WorldMap> m =
      scan(defaultScene(), {{0.0, 0.0, 1.5}, {-1.0, -0.6, 1.0}}, 40000, 0.002, 0.1, 7);
  return m;
}

}  // namespace aerondt::test
