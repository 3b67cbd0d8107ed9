// The standoff and corridor checks behind one small interface, so the backend
// can be switched: aerondt::CollisionChecker (FCL against the OctoMap, the
// default), a plain OctoMap voxel walk, or the point cloud alone (maps
// without an OctoMap).
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/map/world_map.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>

namespace aerondt::target_extractor {

class SurfaceAnalysis;

class FreeSpace {
 public:
  virtual ~FreeSpace() = default;
  [[nodiscard]] virtual bool sphereFree(const Eigen::Vector3d& p, double radius_m) const = 0;
  [[nodiscard]] virtual bool capsuleFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         double radius_m) const = 0;
  [[nodiscard]] virtual const char* name() const = 0;

  /// backend: "auto" (fcl if the map has an OctoMap, else cloud), "fcl",
  /// "octree" or "cloud" (anything else is a broken precondition). InvalidInput
  /// if the backend needs an OctoMap the map does not have, Unavailable for
  /// "fcl" in a build without the CollisionChecker. `surface` must outlive the result.
  [[nodiscard]] static Result<std::unique_ptr<FreeSpace>> make(const WorldMap& map,
                                                               const std::string& backend,
                                                               bool unknown_is_occupied,
                                                               const SurfaceAnalysis& surface);
};

}  // namespace aerondt::target_extractor
