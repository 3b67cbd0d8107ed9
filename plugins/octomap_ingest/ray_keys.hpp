// Private to fast_insertion.cpp: octomap's ray traversal with a visitor.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <octomap/OcTree.h>

namespace aerondt::octomap_ingest::detail {

using octomap::OcTree;
using octomap::OcTreeKey;
using octomap::OcTreeNode;
using octomap::point3d;

/// A key as one word: x | y << 16 | z << 32.
inline std::uint64_t packKey(const OcTreeKey& k) {
  return std::uint64_t(k[0]) | (std::uint64_t(k[1]) << 16) | (std::uint64_t(k[2]) << 32);
}
inline OcTreeKey unpackKey(std::uint64_t p) {
  return OcTreeKey(static_cast<octomap::key_type>(p & 0xffff), static_cast<octomap::key_type>((p >> 16) & 0xffff),
                   static_cast<octomap::key_type>((p >> 32) & 0xffff));
}

/// octomap's OcTreeBaseImpl::computeRayKeys (Amanatides & Woo DDA), verbatim
/// in its arithmetic so the keys are the same, calling `visit` per free key
/// (packed, packKey) instead of filling a KeyRay.
template <class Visit>
bool forEachRayKey(const OcTree& t, const point3d& origin, const point3d& end, Visit&& visit) {
  OcTreeKey key_origin, key_end;
  if (!t.coordToKeyChecked(origin, key_origin) || !t.coordToKeyChecked(end, key_end)) {
    return false;
  }
  if (key_origin == key_end) return true;
  visit(packKey(key_origin));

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
  // The incremental phase with the three axes in registers instead of
  // indexed arrays (the same comparisons and additions, so the same keys),
  // and the key packed in one word (packKey; a step adds +-1 to one field,
  // which never wraps inside the tree). Indexed arrays with a branch-free
  // axis choice ran 2.5x slower: each step then waits for the last one's
  // store.
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const double dx = t_delta[0], dy = t_delta[1], dz = t_delta[2];
  const auto sx = static_cast<std::uint64_t>(static_cast<std::int64_t>(step[0]));
  const auto sy = static_cast<std::uint64_t>(static_cast<std::int64_t>(step[1])) << 16;
  const auto sz = static_cast<std::uint64_t>(static_cast<std::int64_t>(step[2])) << 32;
  std::uint64_t cur = packKey(current_key);
  const std::uint64_t last = packKey(key_end);
  const double len = length;
  // octomap steps the axis of the smallest t_max, then stops if the new
  // smallest t_max is beyond the length: that smallest one is the axis the
  // next step takes, so it is chosen once (the same comparisons in the same
  // order, ties to z as octomap's), not once for the step and again for the
  // stop test.
  auto axis = [&] { return tx < ty ? (tx < tz ? 0 : 2) : (ty < tz ? 1 : 2); };
  int a = axis();
  while (true) {
    if (a == 0) {
      cur += sx;
      tx += dx;
    } else if (a == 1) {
      cur += sy;
      ty += dy;
    } else {
      cur += sz;
      tz += dz;
    }
    if (cur == last) break;
    a = axis();
    if ((a == 0 ? tx : a == 1 ? ty : tz) > len) break;
    visit(cur);
  }
  return true;
}

}  // namespace aerondt::octomap_ingest::detail
