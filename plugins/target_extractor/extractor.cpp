#include "extractor.hpp"

#include "aerondt/core/error.hpp"
#include "aerondt/core/param_bindings.hpp"
#include "aruco_markers.hpp"
#include "cml_csv.hpp"
#include "free_space.hpp"
#include "surface_analysis.hpp"
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <unordered_map>

namespace aerondt::target_extractor {
namespace {

constexpr double kPi = 3.14159265358979323846;
// How far above the scan's estimated noise (SensorNoise: the flattest quarter
// of plane neighbourhoods at a range) a flat surface's residual may go.
constexpr double kNoiseAllowance = 1.5;

struct Params {
  double spacing_m = 0.4;
  std::int64_t count = 0;
  std::int64_t max_candidates = 20000;
  bool surface_targets = true;
  SurfaceParams surface;
  double footprint_radius_m = 0.05;
  double max_residual_m = 0.008;
  double max_curvature = 0.04;
  double min_pipe_radius_m = 0.05;
  double min_elevation_rad = -kPi / 6;
  double max_elevation_rad = kPi / 6;
  double standoff_m = 0.5;
  double cage_radius_m = 0.25;
  double cage_margin_m = 0.05;
  double corridor_radius_m = 0.25;
  double contact_exclusion_m = 0.08;
  bool unknown_is_occupied = true;
  std::string collision_backend = "auto";
  bool allow_unknown_surface = false;
  std::string cml_csv;
  double max_snap_m = 0.1;
  double snap_search_m = 1.0;
  std::string images_dir;
  std::string aruco_dictionary = "DICT_4X4_50";
  double aruco_marker_length_m = 0.1;
  bool reject_flagged = false;
};

struct Verdict {
  std::string code;
  std::string detail;
};

std::string fmt(const char* f, double a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}
std::string fmt2(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
std::string num(double v) { return fmt("%.6g", v); }

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

class SurfaceTargets final : public TargetExtractor {
 public:
  explicit SurfaceTargets(Params p) : p_(std::move(p)) {
    if (!p_.cml_csv.empty()) cml_ = readCmlCsv(p_.cml_csv);
  }

  void activate(const ComponentContext& ctx) override { seed_ = ctx.seed; }

  ExtractionResult extract(const WorldMap& map, const Deadline& deadline,
                           const ProgressFn& progress) override {
    ExtractionResult r;
    try {
      run(map, deadline, progress, r);
    } catch (const ConfigError& e) {  // a bad side file (cameras.json, CML list)
      r.status = Status::invalidInput(e.what());
    } catch (const std::exception& e) {
      r.status = Status::internal(e.what());
    }
    for (const auto& c : r.rejected) ++r.rejected_by_reason[c.reason];
    return r;
  }

 private:
  void report(const ProgressFn& progress, double f, const std::string& phase) const {
    if (progress) progress(std::clamp(f, 0.0, 1.0), phase);
  }

  void run(const WorldMap& map, const Deadline& deadline, const ProgressFn& progress,
           ExtractionResult& r) {
    // Markers first: a bad images dir fails before the long surface analysis.
    MarkerScan markers;
    if (!p_.images_dir.empty()) {
      report(progress, 0.0, "aruco");
      markers = detectMarkers(p_.images_dir, p_.aruco_dictionary, p_.aruco_marker_length_m);
      if (markers.images == 0) {
        r.status = Status::invalidInput("no readable image in " + p_.images_dir);
        return;
      }
    }
    std::string error;
    auto scaled = [&](double f, const std::string& phase) { report(progress, 0.5 * f, phase); };
    sa_ = SurfaceAnalysis::build(map, p_.surface, deadline, scaled, error);
    if (!sa_) {
      r.status = deadline.expired() ? Status::timeout(error) : Status::invalidInput(error);
      return;
    }
    auto free_space = FreeSpace::make(map, p_.collision_backend, p_.unknown_is_occupied, *sa_);
    if (!free_space.ok()) {
      r.status = free_space.status();
      return;
    }
    free_ = std::move(*free_space);
    if (std::getenv("AERONDT_TARGETS_DEBUG") != nullptr) dumpModels();
    footprint_m_ = std::max(p_.footprint_radius_m, 2.0 * p_.surface.sample_voxel_m);
    // A surface voxel's box reaches up to sqrt(3) voxels off the surface it
    // holds: closer than that, the corridor would always hit its own wall.
    exclusion_m_ = map.octree ? std::max(p_.contact_exclusion_m, 1.8 * map.octree->getResolution())
                              : p_.contact_exclusion_m;

    if (p_.surface_targets && !spreadTargets(deadline, progress, r)) return;
    if (!cml_.empty()) {
      report(progress, 0.9, "cml");
      for (const CmlPoint& c : cml_) {
        if (deadline.expired()) return expired(r, "snapping condition-monitoring locations");
        snapExternal(c.id, "cml", c.position, c.normal, {{"cml_line", std::to_string(c.line)}}, r);
      }
    }
    if (!p_.images_dir.empty()) {
      report(progress, 0.95, "aruco");
      for (const MarkerSighting& m : markers.markers) {
        std::map<std::string, std::string> meta{{"marker_id", std::to_string(m.id)},
                                                {"views", std::to_string(m.views)},
                                                {"view_spread_m", num(m.spread_m)}};
        snapExternal("M" + std::to_string(m.id), "aruco", m.position, m.normal, meta, r);
      }
    }
    report(progress, 1.0, "done");
    r.status = Status::success();
  }

  void dumpModels() const {
    std::fprintf(stderr,
                 "surface_targets: %zu points, %d regions, %zu models (%d merged into coplanar "
                 "neighbours, %zu points grown, %d flat patches fitted), collision backend %s\n",
                 sa_->points().size(), sa_->segmentCount(), sa_->models().size(), sa_->mergedModels(),
                 sa_->grownPoints(), sa_->localPlanes(), free_->name());
    const SensorNoise& nz = sa_->noise();
    std::fprintf(stderr, "  noise: sigma^2 = %.3g + %.3g r^4 from %d neighbourhoods: %.4f m at 1 m, %.4f at 2.5, %.4f at 5\n",
                 nz.a_m2, nz.b_per_m2, nz.samples, nz.sigma(1), nz.sigma(2.5), nz.sigma(5));
    std::vector<int> region_size(static_cast<std::size_t>(sa_->segmentCount()), 0);
    for (const auto& q : sa_->points()) {
      if (q.segment >= 0) ++region_size[static_cast<std::size_t>(q.segment)];
    }
    for (std::size_t i = 0; i < region_size.size(); ++i) {
      std::fprintf(stderr, "  region %zu: %d points\n", i, region_size[i]);
    }
    for (std::size_t i = 0; i < sa_->models().size(); ++i) {
      const SurfaceModel& m = sa_->models()[i];
      if (m.type == SurfaceType::Plane) {
        std::fprintf(stderr, "  model %zu region %d plane n=(%.3f %.3f %.3f) d=%.3f inliers %zu\n", i, m.segment,
                     m.normal.x(), m.normal.y(), m.normal.z(), m.offset, m.inliers);
      } else {
        std::fprintf(stderr, "  model %zu region %d cylinder p=(%.3f %.3f %.3f) a=(%.3f %.3f %.3f) r=%.3f%s inliers %zu\n",
                     i, m.segment, m.axis_point.x(), m.axis_point.y(), m.axis_point.z(), m.axis.x(), m.axis.y(),
                     m.axis.z(), m.radius_m, m.concave ? " concave" : "", m.inliers);
      }
    }
  }

  static void expired(ExtractionResult& r, const std::string& during) {
    r.status = Status::timeout("deadline expired while " + during);
  }

  /// Poisson-disk candidates over every point with a normal, each checked;
  /// with `count`, a denser set whose feasible members are thinned to `count`
  /// by farthest-point selection.
  bool spreadTargets(const Deadline& deadline, const ProgressFn& progress, ExtractionResult& r) {
    const auto& pts = sa_->points();
    std::vector<int> order;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (pts[i].has_normal) order.push_back(static_cast<int>(i));
    }
    std::mt19937 rng(seed_);
    for (std::size_t i = order.size(); i > 1; --i) {  // portable Fisher-Yates
      std::swap(order[i - 1], order[static_cast<std::size_t>(rng() % i)]);
    }
    double spacing = p_.spacing_m;
    if (p_.count > 0) {
      const double v = p_.surface.sample_voxel_m;
      const double area_m2 = static_cast<double>(order.size()) * v * v;
      // Dense enough that ~20 candidates per wanted target are checked: most
      // surface (floors, corners) is usually infeasible.
      spacing = std::min(p_.spacing_m,
                         std::max(2.0 * v, std::sqrt(area_m2 / (20.0 * static_cast<double>(p_.count)))));
    }
    const double inv = 1.0 / spacing;
    auto cell = [&](const Eigen::Vector3d& p) {
      return Eigen::Vector3i(static_cast<int>(std::floor(p.x() * inv)), static_cast<int>(std::floor(p.y() * inv)),
                             static_cast<int>(std::floor(p.z() * inv)));
    };
    auto key = [](const Eigen::Vector3i& c) {
      return (static_cast<std::uint64_t>(c.x() & 0x1FFFFF) << 42) |
             (static_cast<std::uint64_t>(c.y() & 0x1FFFFF) << 21) | static_cast<std::uint64_t>(c.z() & 0x1FFFFF);
    };
    std::unordered_map<std::uint64_t, std::vector<int>> grid;
    std::vector<int> candidates;
    for (int i : order) {
      const Eigen::Vector3d& p = pts[static_cast<std::size_t>(i)].position;
      const Eigen::Vector3i c = cell(p);
      bool near = false;
      for (int dx = -1; dx <= 1 && !near; ++dx) {
        for (int dy = -1; dy <= 1 && !near; ++dy) {
          for (int dz = -1; dz <= 1 && !near; ++dz) {
            auto it = grid.find(key(c + Eigen::Vector3i(dx, dy, dz)));
            if (it == grid.end()) continue;
            for (int j : it->second) {
              if ((pts[static_cast<std::size_t>(j)].position - p).squaredNorm() < spacing * spacing) {
                near = true;
                break;
              }
            }
          }
        }
      }
      if (near) continue;
      grid[key(c)].push_back(i);
      candidates.push_back(i);
      if (static_cast<std::int64_t>(candidates.size()) >= p_.max_candidates) break;
    }

    std::vector<Target> accepted;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (k % 64 == 0) {
        if (deadline.expired()) {
          expired(r, "checking candidate " + std::to_string(k) + " of " + std::to_string(candidates.size()));
          return false;
        }
        report(progress, 0.5 + 0.4 * static_cast<double>(k) / static_cast<double>(candidates.size()),
               "candidates");
      }
      const SurfacePoint& sp = pts[static_cast<std::size_t>(candidates[k])];
      Target t;
      std::optional<Verdict> v;
      if (sp.model < 0 && !p_.allow_unknown_surface) {
        // Outside every model: a flat neighbourhood is still a plane (its own
        // least-squares fit), so only what is sparse or truly curved is turned away here.
        SurfaceModel local;
        v = localPlane(sp, local);
        if (v) {
          t.position = sp.position;
          t.normal = sp.normal;
        } else {
          local.project(sp.position, t.position, t.normal);
          t.surface = SurfaceType::Plane;
          t.metadata["surface_fit"] = "local";
          v = check(t, -1, &local);
        }
      } else {
        locate(sp.position, sp.model, t);
        v = check(t, sp.model);
      }
      if (v) {
        r.rejected.push_back({t.position, t.normal, v->code, v->detail});
        continue;
      }
      t.source = "extractor";
      accepted.push_back(std::move(t));
    }

    if (p_.count > 0) accepted = farthestPoints(accepted, static_cast<std::size_t>(p_.count));
    const int width = std::max(3, static_cast<int>(std::to_string(accepted.size()).size()));
    for (std::size_t k = 0; k < accepted.size(); ++k) {
      std::string id = std::to_string(k + 1);
      accepted[k].id = "S" + std::string(static_cast<std::size_t>(width) - std::min(id.size(), std::size_t(width)), '0') + id;
      r.targets.push_back(std::move(accepted[k]));
    }
    if (p_.count > 0 && static_cast<std::int64_t>(r.targets.size()) < p_.count) {
      r.note = "only " + std::to_string(r.targets.size()) + " of the " + std::to_string(p_.count) +
               " requested targets are feasible";
    }
    return true;
  }

