// CollisionChecker: FCL against the OctoMap for occupied space, plus a dense
// voxel grid of the map's bounding box that knows which voxels are unknown
// (FCL treats a missing octree node as free) and a Euclidean distance field
// to the nearest blocked (occupied, or unknown if so configured) voxel.
//
// The distance field gives a conservative lower bound and an upper bound on
// the clearance of any point in O(1); only points whose bounds straddle the
// query radius (a band about one voxel wide around obstacles) are decided
// exactly: by exact sphere-box tests against the grid's blocked voxels when
// the grid has the octree's resolution (its cells are then exactly the
// voxels), else (or with CollisionOptions::fcl_exact) by FCL sphere/capsule
// collide against fcl::OcTree for occupied space plus the grid's unknown
// voxels. Clearance near obstacles is FCL's distance to the occupied octree
// and the exact distance to the unknown voxels. Everything outside the grid
// is unknown.
#include "aerondt/map/collision_checker.hpp"

#include "aerondt/core/error.hpp"

#include <fcl/fcl.h>
#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace aerondt {
namespace {

constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kOccupied = 1;
constexpr std::uint8_t kUnknown = 2;

/// Cells kept in memory: one byte of state and one float of distance each
/// (the plant hall, 22 x 14 x 8 m, is 19.7 M cells at 5 cm).
constexpr std::size_t kMaxCells = 32u * 1024u * 1024u;
/// Distances beyond this are stored as this (clearance queries cap lower).
constexpr float kDistanceCapM = 8.0f;
constexpr double kSqrt3 = 1.7320508075688772;

/// Felzenszwalb & Huttenlocher 1D squared distance transform of f (n values)
/// into d, with scratch v (n ints) and z (n + 1 doubles).
void edt1d(const double* f, double* d, int n, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = 0.0;
    for (;;) {
      const int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p);
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) {  // k == 0 and the new parabola dominates everywhere seen
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      k = 0;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

double pointBoxDistanceSq(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                          const Eigen::Vector3d& hi) {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double e = p[i] < lo[i] ? lo[i] - p[i] : (p[i] > hi[i] ? p[i] - hi[i] : 0.0);
    s += e * e;
  }
  return s;
}

/// Is the squared distance from the segment [a, b] to the box [lo, hi] at most r2?
bool segmentNearBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi, double r2) {
  // Distance from a segment to a box is convex along the segment; ternary
  // search finds its minimum to well below a millimetre in 40 steps.
  double t0 = 0.0;
  double t1 = 1.0;
  const Eigen::Vector3d d = b - a;
  for (int it = 0; it < 40; ++it) {
    const double m1 = t0 + (t1 - t0) / 3.0;
    const double m2 = t1 - (t1 - t0) / 3.0;
    if (pointBoxDistanceSq(a + m1 * d, lo, hi) < pointBoxDistanceSq(a + m2 * d, lo, hi)) {
      t1 = m2;
    } else {
      t0 = m1;
    }
  }
  return pointBoxDistanceSq(a + 0.5 * (t0 + t1) * d, lo, hi) <= r2;
}

}  // namespace

struct CollisionChecker::Impl {
  std::shared_ptr<const octomap::OcTree> tree;
  CollisionOptions options;
  std::shared_ptr<fcl::OcTree<double>> fcl_tree;
  bool has_occupied = false;
  /// Grid at the tree's resolution: its cells are exactly the voxels, so
  /// exact checks run on the grid; a coarsened grid defers occupied space
  /// to FCL against the octree.
  bool grid_exact = true;

