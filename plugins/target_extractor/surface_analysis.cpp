// PCL side of targeting: subsampling, normals with curvature, outward
// orientation, region growing and plane / cylinder RANSAC per region. The
// only translation unit of the plugin that includes PCL headers.
#include "surface_analysis.hpp"

#include "aerondt/map/plane_fit.hpp"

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
#include <functional>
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

double SensorNoise::sigma(double range_m) const {
  const double r2 = range_m * range_m;
  return std::min(cap_m, std::sqrt(std::max(0.0, a_m2 + b_per_m2 * r2 * r2)));
}

struct SurfaceAnalysis::Index {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  // The map's own points (finite ones), for local fits at the scan's density.
  pcl::PointCloud<pcl::PointXYZ>::Ptr raw{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> raw_tree;
  std::vector<Eigen::Vector3f> origins;
  std::vector<std::uint32_t> raw_origin;  ///< per raw point, into origins (empty: origins[0])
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

bool fitPlane(const std::vector<SurfacePoint>& pts, const std::vector<int>& idx,
              const Eigen::Vector3d& outward, Eigen::Vector3d& normal, double& offset,
              double& rms, double* spread) {
  const PlaneFit f = fitPlanePca(
      idx.size(), [&](std::size_t k) -> const Eigen::Vector3d& { return pts[static_cast<std::size_t>(idx[k])].position; });
  if (!f.ok) return false;
  if (spread) *spread = f.spread_m();
  if (!(f.eigenvalues(1) > 1e-12)) return false;  // a line, not a plane
  normal = f.normal;
  if (normal.dot(outward) < 0) normal = -normal;
  offset = normal.dot(f.centroid);
  rms = f.rms_m();
  return normal.allFinite() && std::isfinite(offset);
}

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
  {
    Index& ix = *sa->index_;
    ix.origins = map.cloud.origins;
    if (ix.origins.empty()) ix.origins.emplace_back(Eigen::Vector3f::Zero());
    ix.raw->reserve(map.cloud.size());
    const bool per_point = !map.cloud.origin_index.empty() && map.cloud.origins.size() > 1;
    for (std::size_t i = 0; i < map.cloud.size(); ++i) {
      const Eigen::Vector3f& p = map.cloud.points[i];
      if (!p.allFinite()) continue;
      ix.raw->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      if (per_point) ix.raw_origin.push_back(map.cloud.origin_index[i]);
    }
    ix.raw_tree.setInputCloud(ix.raw);
  }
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
  if (deadline.expired()) {
    error = "deadline expired while fitting surfaces";
    return nullptr;
  }
  report(0.95, "merging");
  sa->refine(prm);
  if (prm.estimate_noise) sa->estimateNoise(prm);
  sa->noise_.cap_m = prm.max_noise_m;
  report(1.0, "fitting");
  return sa;
}

std::vector<Eigen::Vector3d> SurfaceAnalysis::scanPoints(const Eigen::Vector3d& p, double r) const {
  std::vector<Eigen::Vector3d> out;
  pcl::Indices idx;
  std::vector<float> d2;
  if (index_->raw->empty() || index_->raw_tree.radiusSearch(toPcl(p), r, idx, d2) == 0) return out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back((*index_->raw)[static_cast<std::size_t>(i)].getVector3fMap().cast<double>());
  return out;
}

LocalFit SurfaceAnalysis::fitScan(const Eigen::Vector3d& p, double r, const Eigen::Vector3d& outward,
                                  const LocalFit* near, double band) const {
  LocalFit f;
  const Index& ix = *index_;
  pcl::Indices idx;
  std::vector<float> d2;
  if (!ix.raw->empty()) ix.raw_tree.radiusSearch(toPcl(p), r, idx, d2);
  if (near != nullptr && near->ok && band > 0) {
    std::size_t k = 0;
    for (int i : idx) {
      const Eigen::Vector3d q = (*ix.raw)[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
      if (std::abs(near->normal.dot(q) - near->offset) <= band) idx[k++] = i;
    }
    idx.resize(k);
  }
  if (idx.size() < 3) {
    f.points = idx.size();
    return f;
  }
  f.points = idx.size();
  const auto point = [&](std::size_t k) -> Eigen::Vector3d {
    return (*ix.raw)[static_cast<std::size_t>(idx[k])].getVector3fMap().cast<double>();
  };
  const PlaneFit pf = fitPlanePca(idx.size(), point);
  if (!pf.ok || !(pf.eigenvalues(1) > 1e-12)) return f;
  double range = 0;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3f& o = ix.origins[ix.raw_origin.empty() ? 0 : ix.raw_origin[static_cast<std::size_t>(idx[k])]];
    range += (point(k) - o.cast<double>()).norm();
  }
  const double n = static_cast<double>(idx.size());
  f.centroid = pf.centroid;
  f.normal = pf.normal;
  if (f.normal.dot(outward) < 0) f.normal = -f.normal;
  f.offset = f.normal.dot(pf.centroid);
  f.rms_m = pf.rms_m();
  f.spread_m = pf.spread_m();
  f.range_m = range / n;
  f.variation = pf.eigenvalues(0) / std::max(1e-300, pf.eigenvalues.sum());
  f.ok = f.normal.allFinite() && std::isfinite(f.offset);
  return f;
}

// How noisy is the scan at a range? Around (at most 3000, evenly strided)
// points of plane models, the scan's own points within the normal radius are
// fitted with a plane; its RMS is sensor noise plus whatever roughness or
// bowing the surface has there. Per range band (twelve bands of equal count)
// the flattest quarter (25th percentile) stands for the noise, and
// sigma^2 = a + b r^4 is fitted to the bands by least squares (a, b >= 0).
// A depth camera's noise grows with range squared (Kinect: ~1.4e-3 r^2 m,
// Khoshelham and Elberink 2012), a LiDAR's barely: the fit finds either.
void SurfaceAnalysis::estimateNoise(const SurfaceParams& prm) {
  std::vector<int> on_planes;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const int m = points_[i].model;
    if (m >= 0 && models_[static_cast<std::size_t>(m)].type == SurfaceType::Plane) on_planes.push_back(static_cast<int>(i));
  }
  constexpr std::size_t kMaxSamples = 3000;
  constexpr std::size_t kBands = 12;
  constexpr std::size_t kMinPerBand = 8;
  const std::size_t stride = std::max<std::size_t>(1, on_planes.size() / kMaxSamples);
  std::vector<std::pair<double, double>> range_rms;
  for (std::size_t k = 0; k < on_planes.size(); k += stride) {
    const SurfacePoint& q = points_[static_cast<std::size_t>(on_planes[k])];
    const LocalFit f = fitScan(q.position, prm.normal_radius_m, q.normal);
    // A patch (not a ring of a sparse scan), of the model's orientation.
    if (!f.ok || f.points < 10 || f.spread_m < 0.2 * prm.normal_radius_m) continue;
    if (std::abs(f.normal.dot(models_[static_cast<std::size_t>(q.model)].normal)) < std::cos(prm.smoothness_rad)) continue;
    range_rms.emplace_back(f.range_m, f.rms_m);
  }
  if (range_rms.size() < kBands * kMinPerBand) return;
  std::sort(range_rms.begin(), range_rms.end());
  // Normal equations of q^2 = a + b r^4 over the bands.
  double s1 = 0, sx = 0, sxx = 0, sy = 0, sxy = 0;
  std::vector<std::pair<double, double>> bands;
  for (std::size_t b = 0; b < kBands; ++b) {
    const std::size_t lo = range_rms.size() * b / kBands, hi = range_rms.size() * (b + 1) / kBands;
    std::vector<double> rms;
    double r = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      rms.push_back(range_rms[i].second);
      r += range_rms[i].first;
    }
    r /= static_cast<double>(hi - lo);
    std::nth_element(rms.begin(), rms.begin() + static_cast<std::ptrdiff_t>(rms.size() / 4), rms.end());
    const double q = rms[rms.size() / 4];
    const double x = r * r * r * r, y = q * q;
    bands.emplace_back(x, y);
    s1 += 1;
    sx += x;
    sxx += x * x;
    sy += y;
    sxy += x * y;
  }
  const double det = s1 * sxx - sx * sx;
  double a = sy / s1, b = 0;
  if (det > 1e-30) {
    a = (sxx * sy - sx * sxy) / det;
    b = (s1 * sxy - sx * sy) / det;
  }
  if (b < 0) {  // noise not growing with range: a constant
    b = 0;
    a = sy / s1;
  } else if (a < 0) {  // through the origin
    a = 0;
    b = sxy / std::max(sxx, 1e-300);
  }
  noise_.a_m2 = a;
  noise_.b_per_m2 = b;
  noise_.samples = static_cast<int>(range_rms.size());
}

