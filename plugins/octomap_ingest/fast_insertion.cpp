#include "fast_insertion.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <thread>
#include <unordered_map>

namespace aerondt::octomap_ingest {
namespace {

using octomap::OcTree;
using octomap::OcTreeKey;
using octomap::OcTreeNode;
using octomap::point3d;

// Voxels are marked in 16x16x16 blocks (one depth-12 subtree of the octree);
// inside a block the bit index is the Morton code of the local coordinates,
// x in the lowest bit like octomap's child index, so iterating the bits in
// order visits the voxels in the octree's own order.
constexpr unsigned kBlockShift = 4;
constexpr unsigned kBlockMask = (1u << kBlockShift) - 1;
using Bits = std::array<std::uint64_t, 64>;

struct MortonTables {
  std::array<std::uint16_t, 16> spread{};       // 4 bits -> every third bit
  std::array<std::uint16_t, 4096> decode{};     // local Morton -> x | y<<4 | z<<8
  MortonTables() {
    for (unsigned v = 0; v < 16; ++v) {
      unsigned s = 0;
      for (unsigned b = 0; b < 4; ++b) s |= ((v >> b) & 1u) << (3 * b);
      spread[v] = static_cast<std::uint16_t>(s);
    }
    for (unsigned x = 0; x < 16; ++x)
      for (unsigned y = 0; y < 16; ++y)
        for (unsigned z = 0; z < 16; ++z) {
          const unsigned m = spread[x] | (spread[y] << 1) | (spread[z] << 2);
          decode[m] = static_cast<std::uint16_t>(x | (y << 4) | (z << 8));
        }
  }
};
const MortonTables& morton() {
  static const MortonTables t;
  return t;
}

std::uint64_t blockKey(const OcTreeKey& k) {
  return std::uint64_t(k[0] >> kBlockShift) | (std::uint64_t(k[1] >> kBlockShift) << 12) |
         (std::uint64_t(k[2] >> kBlockShift) << 24);
}

std::uint64_t spread12(std::uint64_t v) {
  std::uint64_t r = 0;
  for (unsigned b = 0; b < 12; ++b) r |= ((v >> b) & 1u) << (3 * b);
  return r;
}
std::uint64_t blockMorton(std::uint64_t bkey) {
  return spread12(bkey & 0xfff) | (spread12((bkey >> 12) & 0xfff) << 1) |
         (spread12((bkey >> 24) & 0xfff) << 2);
}

/// Sparse set of voxels of one scan, as bit blocks; one per thread.
class BlockMap {
 public:
  explicit BlockMap(bool with_seen) : with_seen_(with_seen), tables_(morton()) {
    index_.reserve(4096);
  }

  void markFree(const OcTreeKey& k) { setBit(block(k).free, k); }
  void markOccupied(const OcTreeKey& k) { setBit(block(k).occ, k); }
  /// Marks `k` seen; true if it was not seen before.
  bool markSeen(const OcTreeKey& k) {
    const std::uint32_t b = blockIndex(k);
    return setBit(seen_[b >> kPageShift]->at(b & kPageMask), k);
  }

  /// ORs `other` into this map.
  void merge(const BlockMap& other) {
    for (std::uint32_t i = 0; i < other.keys_.size(); ++i) {
      const Cell& src = other.cell(i);
      Cell& dst = cell(blockOf(other.keys_[i]));
      for (unsigned w = 0; w < 64; ++w) {
        dst.free[w] |= src.free[w];
        dst.occ[w] |= src.occ[w];
      }
    }
  }