  /// Deterministic farthest-point thinning, starting from the first target.
  static std::vector<Target> farthestPoints(const std::vector<Target>& in, std::size_t n) {
    if (in.size() <= n) return in;
    std::vector<double> d(in.size(), std::numeric_limits<double>::infinity());
    std::vector<Target> out;
    std::size_t next = 0;
    for (std::size_t k = 0; k < n; ++k) {
      out.push_back(in[next]);
      std::size_t best = 0;
      for (std::size_t i = 0; i < in.size(); ++i) {
        d[i] = std::min(d[i], (in[i].position - in[next].position).squaredNorm());
        if (d[i] > d[best]) best = i;
      }
      next = best;
    }
    return out;
  }

  /// Puts t on the fitted surface of model m (or on the scan, model -1).
  void locate(const Eigen::Vector3d& p, int m, Target& t) const {
    if (m < 0) {
      const int i = sa_->nearest(p);
      t.position = sa_->points()[static_cast<std::size_t>(i)].position;
      t.normal = sa_->points()[static_cast<std::size_t>(i)].normal;
      t.surface = SurfaceType::Unknown;
      return;
    }
    const SurfaceModel& model = sa_->models()[static_cast<std::size_t>(m)];
    model.project(p, t.position, t.normal);
    t.surface = model.type;
    if (model.type == SurfaceType::Cylinder) {
      t.radius_m = model.radius_m;
      t.axis = model.axis;
      if (model.concave) t.metadata["concave"] = "true";
    }
  }

