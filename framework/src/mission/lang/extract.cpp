// Selection of extracted targets for <Targets><Extract> (mission/extract.hpp).
#include "aerondt/mission/extract.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace aerondt::mission {

namespace {

bool inBox(const ExtractRegion& r, const Eigen::Vector3d& p) {
  return (p.array() >= r.min.array()).all() && (p.array() <= r.max.array()).all();
}

/// Index of the axis along which the points spread most.
int longestAxis(const std::vector<Target>& ts) {
  if (ts.empty()) return 1;
  Eigen::Vector3d lo = ts.front().position, hi = lo;
  for (const auto& t : ts) {
    lo = lo.cwiseMin(t.position);
    hi = hi.cwiseMax(t.position);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  return axis;
}

void sortAlong(std::vector<Target>& ts) {
  const int a = longestAxis(ts);
  std::stable_sort(ts.begin(), ts.end(), [a](const Target& x, const Target& y) {
    if (x.position[a] != y.position[a]) return x.position[a] < y.position[a];
    return x.id < y.id;
  });
}

std::vector<Target> farthestPoints(std::vector<Target> ts, int count) {
  if (static_cast<int>(ts.size()) <= count) return ts;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& t : ts) c += t.position;
  c /= static_cast<double>(ts.size());
  std::size_t first = 0;
  for (std::size_t i = 1; i < ts.size(); ++i) {
    if ((ts[i].position - c).squaredNorm() < (ts[first].position - c).squaredNorm()) first = i;
  }
  std::vector<double> d(ts.size(), std::numeric_limits<double>::infinity());
  std::vector<std::size_t> kept{first};
  for (int k = 1; k < count; ++k) {
    const Eigen::Vector3d& last = ts[kept.back()].position;
    std::size_t best = 0;
    double best_d = -1.0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      d[i] = std::min(d[i], (ts[i].position - last).squaredNorm());
      if (d[i] > best_d) {  // ties: the first in candidate order
        best_d = d[i];
        best = i;
      }
    }
    if (best_d <= 0.0) break;
    kept.push_back(best);
  }
  std::vector<Target> out;
  for (std::size_t i : kept) out.push_back(std::move(ts[i]));
  return out;
}

std::vector<Target> thinBySpacing(std::vector<Target> ts, double spacing_m) {
  sortAlong(ts);
  std::vector<Target> out;
  for (auto& t : ts) {
    bool free = true;
    for (const auto& k : out) free = free && (k.position - t.position).norm() >= spacing_m;
    if (free) out.push_back(std::move(t));
  }
  return out;
}

/// Moves a cylinder target round its axis to where its normal is nearest
/// `facing` (unchanged when the axis is along `facing` or unknown).
void seatFacing(Target& t, const Eigen::Vector3d& facing) {
  if (t.surface != SurfaceType::Cylinder || t.axis.norm() < 1e-9 || !(t.radius_m > 0.0)) return;
  const Eigen::Vector3d a = t.axis.normalized();
  const Eigen::Vector3d f = facing.normalized();
  Eigen::Vector3d n = f - f.dot(a) * a;
  if (n.norm() < 1e-6) return;
  n.normalize();
  const Eigen::Vector3d centre = t.position - t.radius_m * t.normal.normalized();
  const Eigen::Vector3d p = centre + t.radius_m * n;
  t.metadata["seat_moved_m"] = fmt::format("{:.3f}", (p - t.position).norm());
  t.position = p;
  t.normal = n;
}

}  // namespace

bool matchesRegion(const ExtractRegion& r, const Target& t) {
  if (!inBox(r, t.position)) return false;
  if (r.exclude) return true;
  if (r.surface == "plane" && t.surface != SurfaceType::Plane) return false;
  if (r.surface == "cylinder") {
    if (t.surface != SurfaceType::Cylinder) return false;
    if (t.radius_m < r.min_radius_m || t.radius_m > r.max_radius_m) return false;
  }
  if (r.facing.norm() > 1e-9 && r.max_facing_deg < 180.0) {
    const double c = std::clamp(t.normal.normalized().dot(r.facing.normalized()), -1.0, 1.0);
    if (std::acos(c) * 180.0 / M_PI > r.max_facing_deg + 1e-9) return false;
  }
  return true;
}

ExtractOutcome selectExtracted(const ExtractSelection& sel, std::vector<Target> candidates,
                               const CandidateCheck& check) {
  ExtractOutcome out;
  out.candidates = static_cast<int>(candidates.size());
  std::vector<Target> pool;
  for (auto& t : candidates) {
    bool excluded = false;
    for (const auto& r : sel.regions) excluded = excluded || (r.exclude && matchesRegion(r, t));
    if (excluded) {
      ++out.excluded;
    } else {
      pool.push_back(std::move(t));
    }
  }
  bool any_region = false;
  for (const auto& r : sel.regions) any_region = any_region || !r.exclude;
  if (!any_region) {
    for (auto& t : pool) {
      t.id = sel.id_prefix + t.id;
      out.targets.push_back(std::move(t));
    }
    return out;
  }
  std::vector<bool> taken(pool.size(), false);
  for (const auto& r : sel.regions) {
    if (r.exclude) continue;
    std::vector<Target> in;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      if (taken[i] || !matchesRegion(r, pool[i])) continue;
      taken[i] = true;
      in.push_back(pool[i]);
    }
    ExtractOutcome::RegionCount rc{r.name, static_cast<int>(in.size()), 0, 0};
    if (r.seat_facing) {
      for (auto& t : in) seatFacing(t, r.facing);
    }
    if (sel.feasible_only && check) {
      std::vector<Target> ok;
      for (auto& t : in) {
        if (check(t).ok()) {
          ok.push_back(std::move(t));
        } else {
          ++rc.infeasible;
        }
      }
      in = std::move(ok);
    }
    if (r.spacing_m > 0.0) in = thinBySpacing(std::move(in), r.spacing_m);
    if (r.count > 0) in = farthestPoints(std::move(in), r.count);
    sortAlong(in);
    rc.kept = static_cast<int>(in.size());
    int k = 0;
    const int width = in.size() >= 100 ? 3 : 2;
    for (auto& t : in) {
      // A CML location or a marker keeps its own id (the plant's name for it).
      if (t.source == "cml" || t.source == "aruco") {
        t.id = sel.id_prefix + t.id;
      } else {
        t.metadata["extracted_id"] = t.id;
        t.id = fmt::format("{}{}_{:0{}d}", sel.id_prefix, r.name, ++k, width);
      }
      t.metadata["region"] = r.name;
      if (!r.material.empty()) t.metadata["material"] = r.material;
      if (r.thickness_mm > 0.0) t.metadata["nominal_thickness_mm"] = fmt::format("{:g}", r.thickness_mm);
      if (!r.magnetic) t.metadata["ferromagnetic"] = "false";
      out.targets.push_back(std::move(t));
    }
    out.regions.push_back(std::move(rc));
  }
  return out;
}

std::string ExtractOutcome::summary() const {
  std::string s = fmt::format("{} target(s) of {} candidate(s)", targets.size(), candidates);
  if (excluded > 0) s += fmt::format(", {} excluded", excluded);
  for (const auto& r : regions) {
    s += fmt::format("; {}: {} of {}", r.name, r.kept, r.matched);
    if (r.infeasible > 0) s += fmt::format(" ({} refused before flight)", r.infeasible);
  }
  return s;
}

}  // namespace aerondt::mission
