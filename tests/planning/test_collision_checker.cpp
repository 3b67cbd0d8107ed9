// CollisionChecker against brute force over every voxel of small maps:
// sphere, capsule and clearance agree with exact point-box distances, and
// unknown space is blocked by default (FCL alone would call it free).
#include "aerondt/map/collision_checker.hpp"

#include "test_maps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace aerondt {
namespace {

struct Box {
  Eigen::Vector3d lo, hi;
};

/// Every occupied and unknown voxel of the map's metric box, as cubes.
struct BruteForce {
  std::vector<Box> occupied;
  std::vector<Box> unknown;
  Eigen::Vector3d lo, hi;  // metric bounds of the tree

  BruteForce(const octomap::OcTree& t, const Eigen::AlignedBox3d& b, double res) {
    lo = b.min();
    hi = b.max();
    for (double x = lo.x() + res / 2; x < hi.x(); x += res)
      for (double y = lo.y() + res / 2; y < hi.y(); y += res)
        for (double z = lo.z() + res / 2; z < hi.z(); z += res) {
          const auto* n = t.search(x, y, z);
          const Eigen::Vector3d c(x, y, z);
          Box bx{c.array() - res / 2, c.array() + res / 2};
          if (n == nullptr) {
            unknown.push_back(bx);
          } else if (t.isNodeOccupied(n)) {
            occupied.push_back(bx);
          }
        }
  }
  static double dist(const Eigen::Vector3d& p, const Box& b) {
    return (p.cwiseMax(b.lo).cwiseMin(b.hi) - p).norm();
  }
  /// Distance to the nearest blocked voxel; outside the box is unknown.
  [[nodiscard]] double clearance(const Eigen::Vector3d& p, bool unknown_blocked) const {
    double d = 1e9;
    for (const auto& b : occupied) d = std::min(d, dist(p, b));
    if (unknown_blocked) {
      for (const auto& b : unknown) d = std::min(d, dist(p, b));
      for (int a = 0; a < 3; ++a) d = std::min({d, std::max(0.0, p[a] - lo[a]),
                                                std::max(0.0, hi[a] - p[a])});
    }
    return d;
  }
};

const Eigen::AlignedBox3d kRoom(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(6.0, 4.0, 2.5));

TEST(CollisionChecker, SphereAndClearanceMatchBruteForce) {
  auto tree = test::gapMap(false);
  const BruteForce bf(*tree, kRoom, 0.1);
  ASSERT_FALSE(bf.unknown.empty());
  for (int mode = 0; mode < 4; ++mode) {
    const bool unknown_blocked = (mode & 1) == 0;
    CollisionOptions o;
    o.unknown_is_occupied = unknown_blocked;
    o.fcl_exact = (mode & 2) != 0;  // both exact back ends
    const CollisionChecker cc(tree, o);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(-0.2, 6.2), uy(-0.2, 4.2), uz(-0.2, 2.7);
    int decided_near_surface = 0;
    for (int i = 0; i < 400; ++i) {
      const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
      const double truth = bf.clearance(p, unknown_blocked);
      // FCL's GJK distance is accurate to well under a millimetre.
      EXPECT_NEAR(cc.clearance(p, 1.0), std::min(truth, 1.0), 1e-3) << p.transpose();
      for (double r : {0.05, 0.25, 0.4}) {
        // Skip the measure-zero tie within 1 mm.
        if (std::abs(truth - r) < 1e-3) continue;
        EXPECT_EQ(cc.sphereFree(p, r), truth > r) << p.transpose() << " r=" << r;
        if (std::abs(truth - r) < 0.1) ++decided_near_surface;
      }
    }
    EXPECT_GT(decided_near_surface, 20);  // the exact (FCL) path was exercised
  }
}

TEST(CollisionChecker, UnknownGapIsBlockedByDefaultOnly) {
  auto tree = test::gapMap(false);
  const Eigen::Vector3d in_gap(3.0, 2.0, 1.2);
  const Eigen::Vector3d a(2.0, 2.0, 1.2), b(4.0, 2.0, 1.2);
  const CollisionChecker strict(tree);
  EXPECT_FALSE(strict.sphereFree(in_gap, 0.25));
  EXPECT_FALSE(strict.capsuleFree(a, b, 0.25));
  EXPECT_DOUBLE_EQ(strict.clearance(in_gap, 1.0), 0.0);
  CollisionOptions o;
  o.unknown_is_occupied = false;
  const CollisionChecker lax(tree, o);
  // The gap is 1.2 m wide and tall: 0.6 m to its edges from the centre.
  EXPECT_TRUE(lax.sphereFree(in_gap, 0.25));
  EXPECT_TRUE(lax.capsuleFree(a, b, 0.25));
  EXPECT_NEAR(lax.clearance(in_gap, 1.0), 0.6, 1e-3);
}

class CapsuleVsSpheres : public ::testing::TestWithParam<bool> {};

TEST_P(CapsuleVsSpheres, CapsuleMatchesDenseSpheres) {
  auto tree = test::mazeMap();
  CollisionOptions opt;
  opt.fcl_exact = GetParam();
  const CollisionChecker cc(tree, opt);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.2, 5.8), uy(0.2, 3.8), uz(0.3, 2.2);
  int blocked = 0;
  int free = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d a(ux(rng), uy(rng), uz(rng));
    Eigen::Vector3d b(ux(rng), uy(rng), uz(rng));
    b = a + (b - a) * 0.4;  // short and long segments both
    const double r = 0.25;
    const bool capsule = cc.capsuleFree(a, b, r);
    // Dense spheres 2 mm apart: a capsule free at r has every sphere free at
    // r; a blocked capsule has some sphere blocked at r + 2 mm (the spacing).
    bool all_free_r = true;
    bool all_free_r_plus = true;
    const int n = static_cast<int>((b - a).norm() / 0.002) + 1;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d q = a + (b - a) * (double(k) / n);
      all_free_r = all_free_r && cc.sphereFree(q, r);
      all_free_r_plus = all_free_r_plus && cc.sphereFree(q, r + 0.002);
    }
    if (capsule) {
      EXPECT_TRUE(all_free_r) << a.transpose() << " -> " << b.transpose();
      ++free;
    } else {
      EXPECT_FALSE(all_free_r_plus) << a.transpose() << " -> " << b.transpose();
      ++blocked;
    }
  }
  EXPECT_GT(blocked, 30);
  EXPECT_GT(free, 30);
}

INSTANTIATE_TEST_SUITE_P(CollisionChecker, CapsuleVsSpheres, ::testing::Values(false, true));

TEST(CollisionChecker, BadInputIsBlockedNotACrash) {
  const CollisionChecker cc(test::mazeMap());
  const double nan = std::nan("");
  EXPECT_FALSE(cc.sphereFree(Eigen::Vector3d(nan, 1, 1), 0.2));
  EXPECT_FALSE(cc.capsuleFree(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, nan, 1), 0.2));
  EXPECT_EQ(cc.clearance(Eigen::Vector3d(1, 1, nan), 1.0), 0.0);
  EXPECT_FALSE(cc.sphereFree(Eigen::Vector3d(100, 1, 1), 0.2));  // outside: unknown
  EXPECT_THROW(CollisionChecker(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace aerondt
