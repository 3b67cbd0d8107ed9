// Survey ordering (see planning/tour.hpp).
//
// The open path start -> targets -> end is solved as a closed tour over the
// targets plus one depot node (index n): depot -> i costs the start leg
// (0 without a start), i -> depot the end leg (0 without an end). The depot
// stays at tour position 0, so 2-opt reversals and Or-opt moves only ever
// reorder targets, and the directed depot legs are always evaluated in the
// right direction.
#include "aerondt/planning/tour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace aerondt::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Cost of an edge the callback says has no path: avoided unless unavoidable.
constexpr double kNoPathPenalty = 1e6;

struct Problem {
  std::size_t n = 0;           ///< targets
  std::vector<double> c;       ///< (n + 1) x (n + 1), row = from
  std::vector<char> refined;   ///< c[i][j] came from the callback

  [[nodiscard]] double operator()(std::size_t i, std::size_t j) const {
    return c[i * (n + 1) + j];
  }
  double& at(std::size_t i, std::size_t j) { return c[i * (n + 1) + j]; }
};

Problem straightLine(const std::vector<Eigen::Vector3d>& p, const TourOptions& o) {
  Problem pr;
  pr.n = p.size();
  const std::size_t m = pr.n + 1;
  pr.c.assign(m * m, 0.0);
  pr.refined.assign(m * m, 0);
  for (std::size_t i = 0; i < pr.n; ++i) {
    for (std::size_t j = 0; j < pr.n; ++j) pr.at(i, j) = (p[i] - p[j]).norm();
    pr.at(pr.n, i) = o.start ? (*o.start - p[i]).norm() : 0.0;
    pr.at(i, pr.n) = o.end ? (p[i] - *o.end).norm() : 0.0;
  }
  return pr;
}

/// Tour as positions: t[0] = depot, t[1..n] targets.
double cycleCost(const Problem& pr, const std::vector<std::size_t>& t) {
  double s = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) s += pr(t[k], t[(k + 1) % t.size()]);
  return s;
}

std::vector<std::size_t> nearestNeighbour(const Problem& pr) {
  std::vector<std::size_t> t{pr.n};
  std::vector<char> used(pr.n, 0);
  std::size_t cur = pr.n;
  for (std::size_t step = 0; step < pr.n; ++step) {
    std::size_t best = pr.n;
    double bd = kInf;
    for (std::size_t j = 0; j < pr.n; ++j) {
      if (!used[j] && pr(cur, j) < bd) {
        bd = pr(cur, j);
        best = j;
      }
    }
    used[best] = 1;
    t.push_back(best);
    cur = best;
  }
  return t;
}

/// 2-opt and Or-opt (segments of 1..3, both orientations) to a local optimum,
/// candidate moves restricted to the K nearest neighbours, with don't-look
/// bits: only nodes next to a change are examined again. Costs between
/// targets are symmetric (straight lines; refined edges are stored both
/// ways), so reversing a chain of targets changes only its two end edges.
class LocalSearch {
 public:
  LocalSearch(const Problem& pr, std::size_t k) : pr_(pr), m_(pr.n + 1) {
    nbr_.resize(m_);
    for (std::size_t i = 0; i < m_; ++i) {
      std::vector<std::size_t> all;
      for (std::size_t j = 0; j < m_; ++j)
        if (j != i) all.push_back(j);
      const std::size_t kk = std::min(k, all.size());
      std::partial_sort(all.begin(), all.begin() + static_cast<long>(kk), all.end(),
                        [&](std::size_t a, std::size_t b) { return sym(i, a) < sym(i, b); });
      all.resize(kk);
      nbr_[i] = std::move(all);
    }
    queued_.assign(m_, 0);
  }