  /// Calls f(corner_key, depth, occupied) for every marked voxel, merging an
  /// aligned cube (octree node) whose voxels all get the same update into one
  /// call at its depth, in Morton (octree) order. Occupied wins over free
  /// (octomap's computeUpdate makes the sets disjoint that way).
  template <class F>
  void forEachCube(F&& f) const {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
    order.reserve(keys_.size());
    for (std::uint32_t i = 0; i < keys_.size(); ++i) order.emplace_back(blockMorton(keys_[i]), i);
    std::sort(order.begin(), order.end());
    for (const auto& [m, i] : order) {
      const std::uint64_t bk = keys_[i];
      const unsigned base[3] = {static_cast<unsigned>(bk & 0xfff) << kBlockShift,
                                static_cast<unsigned>((bk >> 12) & 0xfff) << kBlockShift,
                                static_cast<unsigned>((bk >> 24) & 0xfff) << kBlockShift};
      emit(cell(i), base, 0, 4096, 12, f);
    }
  }

  /// Calls f(block_key, free_bits, occupied_bits) for every block.
  template <class F>
  void forEachBlock(F&& f) const {
    for (std::uint32_t i = 0; i < keys_.size(); ++i) f(keys_[i], cell(i).free, cell(i).occ);
  }

  [[nodiscard]] std::size_t blocks() const { return keys_.size(); }

 private:
  struct Cell {
    Bits free, occ;
  };
  static constexpr unsigned kPageShift = 6;
  static constexpr unsigned kPageMask = (1u << kPageShift) - 1;
  using CellPage = std::array<Cell, 1u << kPageShift>;
  using SeenPage = std::array<Bits, 1u << kPageShift>;

  template <class F>
  void emit(const Cell& c, const unsigned base[3], unsigned m0, unsigned len, unsigned depth,
            F& f) const {
    auto corner = [&](unsigned m) {
      const unsigned local = tables_.decode[m];
      return OcTreeKey(static_cast<octomap::key_type>(base[0] | (local & 15u)),
                       static_cast<octomap::key_type>(base[1] | ((local >> 4) & 15u)),
                       static_cast<octomap::key_type>(base[2] | (local >> 8)));
    };
    if (len >= 64) {
      const unsigned w0 = m0 >> 6, n = len >> 6;
      bool any = false, all_occ = true, all_free = true;
      for (unsigned w = w0; w < w0 + n; ++w) {
        any = any || (c.free[w] | c.occ[w]) != 0;
        all_occ = all_occ && c.occ[w] == ~std::uint64_t(0);
        all_free = all_free && c.free[w] == ~std::uint64_t(0) && c.occ[w] == 0;
      }
      if (!any) return;
      if (all_occ || all_free) {
        f(corner(m0), depth, all_occ);
        return;
      }
      for (unsigned k = 0; k < 8; ++k) emit(c, base, m0 + k * (len >> 3), len >> 3, depth + 1, f);
      return;
    }
    // len == 8: one byte of a word, a 2x2x2 cube at depth 15
    const unsigned w = m0 >> 6, sh = m0 & 63;
    const unsigned fb = static_cast<unsigned>((c.free[w] >> sh) & 0xffu);
    const unsigned ob = static_cast<unsigned>((c.occ[w] >> sh) & 0xffu);
    if ((fb | ob) == 0) return;
    if (ob == 0xffu || (fb == 0xffu && ob == 0)) {
      f(corner(m0), depth, ob == 0xffu);
      return;
    }
    for (unsigned b = 0; b < 8; ++b) {
      if (((fb | ob) >> b) & 1u) f(corner(m0 + b), depth + 1, ((ob >> b) & 1u) != 0);
    }
  }

