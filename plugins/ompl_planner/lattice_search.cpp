// Lattice A* and polyline shortening (see lattice_search.hpp).
#include "lattice_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace aerondt::ompl_planner {

LatticeSearch::LatticeSearch(const CollisionChecker& checker, const Eigen::AlignedBox3d& bounds,
                             double radius_m, double step_m, std::size_t max_cells)
    : step_(step_m), radius_(radius_m) {
  if (bounds.isEmpty() || !(step_m > 0)) return;
  const Eigen::Vector3d size = bounds.sizes();
  for (;;) {
    nx_ = std::max(1, static_cast<int>(std::floor(size.x() / step_)));
    ny_ = std::max(1, static_cast<int>(std::floor(size.y() / step_)));
    nz_ = std::max(1, static_cast<int>(std::floor(size.z() / step_)));
    if (static_cast<std::size_t>(nx_) * ny_ * nz_ <= max_cells) break;
    step_ *= 1.25;
  }
  origin_ = bounds.min();
  free_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, 0);
  for (std::size_t id = 0; id < free_.size(); ++id) {
    free_[id] = checker.sphereFree(centre(id), radius_) ? 1 : 0;
  }
}

Eigen::Vector3d LatticeSearch::centre(std::size_t id) const {
  const int i = static_cast<int>(id % nx_);
  const int j = static_cast<int>((id / nx_) % ny_);
  const int k = static_cast<int>(id / (static_cast<std::size_t>(nx_) * ny_));
  return origin_ + step_ * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
}

std::vector<Eigen::Vector3d> LatticeSearch::plan(const CollisionChecker& checker,
                                                 const Eigen::Vector3d& start,
                                                 const Eigen::Vector3d& goal,
                                                 const Deadline& deadline) const {
  if (free_.empty()) return {};
  const std::size_t n = free_.size();
  auto cellOf = [&](const Eigen::Vector3d& p, int& i, int& j, int& k) {
    const Eigen::Vector3d q = (p - origin_) / step_;
    i = std::clamp(static_cast<int>(std::floor(q.x())), 0, nx_ - 1);
    j = std::clamp(static_cast<int>(std::floor(q.y())), 0, ny_ - 1);
    k = std::clamp(static_cast<int>(std::floor(q.z())), 0, nz_ - 1);
  };
  auto idx = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i; };
  constexpr float kInf = std::numeric_limits<float>::infinity();
  // Weighted A* (heuristic x 1.5): far fewer expansions for a route at most
  // 1.5x optimal on the lattice; string pulling and relaxation afterwards
  // recover most of the difference.
  constexpr float kW = 1.5f;
  std::vector<float> g(n, kInf);
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  using Item = std::pair<float, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;

  // Start and goal attach to the free lattice points around them (2 cells).
  int si, sj, sk, gi, gj, gk;
  cellOf(start, si, sj, sk);
  cellOf(goal, gi, gj, gk);
  constexpr std::int32_t kFromStart = -2;
  for (int dk = -2; dk <= 2; ++dk)
    for (int dj = -2; dj <= 2; ++dj)
      for (int di = -2; di <= 2; ++di) {
        const int a = si + di, b = sj + dj, c = sk + dk;
        if (a < 0 || b < 0 || c < 0 || a >= nx_ || b >= ny_ || c >= nz_) continue;
        const std::size_t id = idx(a, b, c);
        if (!free_[id]) continue;
        const Eigen::Vector3d p = centre(id);
        if (!checker.capsuleFree(start, p, radius_)) continue;
        g[id] = static_cast<float>((p - start).norm());
        parent[id] = kFromStart;
        open.emplace(g[id] + kW * static_cast<float>((goal - p).norm()), id);
      }
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_last = n;
  std::size_t expansions = 0;
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (closed[u]) continue;
    if (f >= best) break;
    closed[u] = 1;
    if ((++expansions & 1023) == 0 && deadline.expired()) return {};
    const Eigen::Vector3d pu = centre(u);
    const int i = static_cast<int>(u % nx_);
    const int j = static_cast<int>((u / nx_) % ny_);
    const int k = static_cast<int>(u / (static_cast<std::size_t>(nx_) * ny_));
    if (std::abs(i - gi) <= 2 && std::abs(j - gj) <= 2 && std::abs(k - gk) <= 2) {
      const double c = g[u] + (goal - pu).norm();
      if (c < best && checker.capsuleFree(pu, goal, radius_)) {
        best = c;
        best_last = u;
      }
    }
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          const int a = i + di, b = j + dj, c = k + dk;
          if (a < 0 || b < 0 || c < 0 || a >= nx_ || b >= ny_ || c >= nz_) continue;
          const std::size_t v = idx(a, b, c);
          if (!free_[v] || closed[v]) continue;
          const float w = static_cast<float>(step_ * std::sqrt(double(di * di + dj * dj + dk * dk)));
          if (g[u] + w >= g[v]) continue;
          const Eigen::Vector3d pv = centre(v);
          // Both ends are free points step_ apart; the sweep between them is
          // checked once here (lazily, only for improving relaxations).
          if (!checker.capsuleFree(pu, pv, radius_)) continue;
          g[v] = g[u] + w;
          parent[v] = static_cast<std::int32_t>(u);
          open.emplace(g[v] + kW * static_cast<float>((goal - pv).norm()), v);
        }
  }
  if (best_last == n) return {};
  std::vector<Eigen::Vector3d> rev{goal};
  for (std::int32_t c = static_cast<std::int32_t>(best_last); c >= 0; c = parent[c]) {
    rev.push_back(centre(static_cast<std::size_t>(c)));
  }
  rev.push_back(start);
  return {rev.rbegin(), rev.rend()};
}

std::vector<Eigen::Vector3d> shortenPolyline(const CollisionChecker& checker,
                                             std::vector<Eigen::Vector3d> path, double radius_m,
                                             int relax_rounds) {
  if (path.size() <= 2) return path;
  // Greedy string pulling: from each kept vertex, go as far as the sweep is free.
  std::vector<Eigen::Vector3d> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = i + 1;
    while (j + 1 < path.size() && checker.capsuleFree(path[i], path[j + 1], radius_m)) ++j;
    out.push_back(path[j]);
    i = j;
  }
  // Relaxation: corners move toward their neighbours' midpoint, and drop
  // out when their neighbours see each other.
  for (int round = 0; round < relax_rounds && out.size() > 2; ++round) {
    for (std::size_t k = 1; k + 1 < out.size(); ++k) {
      const Eigen::Vector3d target = 0.5 * (out[k - 1] + out[k + 1]);
      for (double a : {0.5, 0.25, 0.1}) {
        const Eigen::Vector3d cand = out[k] + a * (target - out[k]);
        if (checker.capsuleFree(out[k - 1], cand, radius_m) &&
            checker.capsuleFree(cand, out[k + 1], radius_m)) {
          out[k] = cand;
          break;
        }
      }
    }
    for (std::size_t k = 1; k + 1 < out.size();) {
      if (checker.capsuleFree(out[k - 1], out[k + 1], radius_m)) {
        out.erase(out.begin() + static_cast<long>(k));
      } else {
        ++k;
      }
    }
  }
  return out;
}

}  // namespace aerondt::ompl_planner