  /// Improves t in place from the nodes in `active` (empty: all); returns its cost.
  double run(std::vector<std::size_t>& t, const std::vector<std::size_t>& active = {}) {
    pos_.assign(m_, 0);
    for (std::size_t k = 0; k < m_; ++k) pos_[t[k]] = k;
    if (active.empty()) {
      for (std::size_t k = 0; k < m_; ++k) push(t[k]);
    } else {
      for (std::size_t v : active) push(v);
    }
    while (!queue_.empty()) {
      const std::size_t a = queue_.back();
      queue_.pop_back();
      queued_[a] = 0;
      if (twoOpt(t, a) || orOpt(t, a)) push(a);
    }
    return cycleCost(pr_, t);
  }

 private:
  [[nodiscard]] double sym(std::size_t i, std::size_t j) const {
    return std::min(pr_(i, j), pr_(j, i));
  }
  [[nodiscard]] std::size_t next(std::size_t p) const { return p + 1 == m_ ? 0 : p + 1; }
  [[nodiscard]] std::size_t prev(std::size_t p) const { return p == 0 ? m_ - 1 : p - 1; }
  void push(std::size_t v) {
    if (!queued_[v]) {
      queued_[v] = 1;
      queue_.push_back(v);
    }
  }

  bool twoOpt(std::vector<std::size_t>& t, std::size_t a) {
    // Make a and its neighbour b adjacent: reverse t[i..j] (positions >= 1,
    // the depot never moves), replacing (t[i-1], t[i]) and (t[j], t[j+1]) by
    // (t[i-1], t[j]) and (t[i], t[j+1]).
    const std::size_t p = pos_[a];
    for (std::size_t b : nbr_[a]) {
      const std::size_t q = pos_[b];
      std::size_t i = p + 1;
      std::size_t j = q;
      if (p >= q) {
        i = q + 1;
        j = p;
      }
      if (i >= j || i == 0) continue;
      const std::size_t before = t[i - 1];
      const std::size_t after = t[next(j)];
      const double delta = pr_(before, t[j]) + pr_(t[i], after) - pr_(before, t[i]) -
                           pr_(t[j], after);
      if (delta < -1e-9) {
        push(before);
        push(after);
        push(t[i]);
        push(t[j]);
        std::reverse(t.begin() + static_cast<long>(i), t.begin() + static_cast<long>(j) + 1);
        for (std::size_t k = i; k <= j; ++k) pos_[t[k]] = k;
        return true;
      }
    }
    return false;
  }

  bool orOpt(std::vector<std::size_t>& t, std::size_t a) {
    // Move the segment starting at a (length 1..3) next to a neighbour b of
    // a, forward or reversed.
    const std::size_t i = pos_[a];
    if (i == 0) return false;
    for (std::size_t len = 1; len <= 3; ++len) {
      const std::size_t j = i + len - 1;
      if (j >= m_) break;
      const std::size_t before = t[i - 1];
      const std::size_t after = t[next(j)];
      const double remove_gain = pr_(before, t[i]) + pr_(t[j], after) - pr_(before, after);
      if (remove_gain <= 1e-9) continue;
      for (std::size_t b : nbr_[a]) {
        const std::size_t pb = pos_[b];
        for (int side = 0; side < 2; ++side) {
          // Insert between u = t[x] and v = t[x+1], x outside [i-1, j].
          const std::size_t x = side == 0 ? pb : prev(pb);
          if (x + 1 >= i && x <= j) continue;
          const std::size_t u = t[x];
          const std::size_t v = t[next(x)];
          const double fwd = pr_(u, t[i]) + pr_(t[j], v) - pr_(u, v);
          const double rev = pr_(u, t[j]) + pr_(t[i], v) - pr_(u, v);
          const bool use_rev = rev < fwd;
          if ((use_rev ? rev : fwd) < remove_gain - 1e-9) {
            push(before);
            push(after);
            push(u);
            push(v);
            push(t[j]);
            seg_.assign(t.begin() + static_cast<long>(i), t.begin() + static_cast<long>(j) + 1);
            if (use_rev) std::reverse(seg_.begin(), seg_.end());
            out_.clear();
            for (std::size_t k = 0; k < m_; ++k) {
              if (k >= i && k <= j) continue;
              out_.push_back(t[k]);
              if (k == x) out_.insert(out_.end(), seg_.begin(), seg_.end());
            }
            t.swap(out_);
            for (std::size_t k = 0; k < m_; ++k) pos_[t[k]] = k;
            return true;
          }
        }
      }
    }
    return false;
  }

