// PCL side of targeting: subsampling, normals with curvature, outward
// orientation, region growing and plane / cylinder RANSAC per region. The
// only translation unit of the plugin that includes PCL headers.
#include "surface_analysis.hpp"

#include <octomap/OcTree.h>
#include <pcl/console/print.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace aerondt::target_extractor {

void SurfaceModel::project(const Eigen::Vector3d& p, Eigen::Vector3d& on, Eigen::Vector3d& n) const {
  if (type == SurfaceType::Cylinder) {
    const Eigen::Vector3d q = p - axis_point;
    const Eigen::Vector3d foot = axis_point + axis * axis.dot(q);
    Eigen::Vector3d radial = p - foot;
    if (radial.norm() < 1e-12) radial = axis.unitOrthogonal();
    radial.normalize();
    on = foot + radial * radius_m;
    n = concave ? -radial : radial;
    return;
  }
  n = normal;
  on = p - normal * (normal.dot(p) - offset);
}

double SurfaceModel::distance(const Eigen::Vector3d& p) const {
  if (type == SurfaceType::Cylinder) {
    const Eigen::Vector3d q = p - axis_point;
    return std::abs((q - axis * axis.dot(q)).norm() - radius_m);
  }
  return std::abs(normal.dot(p) - offset);
}

struct SurfaceAnalysis::Index {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
};

SurfaceAnalysis::SurfaceAnalysis() : index_(std::make_unique<Index>()) {}
SurfaceAnalysis::~SurfaceAnalysis() = default;

namespace {

pcl::PointXYZ toPcl(const Eigen::Vector3d& p) {
  return pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
}

/// Voxel-grid centroids, in order of first appearance (deterministic), each
/// keeping the sensor origin of the first point that fell into it.
void subsample(const PointCloud& in, double voxel_m, std::vector<SurfacePoint>& out) {
  struct Acc {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  };
  std::unordered_map<std::uint64_t, int> cell_of;
  std::vector<Acc> acc;
  cell_of.reserve(in.size() / 2 + 1);
  const double inv = 1.0 / voxel_m;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector3f& p = in.points[i];
    if (!p.allFinite()) continue;
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() * inv)) & 0x1FFFFF;
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() * inv)) & 0x1FFFFF;
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() * inv)) & 0x1FFFFF;
    const std::uint64_t key = (static_cast<std::uint64_t>(ix) << 42) |
                              (static_cast<std::uint64_t>(iy) << 21) | static_cast<std::uint64_t>(iz);
    auto [it, fresh] = cell_of.try_emplace(key, static_cast<int>(acc.size()));
    if (fresh) {
      acc.emplace_back();
      acc.back().origin = in.originOf(i).cast<double>();
    }
    Acc& a = acc[static_cast<std::size_t>(it->second)];
    a.sum += p.cast<double>();
    ++a.n;
  }
  out.resize(acc.size());
  for (std::size_t k = 0; k < acc.size(); ++k) {
    out[k].position = acc[k].sum / acc[k].n;
    out[k].origin = acc[k].origin;
  }
}

/// +1 if the voxel at p is known free, -1 if occupied or unknown.
int freeSide(const octomap::OcTree& tree, const Eigen::Vector3d& p) {
  const octomap::OcTreeNode* n = tree.search(p.x(), p.y(), p.z());
  if (n == nullptr) return -1;
  return tree.isNodeOccupied(n) ? -1 : 1;
}

}  // namespace

