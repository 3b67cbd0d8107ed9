// The fast insertion must build the map octomap's own insertPointCloud builds.
// Acceptance (issue 6): occupied voxels IoU >= 0.995, free voxels >= 99 %.
// The exact mode replays octomap's ray arithmetic and update order, so we
// also check every voxel's log-odds is equal (bitwise: same float ops).
#include "cloud_io.hpp"
#include "fast_insertion.hpp"
#include "map_compare.hpp"
#include "synthetic_scan.hpp"

#include "real_data.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <string>

namespace aerondt::octomap_ingest {
namespace {

constexpr double kMinOccupiedIou = 0.995;  // issue 6
constexpr double kMinFreeIou = 0.99;       // issue 6

struct ValueDiff {
  std::size_t voxels = 0, missing = 0, different = 0;
};

/// Every voxel of `a` (pruned leaves expanded) looked up in `b`.
ValueDiff compareValues(const octomap::OcTree& a, const octomap::OcTree& b) {
  ValueDiff d;
  for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getIndexKey();
    const unsigned side = 1u << (a.getTreeDepth() - it.getDepth());
    for (unsigned x = 0; x < side; ++x)
      for (unsigned y = 0; y < side; ++y)
        for (unsigned z = 0; z < side; ++z) {
          ++d.voxels;
          const auto* n = b.search(octomap::OcTreeKey(k[0] + x, k[1] + y, k[2] + z));
          if (n == nullptr) {
            ++d.missing;
          } else if (n->getLogOdds() != it->getLogOdds()) {
            ++d.different;
          }
        }
  }
  return d;
}

void expectSameMap(const octomap::OcTree& stock, const octomap::OcTree& fast, bool exact) {
  const MapAgreement m = compareMaps(stock, fast);
  EXPECT_GT(m.occupied_a, 0u);
  EXPECT_GT(m.free_a, 0u);
  EXPECT_GE(m.occupied_iou, kMinOccupiedIou) << m.occupied_a << " stock vs " << m.occupied_b
                                             << " fast occupied, " << m.occupied_both << " common";
  EXPECT_GE(m.free_iou, kMinFreeIou)
      << m.free_a << " stock vs " << m.free_b << " fast free, " << m.free_both << " common";
  if (exact) {
    const ValueDiff d = compareValues(stock, fast);
    EXPECT_EQ(d.missing, 0u) << "of " << d.voxels;
    EXPECT_EQ(d.different, 0u) << "of " << d.voxels;
    EXPECT_EQ(m.occupied_a, m.occupied_b);
    EXPECT_EQ(m.free_a, m.free_b);
  }
}

TEST(FastInsertion, SyntheticMultiOriginSceneMatchesStock) {
  const PointCloud c = test::syntheticRoomScan(12000, 6, 7);
  octomap::OcTree stock(0.1), fast(0.1);
  insertCloudStock(stock, c, -1.0, false, false);
  const InsertionStats s = insertCloud(fast, c, {});
  EXPECT_TRUE(s.completed);
  EXPECT_EQ(s.scans, 6u);
  EXPECT_EQ(s.rays, c.size());
  expectSameMap(stock, fast, true);
}

TEST(FastInsertion, MaxRangeMatchesStock) {
  // one origin; rays longer than 3 m clear space up to 3 m and mark nothing
  PointCloud c = test::syntheticRoomScan(20000, 1, 3);
  octomap::OcTree stock(0.1), fast(0.1);
  insertCloudStock(stock, c, 3.0, false, false);
  InsertionOptions o;
  o.max_range_m = 3.0;
  (void)insertCloud(fast, c, o);
  expectSameMap(stock, fast, true);
  // and the range limit is honoured: no occupied voxel beyond 3 m + one voxel diagonal
  const Eigen::Vector3f org = c.origins[0];
  for (auto it = fast.begin_leafs(), end = fast.end_leafs(); it != end; ++it) {
    if (!fast.isNodeOccupied(*it)) continue;
    const auto p = it.getCoordinate();
    EXPECT_LE((Eigen::Vector3f(p.x(), p.y(), p.z()) - org).norm(), 3.0 + 0.1 * std::sqrt(3.0));
  }
}

TEST(FastInsertion, DiscreteModeMatchesStockDiscrete) {
  const PointCloud c = test::syntheticRoomScan(10000, 3, 11);
  octomap::OcTree stock(0.1), fast(0.1);
  insertCloudStock(stock, c, -1.0, true, true);
  InsertionOptions o;
  o.mode = RayMode::Discrete;
  (void)insertCloud(fast, c, o);
  expectSameMap(stock, fast, true);
}

TEST(FastInsertion, InsertingIntoAnExistingPrunedTreeMatchesStock) {
  // The second cloud goes through the per-scan path into a tree octomap
  // itself built and pruned: pruned leaves must be expanded like octomap does.
  const PointCloud first = test::syntheticRoomScan(6000, 2, 21);
  const PointCloud second = test::syntheticRoomScan(6000, 3, 22);
  octomap::OcTree stock(0.1), fast(0.1);
  insertCloudStock(stock, first, -1.0, false, false);
  insertCloudStock(fast, first, -1.0, false, false);
  fast.prune();
  insertCloudStock(stock, second, -1.0, false, false);
  (void)insertCloud(fast, second, {});
  expectSameMap(stock, fast, true);
}

TEST(FastInsertion, ThreadCountDoesNotChangeTheMap) {
  const PointCloud c = test::syntheticRoomScan(20000, 2, 5);
  octomap::OcTree one(0.1), two(0.1);
  InsertionOptions o;
  o.threads = 1;
  (void)insertCloud(one, c, o);
  o.threads = 2;
  (void)insertCloud(two, c, o);
  const ValueDiff d = compareValues(one, two);
  EXPECT_EQ(d.missing + d.different, 0u);
  EXPECT_EQ(one.size(), two.size());
}

TEST(FastInsertion, RealRoomScanSubsampleMatchesStock) {
  const std::string path = aerondt::test::realDataPath("room_scan1.pcd");
  AERONDT_NEED_REAL_DATA(path);
  CloudReadResult r = readCloud(path, Eigen::Vector3f::Zero(), OriginMode::Auto);
  ASSERT_TRUE(r.ok) << r.reason;
  PointCloud sub;
  sub.origins = r.cloud.origins;
  for (std::size_t i = 0; i < r.cloud.size(); i += 4) {  // every 4th point keeps the test fast
    if (r.cloud.points[i].allFinite()) sub.points.push_back(r.cloud.points[i]);
  }
  ASSERT_GT(sub.size(), 20000u);
  octomap::OcTree stock(0.1), fast(0.1);
  insertCloudStock(stock, sub, -1.0, false, false);
  (void)insertCloud(fast, sub, {});
  expectSameMap(stock, fast, true);
}

TEST(FastInsertion, ExpiredDeadlineStopsAndSaysSo) {
  const PointCloud c = test::syntheticRoomScan(20000, 4, 9);
  octomap::OcTree t(0.1);
  const InsertionStats s = insertCloud(t, c, {}, Deadline::in(-1.0));
  EXPECT_FALSE(s.completed);
}

TEST(FastInsertion, ReportsMonotoneProgressUpToOne) {
  const PointCloud c = test::syntheticRoomScan(20000, 3, 9);
  octomap::OcTree t(0.1);
  std::vector<double> f;
  (void)insertCloud(t, c, {}, {}, [&](double x, const std::string&) { f.push_back(x); });
  ASSERT_FALSE(f.empty());
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_GE(f[i], f[i - 1]);
  EXPECT_DOUBLE_EQ(f.back(), 1.0);
}

TEST(FastInsertion, EmptyCloudLeavesTheTreeEmpty) {
  octomap::OcTree t(0.1);
  PointCloud c;
  const InsertionStats s = insertCloud(t, c, {});
  EXPECT_TRUE(s.completed);
  EXPECT_EQ(t.size(), 0u);
}

}  // namespace
}  // namespace aerondt::octomap_ingest
