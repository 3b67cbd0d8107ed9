// Survey ordering: the order to visit inspection targets that minimizes the
// total flight, from an optional start pose to an optional end (home) pose.
// Exact (Held-Karp dynamic programming) for small sets; otherwise nearest
// neighbour, then 2-opt and Or-opt local search iterated with double-bridge
// kicks until the deadline or the iteration budget. Costs start as
// straight-line distances (lower bounds on any flight) and, given a cost
// callback (e.g. planned path lengths), the edges the tour actually uses are
// refined and the tour re-optimized until it uses only refined edges.
//
//   planning::TourOptions o; o.start = pose.position; o.end = home;
//   auto r = planning::orderTour(points, o, Deadline::in(0.1));
//   for (std::size_t i : r.order) visit(points[i]);
#pragma once

#include "aerondt/core/deadline.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace aerondt::planning {

/// Flight cost between two positions, >= their distance; nullopt when no
/// path exists (the edge is then avoided if at all possible).
using PathCostFn =
    std::function<std::optional<double>(const Eigen::Vector3d& from, const Eigen::Vector3d& to)>;

struct TourOptions {
  std::optional<Eigen::Vector3d> start;  ///< fixed first position (the vehicle)
  std::optional<Eigen::Vector3d> end;    ///< fixed last position (home)
  std::size_t exact_max_n = 12;          ///< Held-Karp up to this many targets
  /// Iterated local search rounds after the first local optimum (also
  /// bounded by the deadline). Results are deterministic for a given seed
  /// when the deadline does not cut them short.
  int max_kicks = 4000;
  std::uint32_t seed = 1;
  PathCostFn refine;          ///< optional: refines the edges the tour uses
  int max_refine_rounds = 8;
  ProgressFn progress;        ///< may be empty
};

enum class TourMethod { Trivial, Exact, NearestNeighbour, LocalSearch };
[[nodiscard]] const char* toString(TourMethod m);

struct TourResult {
  std::vector<std::size_t> order;  ///< indices into the points, visiting order
  double length_m = 0.0;           ///< total cost, start and end legs included
  double nearest_neighbour_length_m = 0.0;  ///< the NN tour's cost, for comparison
  TourMethod method = TourMethod::Trivial;
  bool deadline_hit = false;       ///< optimization stopped by the deadline
  int kicks = 0;                   ///< local search rounds run
  int refined_edges = 0;           ///< cost callback calls
  std::string reason;              ///< non-empty when something was skipped
};

/// Best order found. Non-finite points are put last in input order (and
/// named in `reason`). Never throws.
[[nodiscard]] TourResult orderTour(const std::vector<Eigen::Vector3d>& points,
                                   const TourOptions& options = {},
                                   const Deadline& deadline = Deadline::never());

/// Greedy nearest neighbour from the start (or from the first point).
[[nodiscard]] TourResult nearestNeighbourTour(const std::vector<Eigen::Vector3d>& points,
                                              const TourOptions& options = {});

/// Optimal by Held-Karp, O(2^n n^2): n <= 16 (else empty order and a reason).
[[nodiscard]] TourResult exactTour(const std::vector<Eigen::Vector3d>& points,
                                   const TourOptions& options = {});

/// Straight-line cost of visiting `order` with the options' start and end.
[[nodiscard]] double tourLength(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<std::size_t>& order,
                                const TourOptions& options = {});

}  // namespace aerondt::planning
