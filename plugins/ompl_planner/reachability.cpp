// Lattice flood fill of the free space (see reachability.hpp).
#include "reachability.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::ompl_planner {

FreeSpaceComponents::FreeSpaceComponents(const CollisionChecker& checker,
                                         const Eigen::AlignedBox3d& bounds, double radius_m,
                                         double step_m, std::size_t max_cells) {
  if (bounds.isEmpty() || !(step_m > 0)) return;
  step_ = step_m;
  const Eigen::Vector3d size = bounds.sizes();
  for (;;) {
    nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / step_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / step_)));
    nz_ = std::max(1, static_cast<int>(std::ceil(size.z() / step_)));
    if (static_cast<std::size_t>(nx_) * ny_ * nz_ <= max_cells) break;
    step_ *= 1.25;
  }
  origin_ = bounds.min();
  const double shrunk = std::max(0.0, radius_m - step_ * std::sqrt(3.0) / 2.0);
  const std::size_t n = static_cast<std::size_t>(nx_) * ny_ * nz_;
  std::vector<std::uint8_t> free(n, 0);
  auto idx = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i; };
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const Eigen::Vector3d c = origin_ + step_ * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        free[idx(i, j, k)] = checker.sphereFree(c, shrunk) ? 1 : 0;
      }
  labels_.assign(n, 0);
  std::uint32_t next = 0;
  std::vector<std::size_t> stack;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (!free[seed] || labels_[seed] != 0) continue;
    labels_[seed] = ++next;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::size_t id = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(id % nx_);
      const int j = static_cast<int>((id / nx_) % ny_);
      const int k = static_cast<int>(id / (static_cast<std::size_t>(nx_) * ny_));
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj, c = k + dk;
            if (a < 0 || b < 0 || c < 0 || a >= nx_ || b >= ny_ || c >= nz_) continue;
            const std::size_t nb = idx(a, b, c);
            if (free[nb] && labels_[nb] == 0) {
              labels_[nb] = next;
              stack.push_back(nb);
            }
          }
    }
  }
}

std::uint32_t FreeSpaceComponents::label(const Eigen::Vector3d& p) const {
  if (labels_.empty() || !p.allFinite()) return 0;
  const Eigen::Vector3d q = (p - origin_) / step_;
  // Points on the upper faces belong to the last cell.
  const int i = std::clamp(static_cast<int>(std::floor(q.x())), -1, nx_);
  const int j = std::clamp(static_cast<int>(std::floor(q.y())), -1, ny_);
  const int k = std::clamp(static_cast<int>(std::floor(q.z())), -1, nz_);
  const int ci = i == nx_ && q.x() <= nx_ + 1e-9 ? nx_ - 1 : i;
  const int cj = j == ny_ && q.y() <= ny_ + 1e-9 ? ny_ - 1 : j;
  const int ck = k == nz_ && q.z() <= nz_ + 1e-9 ? nz_ - 1 : k;
  if (ci < 0 || cj < 0 || ck < 0 || ci >= nx_ || cj >= ny_ || ck >= nz_) return 0;
  return labels_[(static_cast<std::size_t>(ck) * ny_ + cj) * nx_ + ci];
}

}  // namespace aerondt::ompl_planner