  // Dense grid: cell (i, j, k) covers origin + [i, i+1) * res ...
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double res = 0.1;
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint8_t> state;
  std::vector<float> dist_m;  ///< centre to nearest blocked centre, capped

  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny + j) * nx + i;
  }
  [[nodiscard]] bool blocked(std::uint8_t s) const {
    return s == kOccupied || (s == kUnknown && options.unknown_is_occupied);
  }
  [[nodiscard]] bool inside(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = (p - origin) / res;
    return q.x() >= 0 && q.y() >= 0 && q.z() >= 0 && q.x() < nx && q.y() < ny && q.z() < nz;
  }
  [[nodiscard]] Eigen::Vector3d cellLo(int i, int j, int k) const {
    return origin + res * Eigen::Vector3d(i, j, k);
  }

  void build();
  void computeDistanceField();

  /// Bounds on the distance from p to the nearest blocked voxel (from the
  /// distance field). Outside the grid: {0, 0} when unknown is occupied.
  void bounds(const Eigen::Vector3d& p, double& lower, double& upper) const;

  [[nodiscard]] bool occupiedHits(const fcl::CollisionGeometry<double>& g,
                                  const fcl::Transform3<double>& tf) const;
  /// Does a blocked cell of the grid (unknown if so configured, and
  /// occupied if occupied_too) intersect the sphere / swept sphere?
  [[nodiscard]] bool cellsWithinSphere(const Eigen::Vector3d& p, double r,
                                       bool occupied_too) const;
  [[nodiscard]] bool cellsWithinCapsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        double r, bool occupied_too) const;
  [[nodiscard]] bool counts(std::uint8_t s, bool occupied_too) const {
    return (s == kUnknown && options.unknown_is_occupied) || (occupied_too && s == kOccupied);
  }
  [[nodiscard]] bool sphereFreeExact(const Eigen::Vector3d& p, double r) const;
  [[nodiscard]] bool capsuleFreeExact(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      double r) const;
  [[nodiscard]] double occupiedDistance(const Eigen::Vector3d& p, double max_m) const;
  [[nodiscard]] double unknownDistance(const Eigen::Vector3d& p, double max_m) const;
};

void CollisionChecker::Impl::build() {
  const double tree_res = tree->getResolution();
  double mx = 0, my = 0, mz = 0, Mx = 0, My = 0, Mz = 0;
  tree->getMetricMin(mx, my, mz);
  tree->getMetricMax(Mx, My, Mz);
  if (tree->size() == 0 || !(Mx > mx) || !(My > my) || !(Mz > mz)) {
    nx = ny = nz = 0;
    res = tree_res;
    return;
  }
  // Grid resolution: the tree's, doubled until the grid fits in memory.
  // Coarse cells are conservative: occupied if any occupied leaf touches
  // them, free only if free leaves cover them completely.
  res = tree_res;
  int level = 0;
  for (;;) {
    const Eigen::Vector3d lo(std::floor(mx / res) - 1, std::floor(my / res) - 1,
                             std::floor(mz / res) - 1);
    const Eigen::Vector3d hi(std::ceil(Mx / res) + 1, std::ceil(My / res) + 1,
                             std::ceil(Mz / res) + 1);
    origin = lo * res;
    nx = static_cast<int>(hi.x() - lo.x());
    ny = static_cast<int>(hi.y() - lo.y());
    nz = static_cast<int>(hi.z() - lo.z());
    if (static_cast<std::size_t>(nx) * ny * nz <= kMaxCells || level >= 8) break;
    res *= 2.0;
    ++level;
  }
  grid_exact = level == 0 && !options.fcl_exact;
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  state.assign(n, kUnknown);
  const double fine_per_cell = std::pow(8.0, level);
  std::vector<float> free_fill;
  if (level > 0) free_fill.assign(n, 0.0f);

  const double thr = options.occupancy_threshold;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const bool occ = it->getOccupancy() >= thr;
    const double s = it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3d lo = (c.array() - s / 2 - origin.array()) / res;
    const Eigen::Vector3d hi = (c.array() + s / 2 - origin.array()) / res;
    // Cells overlapping the leaf (a small epsilon keeps shared faces out).
    const int i0 = std::max(0, static_cast<int>(std::floor(lo.x() + 1e-6)));
    const int j0 = std::max(0, static_cast<int>(std::floor(lo.y() + 1e-6)));
    const int k0 = std::max(0, static_cast<int>(std::floor(lo.z() + 1e-6)));
    const int i1 = std::min(nx, static_cast<int>(std::ceil(hi.x() - 1e-6)));
    const int j1 = std::min(ny, static_cast<int>(std::ceil(hi.y() - 1e-6)));
    const int k1 = std::min(nz, static_cast<int>(std::ceil(hi.z() - 1e-6)));
    const double leaf_fine = std::pow(s / tree_res, 3.0);
    for (int k = k0; k < k1; ++k) {
      for (int j = j0; j < j1; ++j) {
        for (int i = i0; i < i1; ++i) {
          const std::size_t id = index(i, j, k);
          if (occ) {
            state[id] = kOccupied;
            has_occupied = true;
          } else if (state[id] != kOccupied) {
            if (level == 0) {
              state[id] = kFree;
            } else {
              // A leaf at least one cell big covers the whole cell.
              free_fill[id] += static_cast<float>(std::min(leaf_fine, fine_per_cell));
              if (free_fill[id] >= fine_per_cell - 0.5) state[id] = kFree;
            }
          }
        }
      }
    }
  }
  computeDistanceField();
}

