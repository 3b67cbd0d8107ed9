#include "free_space.hpp"

#include "surface_analysis.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#ifdef AERONDT_TARGETS_HAVE_COLLISION_CHECKER
#include "aerondt/map/collision_checker.hpp"
#endif

namespace aerondt::target_extractor {
namespace {

/// Distance from point c to the segment a-b.
double segmentDistance(const Eigen::Vector3d& c, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((c - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

/// Walks every voxel (at the finest resolution) whose box comes within r of
/// the segment a-b: blocked if any is occupied, or unknown when so configured.
class OctreeFreeSpace final : public FreeSpace {
 public:
  OctreeFreeSpace(std::shared_ptr<const octomap::OcTree> tree, bool unknown_occupied)
      : tree_(std::move(tree)), unknown_occupied_(unknown_occupied) {}
  bool sphereFree(const Eigen::Vector3d& p, double r) const override { return capsuleFree(p, p, r); }
  bool capsuleFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const override {
    const double res = tree_->getResolution();
    const double half_diag = 0.5 * std::sqrt(3.0) * res;
    const Eigen::Vector3d lo = a.cwiseMin(b).array() - r;
    const Eigen::Vector3d hi = a.cwiseMax(b).array() + r;
    octomap::OcTreeKey klo, khi;
    if (!tree_->coordToKeyChecked(lo.x(), lo.y(), lo.z(), klo) ||
        !tree_->coordToKeyChecked(hi.x(), hi.y(), hi.z(), khi)) {
      return !unknown_occupied_;  // outside the key range: unknown
    }
    for (unsigned x = klo[0]; x <= khi[0]; ++x) {
      for (unsigned y = klo[1]; y <= khi[1]; ++y) {
        for (unsigned z = klo[2]; z <= khi[2]; ++z) {
          const octomap::OcTreeKey k(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                     static_cast<octomap::key_type>(z));
          const octomap::point3d c = tree_->keyToCoord(k);
          // Conservative: a voxel counts if its bounding sphere touches the capsule.
          if (segmentDistance(Eigen::Vector3d(c.x(), c.y(), c.z()), a, b) > r + half_diag) continue;
          const octomap::OcTreeNode* n = tree_->search(k);
          if (n == nullptr ? unknown_occupied_ : tree_->isNodeOccupied(n)) return false;
        }
      }
    }
    return true;
  }
  const char* name() const override { return "octree"; }

 private:
  std::shared_ptr<const octomap::OcTree> tree_;
  bool unknown_occupied_;
};

/// No OctoMap: free means no scan point inside. Knows nothing of unseen space.
class CloudFreeSpace final : public FreeSpace {
 public:
  explicit CloudFreeSpace(const SurfaceAnalysis& s) : s_(s) {}
  bool sphereFree(const Eigen::Vector3d& p, double r) const override { return s_.radius(p, r).empty(); }
  bool capsuleFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const override {
    return !s_.anyNearSegment(a, b, r);
  }
  const char* name() const override { return "cloud"; }

 private:
  const SurfaceAnalysis& s_;
};

#ifdef AERONDT_TARGETS_HAVE_COLLISION_CHECKER
class CheckerFreeSpace final : public FreeSpace {
 public:
  CheckerFreeSpace(std::shared_ptr<const octomap::OcTree> tree, bool unknown_occupied)
      : checker_(std::move(tree), CollisionOptions{unknown_occupied, 0.5}) {}
  bool sphereFree(const Eigen::Vector3d& p, double r) const override { return checker_.sphereFree(p, r); }
  bool capsuleFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const override {
    return checker_.capsuleFree(a, b, r);
  }
  const char* name() const override { return "fcl"; }

 private:
  CollisionChecker checker_;
};
#endif

}  // namespace

Result<std::unique_ptr<FreeSpace>> FreeSpace::make(const WorldMap& map, const std::string& backend,
                                                   bool unknown_is_occupied,
                                                   const SurfaceAnalysis& surface) {
  // The parameter's choices are validated when the component is made.
  AERONDT_THROW_UNLESS(
      backend == "auto" || backend == "fcl" || backend == "octree" || backend == "cloud",
      "unknown collision_backend", backend);
  std::unique_ptr<FreeSpace> out;
  if (backend == "cloud" || (backend == "auto" && !map.octree)) {
    out = std::make_unique<CloudFreeSpace>(surface);
    return out;
  }
  if (!map.octree) {
    return Status::invalidInput("collision_backend \"" + backend +
                                "\" needs an OctoMap; the map from " + map.source + " has none");
  }
  if (backend == "octree") {
    out = std::make_unique<OctreeFreeSpace>(map.octree, unknown_is_occupied);
    return out;
  }
#ifdef AERONDT_TARGETS_HAVE_COLLISION_CHECKER
  out = std::make_unique<CheckerFreeSpace>(map.octree, unknown_is_occupied);  // fcl or auto
#else
  if (backend == "fcl") {
    return Status::unavailable(
        "collision_backend \"fcl\": built without aerondt::CollisionChecker");
  }
  out = std::make_unique<OctreeFreeSpace>(map.octree, unknown_is_occupied);  // auto
#endif
  return out;
}

}  // namespace aerondt::target_extractor