  const Problem& pr_;
  std::size_t m_;
  std::vector<std::vector<std::size_t>> nbr_;
  std::vector<std::size_t> pos_;
  std::vector<std::size_t> queue_;
  std::vector<char> queued_;
  std::vector<std::size_t> seg_, out_;
};

/// Double bridge on targets (positions 1..m-1): A B C D -> A C B D, with the
/// cut points within `span` positions of each other (local kicks repair
/// faster and are as effective, Applegate et al. 2003). Returns the nodes
/// next to the cuts.
std::vector<std::size_t> doubleBridge(std::vector<std::size_t>& t, std::mt19937& rng) {
  const std::size_t m = t.size();
  if (m < 8) {
    std::uniform_int_distribution<std::size_t> u(1, m - 1);
    const std::size_t a = u(rng), b = u(rng);
    std::swap(t[a], t[b]);
    return {t[a], t[b], t[a - 1], t[b - 1], t[(a + 1) % m], t[(b + 1) % m]};
  }
  const std::size_t span = std::min<std::size_t>(m - 2, 50);
  std::uniform_int_distribution<std::size_t> u0(1, m - 1 - std::min(span, m - 2));
  const std::size_t base = u0(rng);
  std::uniform_int_distribution<std::size_t> u(1, span);
  std::size_t c[3] = {base + u(rng), base + u(rng), base + u(rng)};
  for (std::size_t& x : c) x = std::min(x, m - 1);
  std::sort(c, c + 3);
  if (c[0] == c[1] || c[1] == c[2] || c[0] <= base) return {};
  std::vector<std::size_t> out(t.begin(), t.begin() + static_cast<long>(c[0]));
  out.insert(out.end(), t.begin() + static_cast<long>(c[1]), t.begin() + static_cast<long>(c[2]));
  out.insert(out.end(), t.begin() + static_cast<long>(c[0]), t.begin() + static_cast<long>(c[1]));
  out.insert(out.end(), t.begin() + static_cast<long>(c[2]), t.end());
  std::vector<std::size_t> touched;
  for (std::size_t x : {c[0] - 1, c[0], c[1] - 1, c[1], c[2] - 1, c[2]}) touched.push_back(t[x]);
  t = std::move(out);
  return touched;
}

std::vector<std::size_t> heldKarp(const Problem& pr) {
  const std::size_t n = pr.n;
  if (n == 0) return {pr.n};
  const std::size_t full = std::size_t{1} << n;
  std::vector<double> dp(full * n, kInf);
  std::vector<std::uint8_t> parent(full * n, 0);
  for (std::size_t j = 0; j < n; ++j) dp[(std::size_t{1} << j) * n + j] = pr(n, j);
  for (std::size_t s = 1; s < full; ++s) {
    for (std::size_t j = 0; j < n; ++j) {
      if (!(s & (std::size_t{1} << j))) continue;
      const double base = dp[s * n + j];
      if (base == kInf) continue;
      for (std::size_t k = 0; k < n; ++k) {
        if (s & (std::size_t{1} << k)) continue;
        const std::size_t s2 = s | (std::size_t{1} << k);
        const double v = base + pr(j, k);
        if (v < dp[s2 * n + k]) {
          dp[s2 * n + k] = v;
          parent[s2 * n + k] = static_cast<std::uint8_t>(j);
        }
      }
    }
  }
  std::size_t last = 0;
  double best = kInf;
  for (std::size_t j = 0; j < n; ++j) {
    const double v = dp[(full - 1) * n + j] + pr(j, n);
    if (v < best) {
      best = v;
      last = j;
    }
  }
  std::vector<std::size_t> rev;
  std::size_t s = full - 1;
  std::size_t j = last;
  for (std::size_t step = 0; step < n; ++step) {
    rev.push_back(j);
    const std::size_t pj = parent[s * n + j];
    s &= ~(std::size_t{1} << j);
    j = pj;
  }
  std::vector<std::size_t> t{pr.n};
  t.insert(t.end(), rev.rbegin(), rev.rend());
  return t;
}