void CollisionChecker::Impl::computeDistanceField() {
  // Squared distances in cells, in place in dist_m (float holds the
  // integers involved exactly; "no blocked cell on this line" stays huge).
  const std::size_t n = state.size();
  constexpr float kBig = 1e12f;
  dist_m.resize(n);
  for (std::size_t id = 0; id < n; ++id) dist_m[id] = blocked(state[id]) ? 0.0f : kBig;
  const int m = std::max({nx, ny, nz});
  std::vector<double> f(m), d(m), z(m + 1);
  std::vector<int> v(m);
  auto pass = [&](int len, auto&& at) {
    for (int q = 0; q < len; ++q) f[q] = dist_m[at(q)];
    edt1d(f.data(), d.data(), len, v.data(), z.data());
    for (int q = 0; q < len; ++q) dist_m[at(q)] = static_cast<float>(std::min<double>(d[q], kBig));
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) pass(nx, [&](int q) { return index(q, j, k); });
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) pass(ny, [&](int q) { return index(i, q, k); });
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) pass(nz, [&](int q) { return index(i, j, q); });
  for (std::size_t id = 0; id < n; ++id) {
    dist_m[id] = static_cast<float>(
        std::min<double>(std::sqrt(static_cast<double>(dist_m[id])) * res, kDistanceCapM));
  }
}

void CollisionChecker::Impl::bounds(const Eigen::Vector3d& p, double& lower,
                                    double& upper) const {
  if (!p.allFinite()) {
    lower = upper = 0.0;
    return;
  }
  if (!inside(p)) {
    if (options.unknown_is_occupied) {
      lower = upper = 0.0;
    } else {
      // Every occupied voxel is inside the grid: at least the gap to it.
      const Eigen::Vector3d hi = origin + res * Eigen::Vector3d(nx, ny, nz);
      lower = std::sqrt(pointBoxDistanceSq(p, origin, hi));
      upper = has_occupied ? std::numeric_limits<double>::infinity() : lower + 1e9;
    }
    return;
  }
  const Eigen::Vector3d q = (p - origin) / res;
  const int i = std::clamp(static_cast<int>(q.x()), 0, nx - 1);
  const int j = std::clamp(static_cast<int>(q.y()), 0, ny - 1);
  const int k = std::clamp(static_cast<int>(q.z()), 0, nz - 1);
  const double dc = dist_m[index(i, j, k)];
  const Eigen::Vector3d centre = cellLo(i, j, k) + Eigen::Vector3d::Constant(res / 2);
  const double off = (p - centre).norm();
  // Nearest blocked cube with centre b: |p-b| >= dc - off, and the cube's
  // nearest point is within res*sqrt(3)/2 of b.
  lower = std::max(0.0, dc - off - res * kSqrt3 / 2);
  upper = dc >= kDistanceCapM ? std::numeric_limits<double>::infinity() : dc + off;
}

bool CollisionChecker::Impl::occupiedHits(const fcl::CollisionGeometry<double>& g,
                                          const fcl::Transform3<double>& tf) const {
  if (!has_occupied) return false;
  fcl::CollisionRequest<double> req;
  fcl::CollisionResult<double> out;
  fcl::collide(fcl_tree.get(), fcl::Transform3<double>::Identity(), &g, tf, req, out);
  return out.isCollision();
}

bool CollisionChecker::Impl::cellsWithinSphere(const Eigen::Vector3d& p, double r,
                                               bool occupied_too) const {
  if (!options.unknown_is_occupied && !occupied_too) return false;
  const Eigen::Vector3d lo = (p.array() - r - origin.array()) / res;
  const Eigen::Vector3d hi = (p.array() + r - origin.array()) / res;
  if (lo.x() < 0 || lo.y() < 0 || lo.z() < 0 || hi.x() >= nx || hi.y() >= ny || hi.z() >= nz) {
    // Reaches outside the grid: unknown (and nothing occupied is there).
    if (options.unknown_is_occupied) return true;
  }
  const Eigen::Vector3d lo_c = lo.cwiseMax(Eigen::Vector3d::Zero());
  const Eigen::Vector3d hi_c = hi.cwiseMin(Eigen::Vector3d(nx - 1, ny - 1, nz - 1));
  const double r2 = r * r;
  for (int k = static_cast<int>(lo_c.z()); k <= static_cast<int>(hi_c.z()); ++k) {
    for (int j = static_cast<int>(lo_c.y()); j <= static_cast<int>(hi_c.y()); ++j) {
      for (int i = static_cast<int>(lo_c.x()); i <= static_cast<int>(hi_c.x()); ++i) {
        if (!counts(state[index(i, j, k)], occupied_too)) continue;
        const Eigen::Vector3d c0 = cellLo(i, j, k);
        if (pointBoxDistanceSq(p, c0, c0 + Eigen::Vector3d::Constant(res)) <= r2) return true;
      }
    }
  }
  return false;
}

