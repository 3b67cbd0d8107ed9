// A* over a lattice of sphere-free points (26-connected, edges checked lazily
// as swept spheres), then string pulling and vertex relaxation: a route in
// the shortest homotopy class the lattice resolves, which RRTConnect's first
// solutions often miss. Used alongside the OMPL search; the shorter checked
// path wins.
#pragma once

#include "aerondt/core/deadline.hpp"
#include "aerondt/map/collision_checker.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace aerondt::ompl_planner {

class LatticeSearch {
 public:
  LatticeSearch() = default;
  /// Marks the lattice points (spacing step_m, grown until <= max_cells)
  /// where a sphere of radius_m is free. O(cells) sphere checks.
  LatticeSearch(const CollisionChecker& checker, const Eigen::AlignedBox3d& bounds,
                double radius_m, double step_m, std::size_t max_cells = 600'000);

  [[nodiscard]] bool empty() const { return free_.empty(); }
  /// Start and goal must be valid. Empty when no lattice route was found
  /// before the deadline or the expansion limit.
  [[nodiscard]] std::vector<Eigen::Vector3d> plan(const CollisionChecker& checker,
                                                  const Eigen::Vector3d& start,
                                                  const Eigen::Vector3d& goal,
                                                  const Deadline& deadline) const;

 private:
  [[nodiscard]] Eigen::Vector3d centre(std::size_t id) const;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double step_ = 0.2;
  double radius_ = 0.35;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint8_t> free_;
};

/// Greedy string pulling then vertex relaxation toward neighbours' midpoints,
/// every change checked as swept spheres of radius_m.
[[nodiscard]] std::vector<Eigen::Vector3d> shortenPolyline(const CollisionChecker& checker,
                                                           std::vector<Eigen::Vector3d> path,
                                                           double radius_m, int relax_rounds = 4);

}  // namespace aerondt::ompl_planner