std::unique_ptr<SurfaceAnalysis> SurfaceAnalysis::build(const WorldMap& map, const SurfaceParams& prm,
                                                        const Deadline& deadline,
                                                        const ProgressFn& progress, std::string& error) {
  auto report = [&](double f, const char* phase) {
    if (progress) progress(f, phase);
  };
  // RANSAC failing on a small region is an outcome here, not console noise.
  struct Quiet {
    pcl::console::VERBOSITY_LEVEL was = pcl::console::getVerbosityLevel();
    Quiet() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
    ~Quiet() { pcl::console::setVerbosityLevel(was); }
  } quiet;
  std::unique_ptr<SurfaceAnalysis> sa(new SurfaceAnalysis());
  auto& pts = sa->points_;
  report(0.0, "subsample");
  subsample(map.cloud, prm.sample_voxel_m, pts);
  if (pts.size() < static_cast<std::size_t>(std::max(prm.min_segment_points, 10))) {
    error = "cloud has " + std::to_string(pts.size()) + " points after subsampling at " +
            std::to_string(prm.sample_voxel_m) + " m, too few to find surfaces";
    return nullptr;
  }
  auto& cloud = *sa->index_->cloud;
  cloud.reserve(pts.size());
  for (const auto& p : pts) cloud.push_back(toPcl(p.position));
  sa->index_->tree.setInputCloud(sa->index_->cloud);
  if (deadline.expired()) {
    error = "deadline expired while subsampling";
    return nullptr;
  }

  report(0.1, "normals");
  pcl::search::KdTree<pcl::PointXYZ>::Ptr search(new pcl::search::KdTree<pcl::PointXYZ>);
  search->setInputCloud(sa->index_->cloud);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  {
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(2);
    ne.setInputCloud(sa->index_->cloud);
    ne.setSearchMethod(search);
    ne.setRadiusSearch(prm.normal_radius_m);
    ne.compute(*normals);
  }
  // Outward: toward the sensor that saw the point; with no recorded origins,
  // into the OctoMap's known free space, else toward the world origin.
  const bool have_origins = !map.cloud.origins.empty();
  const double probe = map.octree ? 1.5 * map.octree->getResolution() : 0.0;
  pcl::IndicesPtr valid(new pcl::Indices);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pcl::Normal& n = (*normals)[i];
    Eigen::Vector3d nv(n.normal_x, n.normal_y, n.normal_z);
    if (!nv.allFinite() || nv.norm() < 0.5 || !std::isfinite(n.curvature)) continue;
    nv.normalize();
    bool flip = nv.dot(pts[i].origin - pts[i].position) < 0;
    if (!have_origins && map.octree) {
      const int plus = freeSide(*map.octree, pts[i].position + probe * nv);
      const int minus = freeSide(*map.octree, pts[i].position - probe * nv);
      if (plus != minus) flip = minus > plus;
    }
    if (flip) nv = -nv;
    n.normal_x = static_cast<float>(nv.x());
    n.normal_y = static_cast<float>(nv.y());
    n.normal_z = static_cast<float>(nv.z());
    pts[i].normal = nv;
    pts[i].curvature = n.curvature;
    pts[i].has_normal = true;
    valid->push_back(static_cast<int>(i));
  }
  if (valid->size() < static_cast<std::size_t>(prm.min_segment_points)) {
    error = "only " + std::to_string(valid->size()) + " points have a normal (normal_radius_m " +
            std::to_string(prm.normal_radius_m) + " too small for the cloud's density?)";
    return nullptr;
  }
  if (deadline.expired()) {
    error = "deadline expired while estimating normals";
    return nullptr;
  }

  report(0.3, "segmentation");
  std::vector<pcl::PointIndices> clusters;
  {
    pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
    rg.setMinClusterSize(prm.min_segment_points);
    rg.setMaxClusterSize(std::numeric_limits<int>::max());
    rg.setSearchMethod(search);
    rg.setNumberOfNeighbours(20);
    rg.setInputCloud(sa->index_->cloud);
    rg.setIndices(valid);
    rg.setInputNormals(normals);
    rg.setSmoothnessThreshold(static_cast<float>(prm.smoothness_rad));
    rg.setCurvatureThreshold(static_cast<float>(prm.region_curvature));
    rg.extract(clusters);
  }
  // Largest first, so the big surfaces are fitted before the deadline bites.
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.indices.size() > b.indices.size(); });
  sa->segments_ = static_cast<int>(clusters.size());
  if (deadline.expired()) {
    error = "deadline expired during region growing";
    return nullptr;
  }

  report(0.5, "fitting");
  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> plane_seg;
  plane_seg.setOptimizeCoefficients(true);
  plane_seg.setModelType(pcl::SACMODEL_NORMAL_PLANE);
  plane_seg.setMethodType(pcl::SAC_RANSAC);
  plane_seg.setNormalDistanceWeight(0.1);
  plane_seg.setDistanceThreshold(prm.plane_distance_m);
  plane_seg.setMaxIterations(200);
  plane_seg.setInputCloud(sa->index_->cloud);
  plane_seg.setInputNormals(normals);
  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> cyl_seg;
  cyl_seg.setOptimizeCoefficients(true);
  cyl_seg.setModelType(pcl::SACMODEL_CYLINDER);
  cyl_seg.setMethodType(pcl::SAC_RANSAC);
  cyl_seg.setNormalDistanceWeight(0.1);
  cyl_seg.setDistanceThreshold(prm.cylinder_distance_m);
  cyl_seg.setMaxIterations(1000);
  cyl_seg.setRadiusLimits(prm.min_fit_radius_m, prm.max_fit_radius_m);
  cyl_seg.setInputCloud(sa->index_->cloud);
  cyl_seg.setInputNormals(normals);

  for (std::size_t c = 0; c < clusters.size(); ++c) {
    if (deadline.expired()) {
      error = "deadline expired while fitting surface " + std::to_string(c) + " of " +
              std::to_string(clusters.size());
      return nullptr;
    }
    report(0.5 + 0.5 * static_cast<double>(c) / static_cast<double>(clusters.size()), "fitting");
    for (int idx : clusters[c].indices) pts[static_cast<std::size_t>(idx)].segment = static_cast<int>(c);
    pcl::IndicesPtr remaining(new pcl::Indices(clusters[c].indices));
    for (int round = 0; round < 4 && remaining->size() >= static_cast<std::size_t>(prm.min_segment_points);
         ++round) {
      pcl::PointIndices plane_in, cyl_in;
      pcl::ModelCoefficients plane_c, cyl_c;
      plane_seg.setIndices(remaining);
      plane_seg.segment(plane_in, plane_c);
      const bool plane_enough = plane_in.indices.size() >= 0.9 * static_cast<double>(remaining->size());
      if (!plane_enough) {
        cyl_seg.setIndices(remaining);
        cyl_seg.segment(cyl_in, cyl_c);
      }
      // Prefer the simpler model when it explains nearly as much.
      const bool use_plane = plane_enough || plane_in.indices.size() >= 0.9 * cyl_in.indices.size();
      const pcl::PointIndices& in = use_plane ? plane_in : cyl_in;
      const pcl::ModelCoefficients& co = use_plane ? plane_c : cyl_c;
      if (in.indices.size() < static_cast<std::size_t>(prm.min_segment_points) ||
          in.indices.size() < 0.15 * static_cast<double>(remaining->size())) {
        break;
      }
      SurfaceModel m;
      m.segment = static_cast<int>(c);
      m.inliers = in.indices.size();
      const auto& v = co.values;
      double side = 0;
      if (use_plane && v.size() == 4) {
        m.type = SurfaceType::Plane;
        const Eigen::Vector3d n(v[0], v[1], v[2]);
        const double len = n.norm();
        m.normal = n / len;
        m.offset = -v[3] / len;
        for (int i : in.indices) side += pts[static_cast<std::size_t>(i)].normal.dot(m.normal);
        if (side < 0) {
          m.normal = -m.normal;
          m.offset = -m.offset;
        }
      } else if (!use_plane && v.size() == 7) {
        m.type = SurfaceType::Cylinder;
        m.axis = Eigen::Vector3d(v[3], v[4], v[5]).normalized();
        m.radius_m = v[6];
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (int i : in.indices) centroid += pts[static_cast<std::size_t>(i)].position;
        centroid /= static_cast<double>(in.indices.size());
        const Eigen::Vector3d p0(v[0], v[1], v[2]);
        m.axis_point = p0 + m.axis * m.axis.dot(centroid - p0);
        // Canonical sign: largest component positive.
        Eigen::Index big = 0;
        m.axis.cwiseAbs().maxCoeff(&big);
        if (m.axis[big] < 0) m.axis = -m.axis;
        for (int i : in.indices) {
          const Eigen::Vector3d q = pts[static_cast<std::size_t>(i)].position - m.axis_point;
          side += pts[static_cast<std::size_t>(i)].normal.dot(q - m.axis * m.axis.dot(q));
        }
        m.concave = side < 0;
      } else {
        break;
      }
      // Final membership by distance alone: RANSAC's normal term drops the
      // points whose PCA normal is skewed (silhouettes of pipes, one-sided
      // neighbourhoods), though they lie on the surface.
      const double band = use_plane ? prm.plane_distance_m : prm.cylinder_distance_m;
      const int id = static_cast<int>(sa->models_.size());
      std::vector<char> taken(pts.size(), 0);
      m.inliers = 0;
      for (int i : *remaining) {
        if (m.distance(pts[static_cast<std::size_t>(i)].position) > band) continue;
        pts[static_cast<std::size_t>(i)].model = id;
        taken[static_cast<std::size_t>(i)] = 1;
        ++m.inliers;
      }
      sa->models_.push_back(m);
      pcl::IndicesPtr rest(new pcl::Indices);
      for (int i : *remaining) {
        if (!taken[static_cast<std::size_t>(i)]) rest->push_back(i);
      }
      remaining = rest;
    }
  }
  report(1.0, "fitting");
  return sa;
}

