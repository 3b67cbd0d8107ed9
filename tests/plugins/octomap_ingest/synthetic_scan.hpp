// Deterministic synthetic scans for the map tests and benchmark: a closed
// room with pillars and boxes, seen from several sensor origins, every ray
// intersected exactly with the scene (then optional range noise), so the
// cloud has the structure of a real multi-scan survey.
#pragma once

#include "aerondt/map/world_map.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace aerondt::test {

struct SyntheticRoom {
  Eigen::Vector3f size{12.0f, 8.0f, 4.0f};  ///< room [0, size]
  struct Pillar {
    float x, y, r;
  };
  std::vector<Pillar> pillars{{3.0f, 2.5f, 0.3f}, {8.5f, 5.0f, 0.45f}, {6.0f, 6.5f, 0.2f}};
  struct Box {
    Eigen::Vector3f lo, hi;
  };
  std::vector<Box> boxes{{{1.0f, 5.5f, 0.0f}, {2.5f, 7.0f, 1.2f}},
                         {{9.0f, 1.0f, 0.0f}, {10.5f, 2.0f, 0.8f}}};

  /// Distance along unit `d` from `o` (inside the room) to the first surface.
  [[nodiscard]] float cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d) const {
    float t = std::numeric_limits<float>::max();
    for (int i = 0; i < 3; ++i) {  // walls, floor, ceiling: leave through the far plane
      if (d[i] > 1e-9f) t = std::min(t, (size[i] - o[i]) / d[i]);
      if (d[i] < -1e-9f) t = std::min(t, -o[i] / d[i]);
    }
    for (const auto& p : pillars) {  // vertical cylinders, floor to ceiling
      const float ox = o.x() - p.x, oy = o.y() - p.y;
      const float a = d.x() * d.x() + d.y() * d.y();
      if (a < 1e-12f) continue;
      const float b = ox * d.x() + oy * d.y();
      const float c = ox * ox + oy * oy - p.r * p.r;
      const float disc = b * b - a * c;
      if (disc < 0) continue;
      const float s = (-b - std::sqrt(disc)) / a;
      if (s > 0) t = std::min(t, s);
    }
    for (const auto& bx : boxes) {  // slabs
      float t0 = 0.0f, t1 = std::numeric_limits<float>::max();
      bool hit = true;
      for (int i = 0; i < 3 && hit; ++i) {
        if (std::abs(d[i]) < 1e-9f) {
          hit = o[i] >= bx.lo[i] && o[i] <= bx.hi[i];
          continue;
        }
        float a = (bx.lo[i] - o[i]) / d[i], b = (bx.hi[i] - o[i]) / d[i];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        hit = t0 <= t1;
      }
      if (hit && t0 > 0) t = std::min(t, t0);
    }
    return t;
  }
};

/// `points` rays split evenly over `origins` sensor positions spread through
/// the room; directions uniform on the sphere; range noise sigma `noise_m`.
inline PointCloud syntheticRoomScan(std::size_t points, std::size_t origins, unsigned seed,
                                    float noise_m = 0.005f, const SyntheticRoom& room = {}) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, noise_m);
  PointCloud c;
  for (std::size_t k = 0; k < origins; ++k) {
    // origins on a lissajous path at mid height, clear of the obstacles' centers
    const float s = (float(k) + 0.5f) / float(origins);
    c.origins.emplace_back(room.size.x() * (0.2f + 0.6f * s),
                           room.size.y() * (0.5f + 0.12f * std::sin(6.28318f * s)),
                           1.5f + 0.5f * std::cos(6.28318f * s));
  }
  c.points.reserve(points);
  c.origin_index.reserve(points);
  for (std::size_t i = 0; i < points; ++i) {
    const auto k = static_cast<std::uint32_t>(i * origins / points);
    const Eigen::Vector3f& o = c.origins[k];
    const float z = 2.0f * u(rng) - 1.0f, phi = 6.2831853f * u(rng);
    const float rxy = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const Eigen::Vector3f d(rxy * std::cos(phi), rxy * std::sin(phi), z);
    const float t = room.cast(o, d);
    c.points.push_back(o + d * (t + (noise_m > 0 ? noise(rng) : 0.0f)));
    c.origin_index.push_back(k);
  }
  return c;
}

}  // namespace aerondt::test