  Cell& cell(std::uint32_t i) { return cells_[i >> kPageShift]->at(i & kPageMask); }
  const Cell& cell(std::uint32_t i) const { return cells_[i >> kPageShift]->at(i & kPageMask); }
  Cell& block(const OcTreeKey& k) { return cell(blockIndex(k)); }
  std::uint32_t blockIndex(const OcTreeKey& k) {
    const std::uint64_t bk = blockKey(k);
    if (bk == last_key_) return last_index_;
    last_key_ = bk;
    last_index_ = blockOf(bk);
    return last_index_;
  }
  std::uint32_t blockOf(std::uint64_t bk) {
    auto [it, inserted] = index_.try_emplace(bk, static_cast<std::uint32_t>(keys_.size()));
    if (inserted) {
      const auto i = static_cast<std::uint32_t>(keys_.size());
      keys_.push_back(bk);
      if ((i & kPageMask) == 0) {
        cells_.push_back(std::make_unique<CellPage>());  // value-initialized: zero bits
        if (with_seen_) seen_.push_back(std::make_unique<SeenPage>());
      }
    }
    return it->second;
  }
  bool setBit(Bits& b, const OcTreeKey& k) {
    const unsigned m = tables_.spread[k[0] & kBlockMask] |
                       (tables_.spread[k[1] & kBlockMask] << 1) |
                       (tables_.spread[k[2] & kBlockMask] << 2);
    std::uint64_t& word = b[m >> 6];
    const std::uint64_t mask = std::uint64_t(1) << (m & 63);
    const bool was = (word & mask) != 0;
    word |= mask;
    return !was;
  }

  bool with_seen_;
  const MortonTables& tables_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::unique_ptr<CellPage>> cells_;
  std::vector<std::unique_ptr<SeenPage>> seen_;
  std::uint64_t last_key_ = ~std::uint64_t(0);
  std::uint32_t last_index_ = 0;
};

/// Log-odds of every voxel touched by a series of scans into an empty tree,
/// updated scan after scan exactly as octomap's updateNode would (add, clamp,
/// early abort when clamped), so the tree is written once at the end with
/// equal-valued aligned cubes as single leaves.
class ValueGrid {
 public:
  ValueGrid(float hit, float miss, float cmin, float cmax)
      : hit_(hit), miss_(miss), cmin_(cmin), cmax_(cmax), tables_(morton()) {}

  void apply(const BlockMap& scan) {
    scan.forEachBlock([&](std::uint64_t bk, const Bits& fr, const Bits& oc) {
      Block& b = block(bk);
      for (unsigned w = 0; w < 64; ++w) {
        std::uint64_t bits = fr[w] | oc[w];
        if (bits == 0) continue;
        const std::uint64_t fresh = bits & ~b.touched[w];
        b.touched[w] |= bits;
        while (bits != 0) {
          const unsigned bit = static_cast<unsigned>(__builtin_ctzll(bits));
          const std::uint64_t mask = std::uint64_t(1) << bit;
          bits &= bits - 1;
          float& x = b.v[w * 64 + bit];
          if (fresh & mask) x = 0.0f;  // a new node starts at log-odds 0
          const float lo = (oc[w] & mask) ? hit_ : miss_;
          if ((lo >= 0 && x >= cmax_) || (lo <= 0 && x <= cmin_)) continue;
          x += lo;
          if (x < cmin_) {
            x = cmin_;
          } else if (x > cmax_) {
            x = cmax_;
          }
        }
      }
    });
  }

  /// f(corner_key, depth, log_odds) per uniform aligned cube, in Morton order.
  template <class F>
  void forEachCube(F&& f) const {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
    order.reserve(keys_.size());
    for (std::uint32_t i = 0; i < keys_.size(); ++i) order.emplace_back(blockMorton(keys_[i]), i);
    std::sort(order.begin(), order.end());
    for (const auto& [m, i] : order) {
      const std::uint64_t bk = keys_[i];
      const unsigned base[3] = {static_cast<unsigned>(bk & 0xfff) << kBlockShift,
                                static_cast<unsigned>((bk >> 12) & 0xfff) << kBlockShift,
                                static_cast<unsigned>((bk >> 24) & 0xfff) << kBlockShift};
      emit(*blocks_[i], base, 0, 4096, 12, f);
    }
  }

 private:
  struct Block {
    std::array<float, 4096> v;
    Bits touched;
  };