bool CollisionChecker::Impl::cellsWithinCapsule(const Eigen::Vector3d& a,
                                                const Eigen::Vector3d& b, double r,
                                                bool occupied_too) const {
  if (!options.unknown_is_occupied && !occupied_too) return false;
  const Eigen::Vector3d mn = a.cwiseMin(b);
  const Eigen::Vector3d mx = a.cwiseMax(b);
  const Eigen::Vector3d lo = (mn.array() - r - origin.array()) / res;
  const Eigen::Vector3d hi = (mx.array() + r - origin.array()) / res;
  if (lo.x() < 0 || lo.y() < 0 || lo.z() < 0 || hi.x() >= nx || hi.y() >= ny || hi.z() >= nz) {
    if (options.unknown_is_occupied) return true;
  }
  const Eigen::Vector3d lo_c = lo.cwiseMax(Eigen::Vector3d::Zero());
  const Eigen::Vector3d hi_c = hi.cwiseMin(Eigen::Vector3d(nx - 1, ny - 1, nz - 1));
  const double r2 = r * r;
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(res / 2);
  // A cell is only tested exactly when its centre is within reach.
  const double reach2 = (r + res * kSqrt3 / 2) * (r + res * kSqrt3 / 2);
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  for (int k = static_cast<int>(lo_c.z()); k <= static_cast<int>(hi_c.z()); ++k) {
    for (int j = static_cast<int>(lo_c.y()); j <= static_cast<int>(hi_c.y()); ++j) {
      for (int i = static_cast<int>(lo_c.x()); i <= static_cast<int>(hi_c.x()); ++i) {
        if (!counts(state[index(i, j, k)], occupied_too)) continue;
        const Eigen::Vector3d c0 = cellLo(i, j, k);
        const Eigen::Vector3d c1 = c0 + Eigen::Vector3d::Constant(res);
        const Eigen::Vector3d centre = c0 + half;
        const double t = len2 > 0 ? std::clamp((centre - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const Eigen::Vector3d q = a + t * ab;
        if ((q - centre).squaredNorm() > reach2) continue;
        if (pointBoxDistanceSq(q, c0, c1) <= r2) return true;  // quick accept
        if (segmentNearBox(a, b, c0, c1, r2)) return true;
      }
    }
  }
  return false;
}

bool CollisionChecker::Impl::sphereFreeExact(const Eigen::Vector3d& p, double r) const {
  if (grid_exact) return !cellsWithinSphere(p, r, true);
  if (cellsWithinSphere(p, r, false)) return false;
  if (!has_occupied) return true;
  fcl::Sphere<double> s(r);
  fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
  tf.translation() = p;
  return !occupiedHits(s, tf);
}

bool CollisionChecker::Impl::capsuleFreeExact(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                              double r) const {
  const Eigen::Vector3d ab = b - a;
  const double len = ab.norm();
  if (len < 1e-9) return sphereFreeExact(a, r);
  if (grid_exact) return !cellsWithinCapsule(a, b, r, true);
  if (cellsWithinCapsule(a, b, r, false)) return false;
  if (!has_occupied) return true;
  // fcl::Capsule is centred on its frame, axis along z.
  fcl::Capsule<double> cap(r, len);
  fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
  tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ab / len)
                    .toRotationMatrix();
  tf.translation() = 0.5 * (a + b);
  return !occupiedHits(cap, tf);
}

double CollisionChecker::Impl::occupiedDistance(const Eigen::Vector3d& p, double max_m) const {
  if (!has_occupied) return max_m;
  // A tiny sphere stands for the point.
  constexpr double kR = 1e-4;
  fcl::Sphere<double> s(kR);
  fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
  tf.translation() = p;
  fcl::DistanceRequest<double> req;
  fcl::DistanceResult<double> out;
  out.min_distance = max_m;
  fcl::distance(fcl_tree.get(), fcl::Transform3<double>::Identity(), &s, tf, req, out);
  const double d = out.min_distance + kR;
  return std::clamp(d, 0.0, max_m);
}

double CollisionChecker::Impl::unknownDistance(const Eigen::Vector3d& p, double max_m) const {
  if (!options.unknown_is_occupied) return max_m;
  if (!inside(p)) return 0.0;
  // Outside the grid is unknown too.
  const Eigen::Vector3d hi_m = origin + res * Eigen::Vector3d(nx, ny, nz);
  double best = max_m;
  for (int a = 0; a < 3; ++a) {
    best = std::min({best, p[a] - origin[a], hi_m[a] - p[a]});
  }
  const Eigen::Vector3d lo = (p.array() - best - origin.array()) / res;
  const Eigen::Vector3d hi = (p.array() + best - origin.array()) / res;
  double best2 = best * best;
  const int i0 = std::max(0, static_cast<int>(lo.x())), i1 = std::min(nx - 1, int(hi.x()));
  const int j0 = std::max(0, static_cast<int>(lo.y())), j1 = std::min(ny - 1, int(hi.y()));
  const int k0 = std::max(0, static_cast<int>(lo.z())), k1 = std::min(nz - 1, int(hi.z()));
  for (int k = k0; k <= k1; ++k) {
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        if (state[index(i, j, k)] != kUnknown) continue;
        const Eigen::Vector3d c0 = cellLo(i, j, k);
        best2 = std::min(best2, pointBoxDistanceSq(p, c0, c0 + Eigen::Vector3d::Constant(res)));
      }
    }
  }
  return std::sqrt(best2);
}

