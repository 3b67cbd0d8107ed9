// Private to fast_insertion.cpp: the voxel sets of a scan as sparse 16^3 bit
// blocks (BlockMap), the per-voxel log-odds of several scans (ValueGrid), and
// their traversal as aligned uniform cubes in Morton (octree) order.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include <octomap/OcTree.h>

namespace aerondt::octomap_ingest::detail {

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
  std::array<std::uint16_t, 16> spread{};    // 4 bits -> every third bit
  std::array<std::uint16_t, 4096> decode{};  // local Morton -> x | y<<4 | z<<8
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
inline const MortonTables& morton() {
  static const MortonTables t;
  return t;
}

inline std::uint64_t blockKey(const OcTreeKey& k) {
  return std::uint64_t(k[0] >> kBlockShift) | (std::uint64_t(k[1] >> kBlockShift) << 12) |
         (std::uint64_t(k[2] >> kBlockShift) << 24);
}

inline std::uint64_t spread12(std::uint64_t v) {
  std::uint64_t r = 0;
  for (unsigned b = 0; b < 12; ++b) r |= ((v >> b) & 1u) << (3 * b);
  return r;
}
inline std::uint64_t blockMorton(std::uint64_t bkey) {
  return spread12(bkey & 0xfff) | (spread12((bkey >> 12) & 0xfff) << 1) |
         (spread12((bkey >> 24) & 0xfff) << 2);
}

/// (Morton code, index) of every block key, in Morton (octree) order.
inline std::vector<std::pair<std::uint64_t, std::uint32_t>> sortedBlocks(
    const std::vector<std::uint64_t>& keys) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
  order.reserve(keys.size());
  for (std::uint32_t i = 0; i < keys.size(); ++i) order.emplace_back(blockMorton(keys[i]), i);
  std::sort(order.begin(), order.end());
  return order;
}

/// Sparse set of voxels of one scan, as bit blocks; one per thread.
class BlockMap {
 public:
  explicit BlockMap(bool with_seen) : with_seen_(with_seen), tables_(morton()) {
    index_.reserve(4096);
  }

  void markFree(const OcTreeKey& k) { setBit(block(k).free, k); }
  /// markFree of a packed key (x | y << 16 | z << 32): the ray walk's form.
  void markFreePacked(std::uint64_t p) {
    constexpr std::uint64_t kBlockBits = 0x0000fff0fff0fff0ull;
    const std::uint64_t bk_packed = p & kBlockBits;
    if (bk_packed != last_packed_) {
      last_packed_ = bk_packed;
      const std::uint64_t bk = ((p >> 4) & 0xfff) | (((p >> 20) & 0xfff) << 12) | (((p >> 36) & 0xfff) << 24);
      last_free_ = &cell(blockOf(bk)).free;
    }
    const unsigned m = tables_.spread[p & kBlockMask] | (tables_.spread[(p >> 16) & kBlockMask] << 1) |
                       (tables_.spread[(p >> 32) & kBlockMask] << 2);
    (*last_free_)[m >> 6] |= std::uint64_t(1) << (m & 63);
  }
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
    for (const auto& [m, i] : sortedBlocks(keys_)) emitBlock(i, f);
  }
  /// The cubes of one block (index into sortedBlocks()), f as forEachCube.
  template <class F>
  void emitBlock(std::uint32_t i, F& f) const {
    const std::uint64_t bk = keys_[i];
    const unsigned base[3] = {static_cast<unsigned>(bk & 0xfff) << kBlockShift,
                              static_cast<unsigned>((bk >> 12) & 0xfff) << kBlockShift,
                              static_cast<unsigned>((bk >> 24) & 0xfff) << kBlockShift};
    emit(cell(i), base, 0, 4096, 12, f);
  }
  [[nodiscard]] const std::vector<std::uint64_t>& blockKeys() const { return keys_; }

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
  std::uint64_t last_packed_ = ~std::uint64_t(0);  // markFreePacked's block (cells never move)
  Bits* last_free_ = nullptr;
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
  void emitBlock(std::uint32_t i, F& f) const {
    const std::uint64_t bk = keys_[i];
    const unsigned base[3] = {static_cast<unsigned>(bk & 0xfff) << kBlockShift,
                              static_cast<unsigned>((bk >> 12) & 0xfff) << kBlockShift,
                              static_cast<unsigned>((bk >> 24) & 0xfff) << kBlockShift};
    emit(*blocks_[i], base, 0, 4096, 12, f);
  }
  [[nodiscard]] const std::vector<std::uint64_t>& blockKeys() const { return keys_; }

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

}  // namespace aerondt::octomap_ingest::detail
