// Private to fast_insertion.cpp: writing cubes into an OcTree, in Morton
// order along a kept path (MortonUpdater, any tree) or, for an empty tree,
// subtree by subtree on several threads (buildEmptyTree).
#pragma once

#include "fast_insertion.hpp"
#include "parallel.hpp"
#include "voxel_blocks.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

#include <octomap/OcTree.h>

namespace aerondt::octomap_ingest::detail {

using octomap::OcTree;
using octomap::OcTreeKey;
using octomap::OcTreeNode;
using octomap::point3d;

/// Reaches the octree's protected root and node count (a derived class may
/// name them; the tree itself stays a plain octomap::OcTree).
struct TreeAccess : OcTree {
  static OcTreeNode*& rootOf(OcTree& t) { return t.*(&TreeAccess::root); }
  static std::size_t& sizeOf(OcTree& t) { return t.*(&TreeAccess::tree_size); }
  static bool& sizeChanged(OcTree& t) { return t.*(&TreeAccess::size_changed); }
};

/// Applies updates to aligned cubes (octree nodes at a depth; depth 16 is a
/// voxel) given in Morton order, keeping the path of the previous one so each
/// update only walks the levels where it differs. A cube update has the
/// effect of OccupancyOcTreeBase::updateNode(key, log_odds, lazy_eval=true)
/// on every voxel in it; a new cube is one leaf, as octomap would have pruned.
class MortonUpdater {
 public:
  explicit MortonUpdater(OcTree& t)
      : t_(t),
        depth_(t.getTreeDepth()),
        cmin_(t.getClampingThresMinLog()),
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
      const unsigned diff =
          static_cast<unsigned>((key[0] ^ prev_[0]) | (key[1] ^ prev_[1]) | (key[2] ^ prev_[2]));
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

/// Reaches a node's protected child array, so nodes can be created on
/// several threads without octomap's unsynchronized node counter. Allocation
/// is octomap's own (new[] of 8 child pointers, new of each node), so the
/// tree deletes them as usual.
struct NodeAccess : OcTreeNode {
  static octomap::AbstractOcTreeNode**& childrenOf(OcTreeNode& n) {
    return n.*(&NodeAccess::children);
  }
};

inline OcTreeNode* newChild(OcTreeNode* node, unsigned pos, std::size_t& created) {
  auto*& ch = NodeAccess::childrenOf(*node);
  if (ch == nullptr) {
    ch = new octomap::AbstractOcTreeNode*[8];
    for (unsigned i = 0; i < 8; ++i) ch[i] = nullptr;
  }
  auto* c = new OcTreeNode();
  ch[pos] = c;
  ++created;
  return c;
}

inline OcTreeNode* childOf(OcTreeNode* node, unsigned pos) {
  auto* ch = NodeAccess::childrenOf(*node);
  return ch == nullptr ? nullptr : static_cast<OcTreeNode*>(ch[pos]);
}

/// Builds one subtree of an initially empty tree from cubes in Morton order:
/// every node is new, so a cube is a node created with its final log-odds.
class SubtreeBuilder {
 public:
  SubtreeBuilder(OcTreeNode* root, unsigned root_depth, unsigned tree_depth)
      : root_depth_(root_depth), depth_(tree_depth), valid_(root_depth) {
    stack_[root_depth] = root;
  }
  void set(const OcTreeKey& key, unsigned target_depth, float log_odds) {
    unsigned d = root_depth_;
    if (valid_ > root_depth_) {
      const unsigned diff =
          static_cast<unsigned>((key[0] ^ prev_[0]) | (key[1] ^ prev_[1]) | (key[2] ^ prev_[2]));
      const unsigned shared =
          diff == 0 ? depth_ : depth_ - 1 - static_cast<unsigned>(31 - __builtin_clz(diff));
      d = std::max(root_depth_, std::min(shared, valid_));
    }
    OcTreeNode* node = stack_[d];
    for (; d < target_depth; ++d) {
      const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(depth_ - 1 - d));
      OcTreeNode* c = childOf(node, pos);
      node = c != nullptr ? c : newChild(node, pos, created_);
      stack_[d + 1] = node;
    }
    node->setLogOdds(log_odds);
    valid_ = target_depth;
    prev_ = key;
  }
  [[nodiscard]] std::size_t created() const { return created_; }

