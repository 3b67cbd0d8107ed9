#include "map_compare.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace aerondt::octomap_ingest {
namespace {

std::uint64_t pack(unsigned x, unsigned y, unsigned z) {
  return std::uint64_t(x) | (std::uint64_t(y) << 16) | (std::uint64_t(z) << 32);
}

void collect(const octomap::OcTree& t, std::vector<std::uint64_t>& occ,
             std::vector<std::uint64_t>& fre) {
  const unsigned depth = t.getTreeDepth();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    auto& out = t.isNodeOccupied(*it) ? occ : fre;
    const octomap::OcTreeKey k = it.getIndexKey();  // lowest corner of the leaf
    const unsigned side = 1u << (depth - it.getDepth());
    for (unsigned x = 0; x < side; ++x)
      for (unsigned y = 0; y < side; ++y)
        for (unsigned z = 0; z < side; ++z) out.push_back(pack(k[0] + x, k[1] + y, k[2] + z));
  }
  std::sort(occ.begin(), occ.end());
  std::sort(fre.begin(), fre.end());
}

std::size_t common(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0, j = 0; i < a.size() && j < b.size();) {
    if (a[i] < b[j]) {
      ++i;
    } else if (b[j] < a[i]) {
      ++j;
    } else {
      ++n;
      ++i;
      ++j;
    }
  }
  return n;
}

double iou(std::size_t a, std::size_t b, std::size_t both) {
  const std::size_t uni = a + b - both;
  return uni == 0 ? 1.0 : double(both) / double(uni);
}

}  // namespace

MapAgreement compareMaps(const octomap::OcTree& a, const octomap::OcTree& b) {
  std::vector<std::uint64_t> oa, fa, ob, fb;
  collect(a, oa, fa);
  collect(b, ob, fb);
  MapAgreement m;
  m.occupied_a = oa.size();
  m.occupied_b = ob.size();
  m.free_a = fa.size();
  m.free_b = fb.size();
  m.occupied_both = common(oa, ob);
  m.free_both = common(fa, fb);
  m.occupied_iou = iou(m.occupied_a, m.occupied_b, m.occupied_both);
  m.free_iou = iou(m.free_a, m.free_b, m.free_both);
  return m;
}

}  // namespace aerondt::octomap_ingest