  template <class F>
  void emit(const Block& b, const unsigned base[3], unsigned m0, unsigned len, unsigned depth,
            F& f) const {
    bool any = false, all = true;
    if (len >= 64) {
      for (unsigned w = m0 >> 6; w < (m0 + len) >> 6; ++w) {
        any = any || b.touched[w] != 0;
        all = all && b.touched[w] == ~std::uint64_t(0);
      }
    } else {
      const std::uint64_t mask = (len == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << len) - 1))
                                 << (m0 & 63);
      const std::uint64_t t = b.touched[m0 >> 6] & mask;
      any = t != 0;
      all = t == mask;
    }
    if (!any) return;
    if (all) {
      const float v0 = b.v[m0];
      bool same = true;
      for (unsigned m = m0 + 1; m < m0 + len && same; ++m) same = b.v[m] == v0;
      if (same) {
        const unsigned local = tables_.decode[m0];
        f(OcTreeKey(static_cast<octomap::key_type>(base[0] | (local & 15u)),
                    static_cast<octomap::key_type>(base[1] | ((local >> 4) & 15u)),
                    static_cast<octomap::key_type>(base[2] | (local >> 8))),
          depth, v0);
        return;
      }
    }
    for (unsigned k = 0; k < 8; ++k) emit(b, base, m0 + k * (len >> 3), len >> 3, depth + 1, f);
  }

  Block& block(std::uint64_t bk) {
    auto [it, inserted] = index_.try_emplace(bk, static_cast<std::uint32_t>(keys_.size()));
    if (inserted) {
      keys_.push_back(bk);
      blocks_.push_back(std::make_unique<Block>());
      blocks_.back()->touched.fill(0);
    }
    return *blocks_[it->second];
  }

  float hit_, miss_, cmin_, cmax_;
  const MortonTables& tables_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::unique_ptr<Block>> blocks_;
};