// Real scans are noisier than RANSAC's band: one wall comes back as parallel
// planes a few cm apart (in one region or in several), and flat patches that
// region growing left too small stay outside every model. Three steps, each
// bounded by the parameters above:
//  1. merge plane models that are coplanar (normals within kMergeAngleRad,
//     each one's centroid within 3 plane_distance_m of the other) and touch
//     (a point of one within 2 sample voxels of the other), refitting the
//     union by least squares;
//  2. grow every plane over the unassigned points next to it (within the
//     normal radius: far returns are sparse) that lie in its band and share
//     its normal (within smoothness_rad);
//  3. cluster the flat points still unassigned (curvature below
//     region_curvature, normals within smoothness_rad of the seed's) and keep
//     each cluster of 10 points or more, not beside a cylinder, as wide as a
//     normal neighbourhood, whose least-squares plane explains it within half
//     the band.
void SurfaceAnalysis::refine(const SurfaceParams& prm) {
  constexpr double kMergeAngleRad = 3.0 * 3.14159265358979323846 / 180.0;
  auto& pts = points_;
  const double touch_m = 2.0 * prm.sample_voxel_m;
  // Far from a scanner the returns are sparser than the sample voxel; every
  // point with a normal has neighbours within the normal radius.
  const double reach_m = std::max(touch_m, prm.normal_radius_m);
  const double band = prm.plane_distance_m;
  const double cos_smooth = std::cos(prm.smoothness_rad);
  auto members = [&](int m) {
    std::vector<int> out;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (pts[i].model == m) out.push_back(static_cast<int>(i));
    }
    return out;
  };
  auto centroid = [&](const std::vector<int>& idx) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : idx) c += pts[static_cast<std::size_t>(i)].position;
    return Eigen::Vector3d(c / std::max<double>(1.0, static_cast<double>(idx.size())));
  };
  auto refit = [&](SurfaceModel& m, const std::vector<int>& idx) {
    Eigen::Vector3d n;
    double d = 0, rms = 0;
    if (fitPlane(pts, idx, m.normal, n, d, rms)) {
      m.normal = n;
      m.offset = d;
    }
    m.inliers = idx.size();
  };

  // 1. coplanar fragments
  const int n_models = static_cast<int>(models_.size());
  std::vector<int> parent(static_cast<std::size_t>(n_models));
  for (int i = 0; i < n_models; ++i) parent[static_cast<std::size_t>(i)] = i;
  std::function<int(int)> find = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  };
  std::vector<std::vector<int>> idx_of(static_cast<std::size_t>(n_models));
  std::vector<Eigen::Vector3d> cen(static_cast<std::size_t>(n_models));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].model >= 0) idx_of[static_cast<std::size_t>(pts[i].model)].push_back(static_cast<int>(i));
  }
  for (int m = 0; m < n_models; ++m) cen[static_cast<std::size_t>(m)] = centroid(idx_of[static_cast<std::size_t>(m)]);
  // which models touch: a point's neighbours of another model
  std::vector<std::pair<int, int>> touching;
  {
    std::vector<std::vector<char>> seen(static_cast<std::size_t>(n_models));
    for (auto& v : seen) v.assign(static_cast<std::size_t>(n_models), 0);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const int a = pts[i].model;
      if (a < 0 || models_[static_cast<std::size_t>(a)].type != SurfaceType::Plane) continue;
      for (int j : radius(pts[i].position, touch_m)) {
        const int b = pts[static_cast<std::size_t>(j)].model;
        if (b <= a || models_[static_cast<std::size_t>(b)].type != SurfaceType::Plane) continue;
        if (!seen[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)]) {
          seen[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = 1;
          touching.emplace_back(a, b);
        }
      }
    }
  }
  for (const auto& [a, b] : touching) {
    const SurfaceModel& ma = models_[static_cast<std::size_t>(a)];
    const SurfaceModel& mb = models_[static_cast<std::size_t>(b)];
    if (ma.normal.dot(mb.normal) < std::cos(kMergeAngleRad)) continue;
    if (ma.distance(cen[static_cast<std::size_t>(b)]) > 3 * band || mb.distance(cen[static_cast<std::size_t>(a)]) > 3 * band) continue;
    const int ra = find(a), rb = find(b);
    if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::vector<int> new_id(static_cast<std::size_t>(n_models), -1);
  std::vector<SurfaceModel> kept;
  for (int m = 0; m < n_models; ++m) {
    if (find(m) != m) continue;
    new_id[static_cast<std::size_t>(m)] = static_cast<int>(kept.size());
    kept.push_back(models_[static_cast<std::size_t>(m)]);
  }
  for (int m = 0; m < n_models; ++m) new_id[static_cast<std::size_t>(m)] = new_id[static_cast<std::size_t>(find(m))];
  for (auto& q : pts) {
    if (q.model >= 0) q.model = new_id[static_cast<std::size_t>(q.model)];
  }
  models_ = std::move(kept);
  merged_ = n_models - static_cast<int>(models_.size());
  for (int m = 0; m < static_cast<int>(models_.size()); ++m) {
    if (models_[static_cast<std::size_t>(m)].type == SurfaceType::Plane) refit(models_[static_cast<std::size_t>(m)], members(m));
  }

  // 2. grow planes over their unassigned neighbours
  auto grow = [&](std::vector<int> frontier) {
    std::size_t added = 0;
    while (!frontier.empty()) {
      const int i = frontier.back();
      frontier.pop_back();
      const int m = pts[static_cast<std::size_t>(i)].model;
      const SurfaceModel& model = models_[static_cast<std::size_t>(m)];
      for (int j : radius(pts[static_cast<std::size_t>(i)].position, reach_m)) {
        SurfacePoint& u = pts[static_cast<std::size_t>(j)];
        if (u.model >= 0 || !u.has_normal) continue;
        if (model.distance(u.position) > band || std::abs(u.normal.dot(model.normal)) < cos_smooth) continue;
        u.model = m;
        ++added;
        frontier.push_back(j);
      }
    }
    return added;
  };
  std::vector<int> frontier;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int m = pts[i].model;
    if (m >= 0 && models_[static_cast<std::size_t>(m)].type == SurfaceType::Plane) frontier.push_back(static_cast<int>(i));
  }
  grown_ = grow(std::move(frontier));

  // 3. flat leftovers as planes of their own
  const std::size_t min_cluster = 10;
  std::vector<char> visited(pts.size(), 0);
  for (std::size_t s0 = 0; s0 < pts.size(); ++s0) {
    const SurfacePoint& seed = pts[s0];
    if (visited[s0] || seed.model >= 0 || !seed.has_normal || seed.curvature > prm.region_curvature) continue;
    std::vector<int> cluster{static_cast<int>(s0)};
    visited[s0] = 1;
    bool beside_curved = false;  // the unfitted rim of a pipe is no plane
    for (std::size_t k = 0; k < cluster.size(); ++k) {
      const SurfacePoint& q = pts[static_cast<std::size_t>(cluster[k])];
      for (int j : radius(q.position, reach_m)) {
        SurfacePoint& u = pts[static_cast<std::size_t>(j)];
        if (u.model >= 0 && models_[static_cast<std::size_t>(u.model)].type != SurfaceType::Plane) beside_curved = true;
        if (visited[static_cast<std::size_t>(j)] || u.model >= 0 || !u.has_normal) continue;
        if (u.curvature > prm.region_curvature || u.normal.dot(seed.normal) < cos_smooth) continue;
        visited[static_cast<std::size_t>(j)] = 1;
        cluster.push_back(j);
      }
    }
    if (cluster.size() < min_cluster || beside_curved) continue;
    SurfaceModel m;
    double rms = 0, spread = 0;
    // A patch, not a strip (a rod, a ring of a sparse scan): as wide as a normal neighbourhood.
    if (!fitPlane(pts, cluster, seed.normal, m.normal, m.offset, rms, &spread) || rms > 0.5 * band ||
        spread < 0.2 * prm.normal_radius_m) {
      continue;
    }
    m.type = SurfaceType::Plane;
    m.segment = seed.segment;
    const int id = static_cast<int>(models_.size());
    std::vector<int> in;
    for (int i : cluster) {
      if (m.distance(pts[static_cast<std::size_t>(i)].position) <= band) in.push_back(i);
    }
    if (in.size() < min_cluster) continue;
    for (int i : in) pts[static_cast<std::size_t>(i)].model = id;
    m.inliers = in.size();
    models_.push_back(m);
    ++local_planes_;
    grow(in);
  }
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
