// Plant map for the benchmark (see plant_map.hpp).
#include "plant_map.hpp"

#include "aerondt/plugin/host.hpp"

#include <octomap/OcTree.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace aerondt::bench {
namespace {

struct Solid {
  enum Type { Box, CylY, CylZ } type;
  Eigen::Vector3d c;
  Eigen::Vector3d size;  ///< box size, or (radius, length, hollow wall) for cylinders
  bool hollow_unknown = false;  ///< inside a hollow cylinder nothing was observed
};

/// 0 outside, 1 in the solid's material, 2 in its (unobserved) interior.
int classify(const Solid& s, const Eigen::Vector3d& p, double res) {
  const Eigen::Vector3d d = p - s.c;
  switch (s.type) {
    case Solid::Box:
      return (d.cwiseAbs().array() <= s.size.array() / 2).all() ? 1 : 0;
    case Solid::CylY:
    case Solid::CylZ: {
      const double along = s.type == Solid::CylY ? d.y() : d.z();
      const double rr = s.type == Solid::CylY ? std::hypot(d.x(), d.z()) : std::hypot(d.x(), d.y());
      if (std::abs(along) > s.size.y() / 2 || rr > s.size.x()) return 0;
      // Surface shell (one voxel thick) is seen; the interior is not.
      return rr >= s.size.x() - res ? 1 : 2;
    }
  }
  return 0;
}

std::shared_ptr<WorldMap> proceduralPlant() {
  const double res = 0.1;
  std::vector<Solid> solids = {
      {Solid::CylY, {4.0, 0, 1.2}, {0.10, 10, 0}},
      {Solid::CylY, {4.0, 0, 2.2}, {0.20, 10, 0}},
      {Solid::CylY, {4.0, 0, 3.4}, {0.30, 10, 0}},
      {Solid::CylY, {4.0, 0, 4.8}, {0.40, 10, 0}},
      {Solid::CylY, {4.0, 0, 6.0}, {0.125, 10, 0}},
      {Solid::Box, {4.7, -4.5, 3.5}, {0.2, 0.2, 7.0}},
      {Solid::Box, {4.7, 0.0, 3.5}, {0.2, 0.2, 7.0}},
      {Solid::Box, {4.7, 4.5, 3.5}, {0.2, 0.2, 7.0}},
      {Solid::Box, {4.15, -4.5, 1.05}, {1.3, 0.1, 0.1}},
      {Solid::Box, {4.15, -4.5, 1.95}, {1.3, 0.1, 0.1}},
      {Solid::Box, {4.15, -4.5, 3.05}, {1.3, 0.1, 0.1}},
      {Solid::Box, {4.15, -4.5, 4.35}, {1.3, 0.1, 0.1}},
      {Solid::Box, {4.15, 0.0, 1.95}, {1.3, 0.1, 0.1}},
      {Solid::Box, {4.15, 0.0, 4.35}, {1.3, 0.1, 0.1}},
      {Solid::Box, {4.15, 4.5, 1.05}, {1.3, 0.1, 0.1}},
      {Solid::Box, {4.15, 4.5, 3.05}, {1.3, 0.1, 0.1}},
      {Solid::Box, {4.15, 4.5, 4.35}, {1.3, 0.1, 0.1}},
      {Solid::CylZ, {14, 0, 3.5}, {4.0, 7.0, 0}},
      {Solid::Box, {7.5, -3.5, 4.0}, {0.4, 0.4, 8.0}},
      {Solid::Box, {1.5, 4.5, 0.6}, {1.2, 1.2, 1.2}},
      {Solid::CylZ, {3.2, -2.5, 1.5}, {0.05, 3.0, 0}},
      {Solid::Box, {6.0, 0, 7.0}, {0.5, 12.0, 0.1}},
      {Solid::Box, {8.5, 5.5, 1.0}, {0.6, 1.0, 2.0}},
  };
  // Hall x in [-2, 20], y in [-7, 7], z in [0, 8]; walls one voxel thick.
  const Eigen::Vector3d lo(-2, -7, 0), hi(20, 7, 8);
  auto tree = std::make_shared<octomap::OcTree>(res);
  const Eigen::Vector3i n = ((hi - lo) / res).array().round().cast<int>();
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Eigen::Vector3d p = lo + res * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        int cls = 0;  // 0 free, 1 occupied, 2 unknown
        if (i == 0 || j == 0 || k == 0 || i == n.x() - 1 || j == n.y() - 1 || k == n.z() - 1) {
          cls = 1;
        }
        for (const Solid& s : solids) {
          if (cls == 1) break;
          const int c = classify(s, p, res);
          if (c != 0) cls = c;
        }
        // Behind the tank as seen from the scan poses (x <= 7): unobserved.
        if (cls == 0 && p.x() > 14.0 && std::abs(p.y()) < 4.0 * (p.x() - 7.0) / 7.0) cls = 2;
        // Under the crates' and the cabinet's shadow, low down behind them.
        if (cls == 0 && p.x() > 2.1 && p.x() < 3.0 && std::abs(p.y() - 4.5) < 0.6 && p.z() < 1.2) {
          cls = 2;
        }
        if (cls == 2) continue;
        tree->updateNode(octomap::point3d(float(p.x()), float(p.y()), float(p.z())), cls == 1, true);
      }
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  auto map = std::make_shared<WorldMap>();
  map->source = "procedural plant (sim/worlds/plant.xml primitives)";
  map->resolution_m = res;
  map->bounds = Eigen::AlignedBox3d(lo, hi);
  map->octree = tree;
  return map;
}

}  // namespace

BenchMap loadPlantMap(const std::string& source_dir) {
  const char* env = std::getenv("AERONDT_BENCH_MAP");
  const std::string path = env ? env : source_dir + "/maps/plant.pcd";
  if (std::filesystem::exists(path)) {
    plugin::Host host;
    if (host.registry().find<MapSource>("octomap_ingest") != nullptr) {
      // 10 cm voxels, as missions/plant_survey.xml ingests it: the 200k-point
      // scan leaves 5 cm voxels in the aisles unobserved (unknown = blocked).
      ParamSet ps;
      ps.set("resolution_m", 0.1);
      auto src = host.registry().create<MapSource>("octomap_ingest", ps);
      MapLoadResult r = src->load(path, Deadline::in(300.0), {});
      if (r.ok() && r.map && r.map->octree) {
        return {r.map, path + " via octomap_ingest (" + std::to_string(r.map->resolution_m) +
                           " m voxels)"};
      }
      std::fprintf(stderr, "bench: %s: %s; using the procedural plant\n", path.c_str(),
                   r.status.toString().c_str());
    } else {
      std::fprintf(stderr,
                   "bench: no octomap_ingest plugin on the search path (set "
                   "AERONDT_PLUGIN_PATH); using the procedural plant\n");
    }
  }
  auto m = proceduralPlant();
  return {m, m->source + ", 0.1 m voxels"};
}

}  // namespace aerondt::bench