std::vector<std::size_t> targetsOnly(const std::vector<std::size_t>& t, std::size_t depot) {
  std::vector<std::size_t> out;
  out.reserve(t.size());
  for (std::size_t v : t)
    if (v != depot) out.push_back(v);
  return out;
}

/// Refines the tour's unrefined edges with the callback; true if any changed.
bool refineEdges(Problem& pr, const std::vector<std::size_t>& t,
                 const std::vector<Eigen::Vector3d>& p, const TourOptions& o, int& calls) {
  bool changed = false;
  const std::size_t m = t.size();
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t a = t[k];
    const std::size_t b = t[(k + 1) % m];
    if (pr.refined[a * m + b]) continue;
    const bool a_depot = a == pr.n;
    const bool b_depot = b == pr.n;
    if ((a_depot && !o.start) || (b_depot && !o.end)) continue;  // free end: cost 0
    const Eigen::Vector3d& pa = a_depot ? *o.start : p[a];
    const Eigen::Vector3d& pb = b_depot ? *o.end : p[b];
    const std::optional<double> c = o.refine(pa, pb);
    ++calls;
    const double v = c ? std::max(*c, pr(a, b)) : kNoPathPenalty + pr(a, b);
    pr.refined[a * m + b] = 1;
    if (!a_depot && !b_depot) pr.refined[b * m + a] = 1;  // flight costs are symmetric
    if (v > pr(a, b) + 1e-9) changed = true;
    pr.at(a, b) = v;
    if (!a_depot && !b_depot) pr.at(b, a) = v;
  }
  return changed;
}

TourResult finish(TourResult r, const Problem& pr, const std::vector<std::size_t>& t) {
  r.order = targetsOnly(t, pr.n);
  r.length_m = cycleCost(pr, t);
  return r;
}

/// Finite points only (others returned in `bad`, their index map in `map`).
std::vector<Eigen::Vector3d> finitePoints(const std::vector<Eigen::Vector3d>& points,
                                          std::vector<std::size_t>& map,
                                          std::vector<std::size_t>& bad) {
  std::vector<Eigen::Vector3d> good;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) {
      map.push_back(i);
      good.push_back(points[i]);
    } else {
      bad.push_back(i);
    }
  }
  return good;
}

/// Indices of the finite subset back to the input's, non-finite ones last.
void remap(TourResult& r, const std::vector<std::size_t>& map, const std::vector<std::size_t>& bad) {
  for (std::size_t& i : r.order) i = map[i];
  r.order.insert(r.order.end(), bad.begin(), bad.end());
}

TourOptions sanitized(const TourOptions& o) {
  TourOptions s = o;
  if (s.start && !s.start->allFinite()) s.start.reset();
  if (s.end && !s.end->allFinite()) s.end.reset();
  return s;
}

}  // namespace

const char* toString(TourMethod m) {
  switch (m) {
    case TourMethod::Trivial: return "trivial";
    case TourMethod::Exact: return "exact";
    case TourMethod::NearestNeighbour: return "nearest_neighbour";
    case TourMethod::LocalSearch: return "local_search";
  }
  return "unknown";
}