  /// The scan's noise at p (SensorNoise at the range of its nearest sample).
  double noiseAt(const Eigen::Vector3d& p) const {
    const int at = sa_->nearest(p);
    if (at < 0) return 0.0;
    const SurfacePoint& q = sa_->points()[static_cast<std::size_t>(at)];
    return sa_->noise().sigma((q.position - q.origin).norm());
  }
  /// Radius of the local plane fit under the probe: the footprint, at least
  /// the normal radius (at the footprint alone a far wall leaves a few scan
  /// rings), and wide enough that noise correlated over the patch (a depth
  /// camera's quantization terraces) tilts it by less than 3 deg: 2 sigma / R
  /// <= tan 3 deg. A Kinect at 2.5 m (sigma ~7 mm) needs 0.25 m: over 0.09 m
  /// its terraces tilt the fit by 6-26 deg.
  double fitRadius(double sigma) const {
    return std::max({footprint_m_, p_.surface.normal_radius_m, 2.0 * sigma / std::tan(3.0 * kPi / 180.0)});
  }
  double maxFitRadius() const { return 4.0 * std::max(footprint_m_, p_.surface.normal_radius_m); }

  /// The least-squares plane of the scan around a point outside every model,
  /// or why there is none: `sparse` (too few points, or points on one line,
  /// as a far ring of a scanner gives) or `unsegmented` (not flat).
  std::optional<Verdict> localPlane(const SurfacePoint& sp, SurfaceModel& local) const {
    const double r = std::max(footprint_m_, p_.surface.normal_radius_m);
    const std::vector<int> near = sa_->radius(sp.position, r);
    if (near.size() < 4) {
      return Verdict{"sparse", fmt2("only %.0f scan points within %.2f m: too sparse to fit a surface",
                                    static_cast<double>(near.size()), r)};
    }
    // Beside a pipe but outside its band (its silhouette, a one-sided
    // neighbourhood): PCA's plane there is not the surface.
    std::size_t on_curved = 0;
    for (int i : near) {
      const int m = sa_->points()[static_cast<std::size_t>(i)].model;
      on_curved += (m >= 0 && sa_->models()[static_cast<std::size_t>(m)].type != SurfaceType::Plane) ? 1 : 0;
    }
    if (on_curved > 0) {
      return Verdict{"unsegmented", fmt("beside a fitted cylinder (%.0f of its neighbours) but off it",
                                        static_cast<double>(on_curved))};
    }
    double rms = 0, spread = 0;
    const bool fitted = fitPlane(sa_->points(), near, sp.normal, local.normal, local.offset, rms, &spread);
    if (!fitted || spread < 0.25 * p_.surface.sample_voxel_m) {
      return Verdict{"sparse", fmt("the scan points within %.2f m lie on one line (a scan ring): too sparse "
                                   "to fit a surface",
                                   r)};
    }
    // A full disc's points spread 0.5 r across each direction, a strip of
    // width w 0.29 w: a rod or a hanger is no place for the probe.
    if (spread < 0.2 * r) {
      return Verdict{"edge", fmt("the scan around it is a strip about %.3f m wide, narrower than the probe "
                                 "footprint",
                                 spread * std::sqrt(12.0))};
    }
    // Flat as a plane model would be: the scan's own points around it within
    // half the RANSAC band of their least-squares plane, beyond what the
    // sensor's noise at that range explains (a depth camera's grows with
    // range squared).
    const double sigma = noiseAt(sp.position);
    const LocalFit f = sa_->fitScan(sp.position, r, sp.normal);  // flat at the probe's scale; the normal: check()
    if (!f.ok) {
      return Verdict{"sparse", fmt("the scan points within %.2f m lie on one line (a scan ring): too sparse "
                                   "to fit a surface",
                                   r)};
    }
    const double flat_m = std::hypot(0.5 * p_.surface.plane_distance_m, kNoiseAllowance * sigma);
    if (f.rms_m > flat_m) {
      return Verdict{"unsegmented", (sp.segment < 0 ? std::string("not part of any smooth surface region")
                                                    : "region " + std::to_string(sp.segment) +
                                                          " fits neither a plane nor a cylinder") +
                                        fmt2(", and not flat here (RMS %.4f m from its local plane, more than "
                                             "%.4f m",
                                             f.rms_m, flat_m) +
                                        fmt(" with the scan's noise %.4f m at that range)", sigma)};
    }
    local.normal = f.normal;
    local.offset = f.offset;
    local.type = SurfaceType::Plane;
    local.segment = sp.segment;
    local.inliers = near.size();
    return std::nullopt;
  }

