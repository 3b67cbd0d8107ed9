#include "cleaning.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

namespace aerondt::octomap_ingest {
namespace {

/// Keeps the points (and their origin indices) for which keep(i) holds.
template <class Keep>
std::size_t keepIf(PointCloud& c, Keep keep) {
  const bool indexed = !c.origin_index.empty();
  std::size_t out = 0;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    if (!keep(i)) continue;
    c.points[out] = c.points[i];
    if (indexed) c.origin_index[out] = c.origin_index[i];
    ++out;
  }
  const std::size_t dropped = c.points.size() - out;
  c.points.resize(out);
  if (indexed) c.origin_index.resize(out);
  return dropped;
}

std::string vec(const Eigen::Vector3f& v) {
  std::ostringstream s;
  s << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return s.str();
}

CleaningResult fail(CleaningResult r, const std::string& source, const std::string& why) {
  r.ok = false;
  r.reason = source + ": " + why;
  return r;
}

/// Voxel grid per origin: the centroid of the points of each (voxel, origin).
bool voxelDownsample(PointCloud& c, double voxel_m, std::string& why) {
  Eigen::Vector3f lo = c.points.front(), hi = lo;
  for (const auto& p : c.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double span = double((hi - lo).maxCoeff()) / voxel_m;
  constexpr double kMaxCells = double(1u << 21);
  if (span >= kMaxCells) {
    why = "voxel size " + std::to_string(voxel_m) + " m is too small for the cloud's extent of " +
          std::to_string((hi - lo).maxCoeff()) + " m";
    return false;
  }
  struct Entry {
    std::uint64_t cell;
    std::uint32_t origin;
    std::uint32_t index;
  };
  std::vector<Entry> e(c.points.size());
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3f d = c.points[i] - lo;
    const auto ix = static_cast<std::uint64_t>(std::floor(d.x() / voxel_m));
    const auto iy = static_cast<std::uint64_t>(std::floor(d.y() / voxel_m));
    const auto iz = static_cast<std::uint64_t>(std::floor(d.z() / voxel_m));
    e[i] = {ix | (iy << 21) | (iz << 42), c.origin_index.empty() ? 0u : c.origin_index[i],
            static_cast<std::uint32_t>(i)};
  }
  std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.origin, a.cell, a.index) < std::tie(b.origin, b.cell, b.index);
  });
  std::vector<Eigen::Vector3f> pts;
  std::vector<std::uint32_t> idx;
  for (std::size_t b = 0; b < e.size();) {
    std::size_t end = b;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (end < e.size() && e[end].cell == e[b].cell && e[end].origin == e[b].origin) {
      sum += c.points[e[end].index].cast<double>();
      ++end;
    }
    pts.push_back((sum / double(end - b)).cast<float>());
    idx.push_back(e[b].origin);
    b = end;
  }
  c.points = std::move(pts);
  if (!c.origin_index.empty()) c.origin_index = std::move(idx);
  return true;
}

}  // namespace

CleaningResult cleanCloud(PointCloud& c, const CleaningOptions& o, const std::string& source) {
  CleaningResult r;
  CleaningStats& s = r.stats;
  s.in = c.points.size();
  if (s.in == 0) return fail(r, source, "is empty: no points");
  if (!c.origin_index.empty() && c.origin_index.size() != c.points.size())
    return fail(r, source, "origin index does not match the points");
  if (c.origins.empty()) c.origins.push_back(Eigen::Vector3f::Zero());
  for (auto& idx : c.origin_index) {
    if (idx >= c.origins.size()) return fail(r, source, "origin index out of range");
  }

  s.dropped_nonfinite = keepIf(c, [&](std::size_t i) { return c.points[i].allFinite(); });
  if (c.points.empty())
    return fail(r, source,
                "has no valid points: all " + std::to_string(s.in) + " points are NaN or infinite");
  if (o.crop) {
    s.dropped_crop = keepIf(c, [&](std::size_t i) {
      const auto& p = c.points[i];
      return (p.array() >= o.crop_min.array()).all() && (p.array() <= o.crop_max.array()).all();
    });
    if (c.points.empty())
      return fail(r, source,
                  "has no points inside the crop box " + vec(o.crop_min) + " - " + vec(o.crop_max) +
                      " (" + std::to_string(s.in - s.dropped_nonfinite) +
                      " finite points outside it)");
  }

  // absurd coordinates or extent: a unit error (mm as m) or a corrupt file
  Eigen::Vector3f lo = c.points.front(), hi = lo;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const auto& p = c.points[i];
    if (p.cwiseAbs().maxCoeff() > o.max_abs_coord_m) {
      return fail(r, source,
                  "point " + std::to_string(i) + " at " + vec(p) + " has a coordinate beyond " +
                      std::to_string(o.max_abs_coord_m) +
                      " m: absurd for a scan (wrong units or corrupt data; a georeferenced "
                      "cloud needs offset=auto or an offset X Y Z)");
    }
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const float extent = (hi - lo).maxCoeff();
  if (extent > o.max_extent_m)
    return fail(r, source,
                "extent " + std::to_string(extent) + " m (bounds " + vec(lo) + " - " + vec(hi) +
                    ") exceeds the limit of " + std::to_string(o.max_extent_m) + " m");
  for (const auto& org : c.origins) {
    if (!org.allFinite() || org.cwiseAbs().maxCoeff() > o.max_abs_coord_m)
      return fail(r, source, "sensor origin " + vec(org) + " is not finite or absurdly far");
  }

  if (o.voxel_m > 0.0) {
    const std::size_t before = c.points.size();
    std::string why;
    if (!voxelDownsample(c, o.voxel_m, why)) return fail(r, source, why);
    s.merged_voxel = before - c.points.size();
  }
  if (o.outlier_k > 0 && c.points.size() > static_cast<std::size_t>(o.outlier_k)) {
    const auto inliers = statisticalInliers(c.points, o.outlier_k, o.outlier_std);
    std::vector<char> keep(c.points.size(), 0);
    for (std::uint32_t i : inliers) {
      if (i < keep.size()) keep[i] = 1;
    }
    s.dropped_outlier = keepIf(c, [&](std::size_t i) { return keep[i] != 0; });
    if (c.points.empty()) return fail(r, source, "outlier removal removed every point");
  }
  s.kept = c.points.size();
  r.ok = true;
  return r;
}

}  // namespace aerondt::octomap_ingest