 private:
  unsigned root_depth_, depth_, valid_;
  std::array<OcTreeNode*, 17> stack_{};
  OcTreeKey prev_;
  std::size_t created_ = 0;
};

/// Writes the cubes of `source` (BlockMap or ValueGrid; `value` maps its
/// cube payload to log-odds) into the empty `tree`, subtrees on `threads`
/// threads: blocks are grouped by their ancestor at the shallowest depth that
/// gives enough groups, the paths to the ancestors are made first, then each
/// group is built independently.
template <class Source, class Value>
void buildEmptyTree(OcTree& tree, const Source& source, Value value, unsigned threads,
                    InsertionStats& stats) {
  const auto order = sortedBlocks(source.blockKeys());
  if (order.empty()) return;
  const unsigned depth = tree.getTreeDepth();
  unsigned p = 1;  // ancestor depth; block Morton codes hold 3 bits per level 1..12
  auto ancestor = [&](std::uint64_t m, unsigned dp) { return m >> (3 * (12 - dp)); };
  for (; p < 12; ++p) {
    std::size_t groups = 1;
    for (std::size_t i = 1; i < order.size() && groups < 32; ++i) {
      groups += ancestor(order[i].first, p) != ancestor(order[i - 1].first, p) ? 1 : 0;
    }
    if (groups >= 32) break;
  }
  struct Group {
    std::size_t begin, end;
    OcTreeNode* node;
  };
  std::vector<Group> groups;
  OcTreeNode*& root = TreeAccess::rootOf(tree);
  std::size_t created = 0;
  if (root == nullptr) {
    root = new OcTreeNode();
    ++created;
  }
  for (std::size_t b = 0; b < order.size();) {
    std::size_t e = b + 1;
    while (e < order.size() && ancestor(order[e].first, p) == ancestor(order[b].first, p)) ++e;
    // path root -> ancestor at depth p, through any block key of the group
    const std::uint64_t bk = source.blockKeys()[order[b].second];
    const OcTreeKey key(static_cast<octomap::key_type>((bk & 0xfff) << kBlockShift),
                        static_cast<octomap::key_type>(((bk >> 12) & 0xfff) << kBlockShift),
                        static_cast<octomap::key_type>(((bk >> 24) & 0xfff) << kBlockShift));
    OcTreeNode* node = root;
    for (unsigned d = 0; d < p; ++d) {
      const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(depth - 1 - d));
      OcTreeNode* c = childOf(node, pos);
      node = c != nullptr ? c : newChild(node, pos, created);
    }
    groups.push_back({b, e, node});
    b = e;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::size_t> made(std::max(1u, threads), 0);
  std::vector<std::size_t> occ(made.size(), 0), fre(made.size(), 0);
  const float thres = tree.getOccupancyThresLog();
  std::atomic<bool> stop{false};
  auto work = [&](unsigned w) {
    for (std::size_t g = next.fetch_add(1); g < groups.size() && !stop.load(std::memory_order_relaxed);
         g = next.fetch_add(1)) {
      SubtreeBuilder builder(groups[g].node, p, depth);
      auto f = [&](const OcTreeKey& k, unsigned d, auto payload) {
        const float lo = value(payload);
        builder.set(k, d, lo);
        ++(lo > thres ? occ[w] : fre[w]);
      };
      for (std::size_t i = groups[g].begin; i < groups[g].end; ++i) {
        source.emitBlock(order[i].second, f);
      }
      made[w] += builder.created();
    }
  };
  // Counted also when a worker's allocation fails (the caller then discards
  // the tree; only the nodes of the subtree being built go uncounted).
  struct CountMade {
    OcTree& tree;
    std::size_t& created;
    std::vector<std::size_t>& made;
    ~CountMade() {
      for (std::size_t m : made) created += m;
      TreeAccess::sizeOf(tree) += created;
      TreeAccess::sizeChanged(tree) = true;
    }
  };
  {
    const CountMade count{tree, created, made};
    runWorkers(static_cast<unsigned>(made.size()), stop, work);  // rethrows std::bad_alloc
  }
  for (std::size_t w = 0; w < made.size(); ++w) {
    stats.occupied_updates += occ[w];
    stats.free_updates += fre[w];
  }
}

}  // namespace aerondt::octomap_ingest::detail