double tourLength(const std::vector<Eigen::Vector3d>& points,
                  const std::vector<std::size_t>& order, const TourOptions& options) {
  double s = 0.0;
  const Eigen::Vector3d* prev = options.start ? &*options.start : nullptr;
  for (std::size_t i : order) {
    if (i >= points.size()) continue;
    if (prev) s += (points[i] - *prev).norm();
    prev = &points[i];
  }
  if (prev && options.end) s += (*options.end - *prev).norm();
  return s;
}

TourResult nearestNeighbourTour(const std::vector<Eigen::Vector3d>& points,
                                const TourOptions& options_in) {
  const TourOptions o = sanitized(options_in);
  std::vector<std::size_t> map, bad;
  const auto p = finitePoints(points, map, bad);
  const Problem pr = straightLine(p, o);
  TourResult r;
  r.method = TourMethod::NearestNeighbour;
  r = finish(r, pr, nearestNeighbour(pr));
  r.nearest_neighbour_length_m = r.length_m;
  remap(r, map, bad);
  if (!bad.empty()) r.reason = std::to_string(bad.size()) + " non-finite points put last";
  return r;
}

TourResult exactTour(const std::vector<Eigen::Vector3d>& points, const TourOptions& options_in) {
  const TourOptions o = sanitized(options_in);
  std::vector<std::size_t> map, bad;
  const auto p = finitePoints(points, map, bad);
  TourResult r;
  r.method = TourMethod::Exact;
  if (p.size() > 16) {
    r.reason = "exact solver limited to 16 points, got " + std::to_string(p.size());
    return r;
  }
  const Problem pr = straightLine(p, o);
  r.nearest_neighbour_length_m = cycleCost(pr, nearestNeighbour(pr));
  r = finish(r, pr, heldKarp(pr));
  remap(r, map, bad);
  return r;
}

TourResult orderTour(const std::vector<Eigen::Vector3d>& points, const TourOptions& options_in,
                     const Deadline& deadline) {
  const TourOptions o = sanitized(options_in);
  std::vector<std::size_t> map, bad;
  const auto p = finitePoints(points, map, bad);
  Problem pr = straightLine(p, o);
  TourResult r;
  if (!bad.empty()) r.reason = std::to_string(bad.size()) + " non-finite points put last";
  if (p.size() <= 1) {
    r.method = TourMethod::Trivial;
    r = finish(r, pr, nearestNeighbour(pr));
    r.nearest_neighbour_length_m = r.length_m;
    remap(r, map, bad);
    return r;
  }
  std::vector<std::size_t> best_t = nearestNeighbour(pr);
  r.nearest_neighbour_length_m = cycleCost(pr, best_t);
  std::mt19937 rng(o.seed);
  const int rounds = o.refine ? std::max(1, o.max_refine_rounds) : 1;
  for (int round = 0; round < rounds; ++round) {
    if (p.size() <= o.exact_max_n && p.size() <= 16) {
      best_t = heldKarp(pr);
      r.method = TourMethod::Exact;
    } else {
      r.method = TourMethod::LocalSearch;
      LocalSearch ls(pr, 10);
      double best = ls.run(best_t);
      std::vector<std::size_t> cand;
      for (int k = 0; k < o.max_kicks; ++k) {
        if (deadline.expired()) {
          r.deadline_hit = true;
          break;
        }
        cand = best_t;
        const std::vector<std::size_t> touched = doubleBridge(cand, rng);
        if (touched.empty()) continue;
        const double c = ls.run(cand, touched);
        ++r.kicks;
        if (c < best - 1e-9) {
          best = c;
          best_t.swap(cand);
        }
        if (o.progress && (k & 255) == 0) {
          o.progress(double(k) / o.max_kicks, "tour local search");
        }
      }
    }
    if (!o.refine || deadline.expired()) break;
    if (!refineEdges(pr, best_t, p, o, r.refined_edges)) break;
  }
  r = finish(r, pr, best_t);
  remap(r, map, bad);
  return r;
}

}  // namespace aerondt::planning