  /// Probe needs at t (on model m, or on `local` when given): first failed check, or none.
  std::optional<Verdict> check(Target& t, int m, const SurfaceModel* local = nullptr) const {
    const auto& pts = sa_->points();
    const SurfaceModel* model = local ? local : m >= 0 ? &sa_->models()[static_cast<std::size_t>(m)] : nullptr;
    if (model && model->type == SurfaceType::Cylinder && model->radius_m < p_.min_pipe_radius_m) {
      return Verdict{"pipe_radius", fmt2("pipe radius %.3f m is below min_pipe_radius_m %.3f", model->radius_m,
                                         p_.min_pipe_radius_m)};
    }
    const double elevation = std::asin(std::clamp(t.normal.z(), -1.0, 1.0));
    if (elevation < p_.min_elevation_rad || elevation > p_.max_elevation_rad) {
      return Verdict{"inclination", fmt2("normal elevation %.1f deg outside the probe's reachable range "
                                         "(max %.1f deg)",
                                         elevation * 180 / kPi,
                                         (elevation > 0 ? p_.max_elevation_rad : p_.min_elevation_rad) * 180 / kPi)};
    }
    // The probe footprint: enough scan, all on this surface, not hanging over an edge, smooth.
    const std::vector<int> fp = sa_->radius(t.position, footprint_m_);
    if (fp.size() < 4) {
      return Verdict{"edge", "only " + std::to_string(fp.size()) + " scan points within the probe footprint"};
    }
    // On a plane the probe sits on the scan's own least-squares plane around
    // it (all of the map's points within max(footprint, normal radius): at
    // the footprint alone a far wall leaves a few scan rings), with that
    // plane's normal: a real wall bows and steps by centimetres over metres,
    // so the model's normal can be degrees off where the probe touches.
    const double sigma = noiseAt(t.position);
    double r_fit = 0;
    if (!model || model->type == SurfaceType::Plane) {
      r_fit = fitRadius(sigma);
      if (r_fit > maxFitRadius()) {
        return Verdict{"rough", fmt2("the scan's noise %.4f m here needs a plane fit over %.2f m", sigma, r_fit) +
                                    fmt(" to fix the normal within 3 deg, wider than %.2f m", maxFitRadius())};
      }
      // Roughness and kinks at the probe's scale; the normal over r_fit,
      // from the points within the band of the small fit's plane.
      const double r_probe = std::max(footprint_m_, p_.surface.normal_radius_m);
      const LocalFit small = sa_->fitScan(t.position, r_probe, t.normal);
      if (!small.ok || small.spread_m < 0.25 * p_.surface.sample_voxel_m) {
        return Verdict{"sparse", fmt("the scan points within %.2f m of the probe lie on one line (a scan ring): "
                                     "too sparse to place the probe",
                                     r_probe)};
      }
      // Roughness is what the sensor's noise at this range does not explain.
      const double tol = std::hypot(p_.max_residual_m, kNoiseAllowance * sigma);
      t.metadata["residual_m"] = num(small.rms_m);
      t.metadata["noise_m"] = num(sigma);
      t.metadata["fit_radius_m"] = num(r_fit);
      if (small.rms_m > tol) {
        return Verdict{"rough", fmt2("scan RMS %.4f m from its local plane exceeds %.4f m", small.rms_m, tol) +
                                    fmt2(" (max_residual_m with the sensor's noise %.4f m at %.1f m)", sigma,
                                         small.range_m)};
      }
      // Kinks and corners: the local fit's surface variation, less what noise
      // alone gives a disc of radius R (about 2 sigma^2 / R^2: smallest
      // eigenvalue sigma^2, the others R^2 / 4).
      const double max_curvature =
          p_.max_curvature + 2.0 * (kNoiseAllowance * sigma) * (kNoiseAllowance * sigma) / (r_probe * r_probe);
      t.metadata["curvature"] = num(small.variation);
      if (small.variation > max_curvature) {
        return Verdict{"curvature", fmt2("curvature %.4f exceeds %.4f", small.variation, max_curvature) +
                                        fmt(" (max_curvature with the sensor's noise %.4f m)", sigma)};
      }
      // The wide fit keeps the points within 3 RMS of the probe-scale plane
      // (then of its own): a desk below the wall, a shelf beside it, drop out.
      const double trim = std::max(p_.surface.plane_distance_m, 3.0 * small.rms_m);
      // Twice: the probe-scale plane is the noisier one, the band follows the wide fit.
      LocalFit f = small;
      for (int pass = 0; pass < 2 && r_fit > r_probe; ++pass) {
        const LocalFit g = sa_->fitScan(t.position, r_fit, t.normal, &f,
                                        pass == 0 ? trim : std::max(trim, 3.0 * f.rms_m));
        if (!g.ok) break;
        f = g;
      }
      const double off_deg = angleDeg(f.normal, t.normal);
      if (off_deg >= 10.0) {
        return Verdict{"rough", fmt("the scan's local plane is %.1f deg off the fitted surface", off_deg)};
      }
      // Onto that plane; once more from there (the neighbourhood moved).
      for (int pass = 0; pass < 2; ++pass) {
        t.normal = f.normal;
        t.position -= f.normal * (f.normal.dot(t.position) - f.offset);
        if (pass == 0) {
          const LocalFit g = r_fit > r_probe ? sa_->fitScan(t.position, r_fit, f.normal, &f,
                                                            std::max(trim, 3.0 * f.rms_m))
                                             : sa_->fitScan(t.position, r_fit, f.normal);
          if (!g.ok) break;
          f = g;
        }
      }
      t.metadata["model_normal_deg"] = fmt("%.1f", off_deg);
    }
    const bool on_plane = !model || model->type == SurfaceType::Plane;
    std::size_t same = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double sq = 0;
    for (int i : fp) {
      const SurfacePoint& q = pts[static_cast<std::size_t>(i)];
      same += q.model == m ? 1 : 0;
      centroid += q.position;
      if (!on_plane) {
        const double d = model->distance(q.position);
        sq += d * d;
      }
    }
    centroid /= static_cast<double>(fp.size());
    double same_frac = static_cast<double>(same) / static_cast<double>(fp.size());
    if (on_plane) {
      // The scan's own points under the probe within the plane's band of
      // their local plane, the band as wide as the noise makes it (2.5 sigma
      // holds 99 % of it).
      const double band = std::max(p_.surface.plane_distance_m, 2.5 * sigma);
      const std::vector<Eigen::Vector3d> under = sa_->scanPoints(t.position, footprint_m_);
      std::size_t in_band = 0;
      for (const auto& q : under) in_band += std::abs(t.normal.dot(q - t.position)) <= band ? 1 : 0;
      same_frac = under.empty() ? 0.0 : static_cast<double>(in_band) / static_cast<double>(under.size());
    }
    if (model && same_frac < 0.85) {
      return Verdict{"edge", fmt("only %.0f%% of the probe footprint lies on the same surface", 100 * same_frac)};
    }
    const Eigen::Vector3d off = centroid - t.position;
    const double tangential = (off - t.normal * t.normal.dot(off)).norm();
    // A full disc's centroid is its centre; half a disc's is 0.42 r off.
    if (tangential > 0.3 * footprint_m_) {
      return Verdict{"edge", fmt("probe footprint is not covered by the scan (centroid %.3f m off)", tangential)};
    }
    if (!on_plane) {  // planes: judged on the local fit above
      const double rms = std::sqrt(sq / static_cast<double>(fp.size()));
      const double tol = std::hypot(p_.max_residual_m, kNoiseAllowance * sigma);
      t.metadata["residual_m"] = num(rms);
      if (rms > tol) {
        return Verdict{"rough", fmt2("surface residual %.4f m over the footprint exceeds %.4f m", rms, tol) +
                                    fmt2(" (max_residual_m %.4f with the sensor's noise %.4f m)", p_.max_residual_m,
                                         sigma)};
      }
    }
    const Eigen::Vector3d standoff = t.position + p_.standoff_m * t.normal;
    if (!free_->sphereFree(standoff, p_.cage_radius_m + p_.cage_margin_m)) {
      return Verdict{"standoff_blocked", fmt2("cage sphere r=%.2f m at %.2f m out along the normal is not free",
                                              p_.cage_radius_m + p_.cage_margin_m, p_.standoff_m)};
    }
    // The last contact_exclusion_m before the surface is left out: the probe touches it.
    const double end_m = p_.corridor_radius_m + exclusion_m_;
    if (end_m < p_.standoff_m &&
        !free_->capsuleFree(standoff, t.position + end_m * t.normal, p_.corridor_radius_m)) {
      return Verdict{"corridor_blocked", fmt2("approach corridor r=%.2f m from the standoff to %.2f m off the "
                                              "surface is not free",
                                              p_.corridor_radius_m, end_m)};
    }
    return std::nullopt;
  }

