// Connected components of the free space a sphere can move in, on a lattice
// over the map: lets the planner answer "no path exists" at once instead of
// searching until its time budget runs out. The lattice over-approximates
// the free space (a cell is free when a sphere shrunk by the cell's
// half-diagonal fits at its centre, 26-connectivity), so two points in
// different components are certainly not connected; the converse is left to
// the search.
#pragma once

#include "aerondt/map/collision_checker.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace aerondt::ompl_planner {

class FreeSpaceComponents {
 public:
  FreeSpaceComponents() = default;
  /// `step_m` lattice spacing; grown until the lattice has <= max_cells.
  FreeSpaceComponents(const CollisionChecker& checker, const Eigen::AlignedBox3d& bounds,
                      double radius_m, double step_m, std::size_t max_cells = 2'000'000);

  [[nodiscard]] bool empty() const { return labels_.empty(); }
  /// Component of the cell containing p; 0 = blocked or outside.
  [[nodiscard]] std::uint32_t label(const Eigen::Vector3d& p) const;
  [[nodiscard]] double step_m() const { return step_; }

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double step_ = 0.1;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint32_t> labels_;
};

}  // namespace aerondt::ompl_planner