CollisionChecker::CollisionChecker(std::shared_ptr<const octomap::OcTree> tree,
                                   CollisionOptions options)
    : impl_(std::make_unique<Impl>()) {
  AERONDT_THROW_UNLESS(tree != nullptr, "CollisionChecker needs an octree");
  AERONDT_THROW_UNLESS(options.occupancy_threshold > 0.0 && options.occupancy_threshold < 1.0,
                       "CollisionChecker occupancy_threshold (must be in (0, 1))",
                       options.occupancy_threshold);
  impl_->tree = std::move(tree);
  impl_->options = options;
  impl_->fcl_tree = std::make_shared<fcl::OcTree<double>>(impl_->tree);
  impl_->fcl_tree->setOccupancyThres(options.occupancy_threshold);
  impl_->fcl_tree->setFreeThres(options.occupancy_threshold);
  impl_->fcl_tree->computeLocalAABB();
  impl_->build();
}

CollisionChecker::~CollisionChecker() = default;

const CollisionOptions& CollisionChecker::options() const { return impl_->options; }

bool CollisionChecker::sphereFree(const Eigen::Vector3d& p, double radius_m) const {
  if (!p.allFinite() || !std::isfinite(radius_m)) return false;
  const double r = std::max(radius_m, 0.0);
  if (impl_->nx == 0) return !impl_->options.unknown_is_occupied;
  double lower = 0.0, upper = 0.0;
  impl_->bounds(p, lower, upper);
  if (lower > r) return true;
  if (upper <= r) return false;
  return impl_->sphereFreeExact(p, r);
}

bool CollisionChecker::capsuleFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   double radius_m) const {
  if (!a.allFinite() || !b.allFinite() || !std::isfinite(radius_m)) return false;
  const double r = std::max(radius_m, 0.0);
  if (impl_->nx == 0) return !impl_->options.unknown_is_occupied;
  const Eigen::Vector3d ab = b - a;
  const double len = ab.norm();
  if (len < 1e-9) return sphereFree(a, r);
  const Eigen::Vector3d dir = ab / len;
  // Sphere tracing on the distance field: a point with lower-bound
  // clearance L > r clears every point within L - r of it. Where the bounds
  // cannot decide, a piece one voxel long is decided exactly.
  const double piece = impl_->res;
  double t = 0.0;
  while (t < len) {
    const Eigen::Vector3d q = a + t * dir;
    double lower = 0.0, upper = 0.0;
    impl_->bounds(q, lower, upper);
    if (upper <= r) return false;
    if (lower > r + 0.25 * piece) {
      t += lower - r;
      continue;
    }
    const double t1 = std::min(len, t + piece);
    if (!impl_->capsuleFreeExact(q, a + t1 * dir, r)) return false;
    t = t1;
  }
  return sphereFree(b, r);
}

double CollisionChecker::clearance(const Eigen::Vector3d& p, double max_m) const {
  if (!p.allFinite() || !(max_m > 0.0)) return 0.0;
  if (impl_->nx == 0) return impl_->options.unknown_is_occupied ? 0.0 : max_m;
  double lower = 0.0, upper = 0.0;
  impl_->bounds(p, lower, upper);
  if (lower >= max_m) return max_m;
  if (upper <= 0.0) return 0.0;
  const double cap = std::min(max_m, upper);
  return std::min(impl_->occupiedDistance(p, cap), impl_->unknownDistance(p, cap));
}

}  // namespace aerondt