  /// Snaps an approximate location to the scanned surface, then checks it as
  /// a candidate; failures flag the target (metadata) instead of dropping it
  /// unless reject_flagged.
  void snapExternal(const std::string& id, const std::string& source, const Eigen::Vector3d& p,
                    const std::optional<Eigen::Vector3d>& hint, std::map<std::string, std::string> meta,
                    ExtractionResult& r) const {
    const auto& pts = sa_->points();
    const std::vector<int> near = sa_->radius(p, p_.snap_search_m);
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int pass = 0; pass < 2 && best < 0; ++pass) {  // with a hint, prefer agreeing normals
      for (int i : near) {
        const SurfacePoint& q = pts[static_cast<std::size_t>(i)];
        if (!q.has_normal) continue;
        if (pass == 0 && hint && q.normal.dot(*hint) < std::cos(kPi / 4)) continue;
        const double d = (q.position - p).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
    }
    if (best < 0) {
      r.rejected.push_back({p, hint.value_or(Eigen::Vector3d::Zero()), "no_surface",
                            source + " " + id + ": no scanned surface within snap search radius " +
                                num(p_.snap_search_m) + " m"});
      return;
    }
    const SurfacePoint& q = pts[static_cast<std::size_t>(best)];
    Target t;
    t.id = id;
    t.source = source;
    t.metadata = std::move(meta);
    // The foot of p on the fitted surface is the better snap, if the scan is there.
    locate(p, q.model, t);
    if (q.model >= 0) {
      const int at = sa_->nearest(t.position);
      if (at < 0 || (pts[static_cast<std::size_t>(at)].position - t.position).norm() > 2.0 * p_.surface.sample_voxel_m) {
        locate(q.position, q.model, t);
      }
    } else {
      t.position = q.position;
      t.normal = q.normal;
    }
    const double snap = (t.position - p).norm();
    t.metadata["snap_m"] = num(snap);
    std::vector<Verdict> flags;
    if (snap > p_.max_snap_m) {
      flags.push_back({"snap_too_far", fmt2("snapped %.3f m, more than max_snap_m %.3f", snap, p_.max_snap_m)});
    }
    if (hint) {
      const double a = angleDeg(*hint, t.normal);
      t.metadata["normal_change_deg"] = fmt("%.1f", a);
      if (a > 30) {
        flags.push_back({"normal_mismatch", fmt("given normal differs from the surface's by %.1f deg", a)});
        if (source == "aruco") t.normal = hint->normalized();  // keep what the marker says
      }
    }
    if (q.model < 0 && !p_.allow_unknown_surface) {
      flags.push_back({"unsegmented", "nearest surface is neither a plane nor a cylinder"});
    }
    if (auto v = check(t, q.model)) flags.push_back(*v);
    if (!flags.empty()) {
      std::string codes, details;
      for (const auto& f : flags) {
        codes += (codes.empty() ? "" : ",") + f.code;
        details += (details.empty() ? "" : "; ") + f.detail;
      }
      if (p_.reject_flagged) {
        r.rejected.push_back({t.position, t.normal, flags.front().code, source + " " + id + ": " + details});
        return;
      }
      t.metadata["flags"] = codes;
      t.metadata["flag_detail"] = details;
    }
    r.targets.push_back(std::move(t));
  }