/// octomap's OcTreeBaseImpl::computeRayKeys (Amanatides & Woo DDA), verbatim
/// in its arithmetic so the keys are the same, calling `visit` per free key
/// instead of filling a KeyRay.
template <class Visit>
bool forEachRayKey(const OcTree& t, const point3d& origin, const point3d& end, Visit&& visit) {
  OcTreeKey key_origin, key_end;
  if (!t.coordToKeyChecked(origin, key_origin) || !t.coordToKeyChecked(end, key_end)) {
    return false;
  }
  if (key_origin == key_end) return true;
  visit(key_origin);

  point3d direction = (end - origin);
  const float length = static_cast<float>(direction.norm());
  direction /= length;

  int step[3];
  double t_max[3];
  double t_delta[3];
  OcTreeKey current_key = key_origin;
  const double resolution = t.getResolution();
  for (unsigned i = 0; i < 3; ++i) {
    if (direction(i) > 0.0) {
      step[i] = 1;
    } else if (direction(i) < 0.0) {
      step[i] = -1;
    } else {
      step[i] = 0;
    }
    if (step[i] != 0) {
      double voxel_border = t.keyToCoord(current_key[i]);
      voxel_border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (voxel_border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  while (true) {
    unsigned dim;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    current_key[dim] = static_cast<octomap::key_type>(current_key[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    if (current_key == key_end) break;
    const double dist_from_origin = std::min(std::min(t_max[0], t_max[1]), t_max[2]);
    if (dist_from_origin > length) break;
    visit(current_key);
  }
  return true;
}

/// Reaches the octree's protected root and node count (a derived class may
/// name them; the tree itself stays a plain octomap::OcTree).
struct TreeAccess : OcTree {
  static OcTreeNode*& rootOf(OcTree& t) { return t.*(&TreeAccess::root); }
  static std::size_t& sizeOf(OcTree& t) { return t.*(&TreeAccess::tree_size); }
};

/// Applies updates to aligned cubes (octree nodes at a depth; depth 16 is a
/// voxel) given in Morton order, keeping the path of the previous one so each
/// update only walks the levels where it differs. A cube update has the
/// effect of OccupancyOcTreeBase::updateNode(key, log_odds, lazy_eval=true)
/// on every voxel in it; a new cube is one leaf, as octomap would have pruned.
class MortonUpdater {
 public:
  explicit MortonUpdater(OcTree& t)
      : t_(t), depth_(t.getTreeDepth()), cmin_(t.getClampingThresMinLog()),
        cmax_(t.getClampingThresMaxLog()) {}

  void update(const OcTreeKey& key, unsigned target_depth, float log_odds) {
    if (t_.getRoot() == nullptr) {  // created on the first update, as octomap does
      TreeAccess::rootOf(t_) = new OcTreeNode();
      ++TreeAccess::sizeOf(t_);
      root_fresh_ = true;
      valid_ = 0;
    }
    unsigned d = 0;
    if (valid_ > 0) {
      const unsigned diff = static_cast<unsigned>((key[0] ^ prev_[0]) | (key[1] ^ prev_[1]) |
                                                  (key[2] ^ prev_[2]));
      const unsigned shared =
          diff == 0 ? depth_ : depth_ - 1 - static_cast<unsigned>(31 - __builtin_clz(diff));
      d = std::min(shared, valid_);
    }
    stack_[0] = t_.getRoot();
    OcTreeNode* node = stack_[d];
    bool fresh = d == 0 && root_fresh_;  // `node` was created by this pass and has no children
    root_fresh_ = false;
    for (; d < target_depth; ++d) {
      const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(depth_ - 1 - d));
      bool child_fresh = false;
      if (!t_.nodeChildExists(node, pos)) {
        if (!t_.nodeHasChildren(node) && !fresh) {
          // a pruned leaf: octomap's updateNode aborts early when it is
          // already clamped in the update's direction, else expands it
          if (clamped(node, log_odds)) {
            valid_ = d;
            prev_ = key;
            return;
          }
          t_.expandNode(node);
        } else {
          t_.createNodeChild(node, pos);
          child_fresh = true;
        }
      }
      node = t_.getNodeChild(node, pos);
      fresh = child_fresh;
      stack_[d + 1] = node;
    }
    valid_ = target_depth;
    prev_ = key;
    if (fresh || !t_.nodeHasChildren(node)) {
      leaf(node, log_odds);
    } else {
      subtree(node, log_odds);
    }
  }

 private:
  [[nodiscard]] bool clamped(const OcTreeNode* n, float log_odds) const {
    return (log_odds >= 0 && n->getLogOdds() >= cmax_) ||
           (log_odds <= 0 && n->getLogOdds() <= cmin_);
  }
  void leaf(OcTreeNode* n, float log_odds) const {
    if (!clamped(n, log_odds)) t_.updateNodeLogOdds(n, log_odds);
  }
  /// Every voxel below an existing inner node: existing leaves updated,
  /// missing children created as one leaf each.
  void subtree(OcTreeNode* n, float log_odds) {
    for (unsigned i = 0; i < 8; ++i) {
      if (!t_.nodeChildExists(n, i)) {
        t_.updateNodeLogOdds(t_.createNodeChild(n, i), log_odds);
        continue;
      }
      OcTreeNode* c = t_.getNodeChild(n, i);
      if (t_.nodeHasChildren(c)) {
        subtree(c, log_odds);
      } else {
        leaf(c, log_odds);
      }
    }
  }

  OcTree& t_;
  unsigned depth_;
  float cmin_, cmax_;
  bool root_fresh_ = false;
  std::array<OcTreeNode*, 17> stack_{};
  unsigned valid_ = 0;
  OcTreeKey prev_;
};

struct ScanJob {
  const OcTree* tree;
  const PointCloud* cloud;
  const std::vector<std::uint32_t>* indices;
  point3d origin;
  double max_range_m;
  RayMode mode;
};

struct WorkerCounts {
  std::size_t rays = 0;
  std::size_t out_of_bounds = 0;
};

/// octomap's computeUpdate for one point (or discretized point) `p`.
void castPoint(const ScanJob& job, const point3d& p, BlockMap& map, WorkerCounts& counts) {
  const OcTree& t = *job.tree;
  auto mark_free = [&map](const OcTreeKey& k) { map.markFree(k); };
  ++counts.rays;
  if (job.max_range_m < 0.0 || (p - job.origin).norm() <= job.max_range_m) {
    forEachRayKey(t, job.origin, p, mark_free);
    OcTreeKey key;
    if (t.coordToKeyChecked(p, key)) {
      map.markOccupied(key);
    } else {
      ++counts.out_of_bounds;
    }
  } else {
    const point3d direction = (p - job.origin).normalized();
    const point3d new_end = job.origin + direction * static_cast<float>(job.max_range_m);
    forEachRayKey(t, job.origin, new_end, mark_free);
  }
}

void castRange(const ScanJob& job, std::size_t begin, std::size_t end, BlockMap& map,
               WorkerCounts& counts) {
  const auto& pts = job.cloud->points;
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector3f& q = pts[(*job.indices)[i]];
    const point3d p(q.x(), q.y(), q.z());
    if (job.mode == RayMode::Exact) {
      castPoint(job, p, map, counts);
      continue;
    }
    // computeDiscreteUpdate: one ray per distinct endpoint voxel, to its center
    OcTreeKey k;
    if (!job.tree->coordToKeyChecked(p, k)) {
      ++counts.out_of_bounds;
      continue;
    }
    if (map.markSeen(k)) castPoint(job, job.tree->keyToCoord(k), map, counts);
  }
}

}  // namespace

std::vector<std::vector<std::uint32_t>> originGroups(const PointCloud& cloud) {
  const std::size_t n_origins = std::max<std::size_t>(1, cloud.origins.size());
  std::vector<std::vector<std::uint32_t>> groups(cloud.origin_index.empty() ? 1 : n_origins);
  if (cloud.origin_index.empty()) {
    groups[0].resize(cloud.points.size());
    for (std::uint32_t i = 0; i < groups[0].size(); ++i) groups[0][i] = i;
    return groups;
  }
  for (std::uint32_t i = 0; i < cloud.origin_index.size(); ++i) {
    const std::uint32_t o = std::min<std::uint32_t>(cloud.origin_index[i],
                                                    static_cast<std::uint32_t>(n_origins - 1));
    groups[o].push_back(i);
  }
  return groups;
}

InsertionStats insertCloud(octomap::OcTree& tree, const PointCloud& cloud,
                           const InsertionOptions& options, const Deadline& deadline,
                           const ProgressFn& progress) {
  InsertionStats stats;
  const auto groups = originGroups(cloud);
  const std::size_t total = std::max<std::size_t>(1, cloud.points.size());
  std::size_t done_before = 0;
  const float hit = tree.getProbHitLog();
  const float miss = tree.getProbMissLog();
  const unsigned n_threads = std::max(1u, options.threads);
  constexpr std::size_t kChunk = 2048;
  std::size_t non_empty = 0;
  for (const auto& g : groups) non_empty += g.empty() ? 0 : 1;
  // several scans into an empty tree: accumulate log-odds per voxel, write once
  std::unique_ptr<ValueGrid> grid;
  if (tree.getRoot() == nullptr && non_empty > 1) {
    grid = std::make_unique<ValueGrid>(hit, miss, tree.getClampingThresMinLog(),
                                       tree.getClampingThresMaxLog());
  }

  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& idx = groups[g];
    if (idx.empty()) continue;
    const Eigen::Vector3f o = cloud.origins.empty() ? Eigen::Vector3f::Zero()
                                                    : cloud.origins[std::min(g, cloud.origins.size() - 1)];
    const ScanJob job{&tree, &cloud, &idx, point3d(o.x(), o.y(), o.z()), options.max_range_m,
                      options.mode};
    const bool discrete = options.mode == RayMode::Discrete;
    const unsigned workers =
        idx.size() < 2 * kChunk ? 1u : std::min<unsigned>(n_threads, static_cast<unsigned>(idx.size() / kChunk));
    std::vector<BlockMap> maps;
    maps.reserve(workers);
    for (unsigned w = 0; w < workers; ++w) maps.emplace_back(discrete);
    std::vector<WorkerCounts> counts(workers);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> abort{false};
    std::atomic<std::size_t> processed{0};

    auto work = [&](unsigned w) {
      while (!abort.load(std::memory_order_relaxed)) {
        const std::size_t b = next.fetch_add(kChunk, std::memory_order_relaxed);
        if (b >= idx.size()) break;
        const std::size_t e = std::min(idx.size(), b + kChunk);
        castRange(job, b, e, maps[w], counts[w]);
        processed.fetch_add(e - b, std::memory_order_relaxed);
        if (w == 0) {  // only the calling thread touches the deadline and progress
          if (deadline.expired()) abort.store(true);
          if (progress) {
            progress(0.9 * double(done_before + processed.load()) / double(total), "ray casting");
          }
        }
      }
    };
    std::vector<std::thread> pool;
    for (unsigned w = 1; w < workers; ++w) pool.emplace_back(work, w);
    work(0);
    for (auto& th : pool) th.join();
    if (abort.load()) {
      stats.completed = false;
      return stats;
    }
    for (unsigned w = 1; w < workers; ++w) maps[0].merge(maps[w]);
    for (const auto& c : counts) {
      stats.rays += c.rays;
      stats.out_of_bounds += c.out_of_bounds;
    }

    if (grid) {
      grid->apply(maps[0]);
    } else {
      MortonUpdater updater(tree);
      maps[0].forEachCube([&](const OcTreeKey& k, unsigned depth, bool occupied) {
        updater.update(k, depth, occupied ? hit : miss);
        ++(occupied ? stats.occupied_updates : stats.free_updates);
      });
    }
    ++stats.scans;
    done_before += idx.size();
    if (progress) progress(0.9 * double(done_before) / double(total), "updating nodes");
    if (deadline.expired()) {
      stats.completed = g + 1 == groups.size();
      if (!stats.completed) return stats;
    }
  }
  if (grid) {
    if (progress) progress(0.92, "updating nodes");
    MortonUpdater updater(tree);
    grid->forEachCube([&](const OcTreeKey& k, unsigned depth, float log_odds) {
      updater.update(k, depth, log_odds);  // fresh nodes start at 0: sets the value
      ++(log_odds > tree.getOccupancyThresLog() ? stats.occupied_updates : stats.free_updates);
    });
  }
  if (options.update_inner) tree.updateInnerOccupancy();
  if (progress) progress(1.0, "octree done");
  return stats;
}

void insertCloudStock(octomap::OcTree& tree, const PointCloud& cloud, double max_range_m,
                      bool lazy_eval, bool discretize) {
  const auto groups = originGroups(cloud);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty()) continue;
    octomap::Pointcloud pc;
    pc.reserve(groups[g].size());
    for (std::uint32_t i : groups[g]) {
      const auto& p = cloud.points[i];
      pc.push_back(p.x(), p.y(), p.z());
    }
    const Eigen::Vector3f o = cloud.origins.empty() ? Eigen::Vector3f::Zero()
                                                    : cloud.origins[std::min(g, cloud.origins.size() - 1)];
    tree.insertPointCloud(pc, point3d(o.x(), o.y(), o.z()), max_range_m, lazy_eval, discretize);
  }
  if (lazy_eval) tree.updateInnerOccupancy();
}

}  // namespace aerondt::octomap_ingest