std::vector<int> SurfaceAnalysis::radius(const Eigen::Vector3d& p, double r) const {
  pcl::Indices idx;
  std::vector<float> d2;
  index_->tree.radiusSearch(toPcl(p), r, idx, d2);
  return {idx.begin(), idx.end()};
}

int SurfaceAnalysis::nearest(const Eigen::Vector3d& p) const {
  pcl::Indices idx(1);
  std::vector<float> d2(1);
  if (index_->tree.nearestKSearch(toPcl(p), 1, idx, d2) < 1) return -1;
  return idx[0];
}

bool SurfaceAnalysis::anyNearSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double r) const {
  const Eigen::Vector3d ab = b - a;
  const double len = ab.norm();
  const double step = std::max(r, 1e-3);
  const int n = static_cast<int>(std::ceil(len / step));
  const double query = std::sqrt(r * r + 0.25 * step * step);
  pcl::Indices idx;
  std::vector<float> d2;
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector3d c = n == 0 ? a : Eigen::Vector3d(a + ab * (static_cast<double>(k) / n));
    if (index_->tree.radiusSearch(toPcl(c), query, idx, d2) == 0) continue;
    for (int i : idx) {
      const Eigen::Vector3d& p = points_[static_cast<std::size_t>(i)].position;
      const double t = len > 0 ? std::clamp((p - a).dot(ab) / (len * len), 0.0, 1.0) : 0.0;
      if ((a + t * ab - p).norm() <= r) return true;
    }
  }
  return false;
}

}  // namespace aerondt::target_extractor