  Params p_;
  std::vector<CmlPoint> cml_;
  unsigned seed_ = 1;
  std::unique_ptr<SurfaceAnalysis> sa_;
  std::unique_ptr<FreeSpace> free_;
  double footprint_m_ = 0.05;
  double exclusion_m_ = 0.08;
};

using P = Params;

/// Each parameter once: declaration (default: Params' initializer) and the field it sets.
ParamBindings<P> bindings() {
  const P d;
  const std::vector<std::string> backends = {"auto", "fcl", "octree", "cloud"};
  ParamBindings<P> b;
  b.real("spacing_m", &P::spacing_m, d.spacing_m, "m", "distance between candidate targets (Poisson disk)", 0.01, 100)
      .integer("count", &P::count, d.count, "number of targets wanted, spread by farthest-point selection "
                                            "among feasible candidates (0: use spacing_m)", 0, 1e6)
      .integer("max_candidates", &P::max_candidates, d.max_candidates, "cap on candidates checked", 1, 1e7)
      .flag("surface_targets", &P::surface_targets, d.surface_targets, "spread targets over the surfaces (off: only CML/ArUco)")
      .real("sample_voxel_m", [](P& p) -> auto& { return p.surface.sample_voxel_m; }, d.surface.sample_voxel_m, "m",
            "voxel size of the subsampled cloud", 0.002, 1)
      .real("normal_radius_m", [](P& p) -> auto& { return p.surface.normal_radius_m; }, d.surface.normal_radius_m, "m",
            "neighbourhood radius of normal estimation", 0.005, 2)
      .real("smoothness_rad", [](P& p) -> auto& { return p.surface.smoothness_rad; }, d.surface.smoothness_rad, "rad",
            "region growing: max angle between neighbour normals", 0.005, 1.5)
      .real("region_curvature", [](P& p) -> auto& { return p.surface.region_curvature; }, d.surface.region_curvature, "",
            "region growing: curvature below which a point seeds growth", 0, 1)
      .integer("min_segment_points", [](P& p) -> auto& { return p.surface.min_segment_points; },
               d.surface.min_segment_points, "smallest surface region / model, in subsampled points", 3, 1e7)
      .real("plane_distance_m", [](P& p) -> auto& { return p.surface.plane_distance_m; }, d.surface.plane_distance_m, "m",
            "plane RANSAC inlier distance", 1e-4, 1)
      .real("cylinder_distance_m", [](P& p) -> auto& { return p.surface.cylinder_distance_m; }, d.surface.cylinder_distance_m,
            "m", "cylinder RANSAC inlier distance", 1e-4, 1)
      .real("max_fit_radius_m", [](P& p) -> auto& { return p.surface.max_fit_radius_m; }, d.surface.max_fit_radius_m, "m",
            "largest cylinder radius fitted (larger curvature counts as plane)", 0.05, 100)
      .flag("estimate_noise", [](P& p) -> auto& { return p.surface.estimate_noise; }, d.surface.estimate_noise,
            "estimate the scan's noise against range from its planes (sigma^2 = a + b r^4) and allow 1.5 sigma "
            "on top of max_residual_m, max_curvature and the flatness of unsegmented patches (off: fixed thresholds)")
      .real("max_noise_m", [](P& p) -> auto& { return p.surface.max_noise_m; }, d.surface.max_noise_m, "m",
            "cap on the estimated scan noise at any range", 0, 1)
      .real("probe_footprint_radius_m", &P::footprint_radius_m, d.footprint_radius_m, "m", "radius over which the surface must be flat and covered (at least 2 sample voxels)", 0.005, 1)
      .real("max_residual_m", &P::max_residual_m, d.max_residual_m, "m", "RMS distance of the footprint's points from the fitted surface", 1e-5, 1)
      .real("max_curvature", &P::max_curvature, d.max_curvature, "", "surface variation allowed on planes (corners, kinks)", 0, 1)
      .real("min_pipe_radius_m", &P::min_pipe_radius_m, d.min_pipe_radius_m, "m", "smallest pipe radius the probe can sit on", 0, 100)
      .real("min_normal_elevation_rad", &P::min_elevation_rad, d.min_elevation_rad, "rad", "lowest reachable normal elevation (asin n_z)", -1.5708, 1.5708)
      .real("max_normal_elevation_rad", &P::max_elevation_rad, d.max_elevation_rad, "rad", "highest reachable normal elevation (asin n_z)", -1.5708, 1.5708)
      .real("standoff_m", &P::standoff_m, d.standoff_m, "m", "pre-contact waypoint distance along the normal (paper: 0.5)", 0.05, 10)
      .real("cage_radius_m", &P::cage_radius_m, d.cage_radius_m, "m", "vehicle cage sphere radius", 0.01, 5)
      .real("cage_margin_m", &P::cage_margin_m, d.cage_margin_m, "m", "extra clearance around the cage at the standoff", 0, 5)
      .real("corridor_radius_m", &P::corridor_radius_m, d.corridor_radius_m, "m", "radius of the straight approach capsule", 0.001, 5)
      .real("contact_exclusion_m", &P::contact_exclusion_m, d.contact_exclusion_m, "m", "corridor ends this far from the surface plus its radius (the probe touches the wall); at least 1.8 OctoMap voxels", 0, 5)
      .flag("unknown_is_occupied", &P::unknown_is_occupied, d.unknown_is_occupied, "treat unmapped space as occupied in standoff/corridor checks")
      .text("collision_backend", &P::collision_backend, d.collision_backend, "auto: fcl with an OctoMap, else cloud", backends)
      .flag("allow_unknown_surface", &P::allow_unknown_surface, d.allow_unknown_surface, "accept targets on regions that fit neither plane nor cylinder")
      .text("cml_csv", &P::cml_csv, d.cml_csv, "CSV of condition-monitoring locations id,x,y,z[,nx,ny,nz] (empty: none)")
      .real("max_snap_m", &P::max_snap_m, d.max_snap_m, "m", "CML/ArUco targets moved farther than this by snapping are flagged", 0, 100)
      .real("snap_search_m", &P::snap_search_m, d.snap_search_m, "m", "search radius for the surface under a CML/ArUco location", 0.001, 100)
      .text("images_dir", &P::images_dir, d.images_dir, "directory with images and cameras.json for ArUco targets (empty: none)")
      .text("aruco_dictionary", &P::aruco_dictionary, d.aruco_dictionary, "ArUco dictionary", arucoDictionaryNames())
      .real("aruco_marker_length_m", &P::aruco_marker_length_m, d.aruco_marker_length_m, "m", "printed marker side length (black square)", 0.001, 10)
      .flag("reject_flagged", &P::reject_flagged, d.reject_flagged, "reject flagged CML/ArUco targets instead of keeping them with flags");
  return b;
}

}  // namespace

std::vector<ParamDecl> surfaceTargetsParams() { return bindings().declarations(); }

std::unique_ptr<TargetExtractor> makeSurfaceTargets(const ParamSet& s) {
  Params p = bindings().read(s);
  AERONDT_THROW_UNLESS(p.min_elevation_rad <= p.max_elevation_rad, "min_normal_elevation_rad",
                       p.min_elevation_rad, "max_normal_elevation_rad", p.max_elevation_rad);
  AERONDT_THROW_UNLESS(p.surface.normal_radius_m >= 1.5 * p.surface.sample_voxel_m, "normal_radius_m",
                       p.surface.normal_radius_m, "needs >= 1.5 sample_voxel_m", p.surface.sample_voxel_m);
  return std::make_unique<SurfaceTargets>(std::move(p));
}

}  // namespace aerondt::target_extractor
