// MapSource "octomap_ingest": a scan file (.pcd, .ply) or an OctoMap (.bt,
// .ot) -> a WorldMap with the cleaned cloud, its sensor origins and an OcTree
// with free space ray-cast from those origins (fast_insertion.hpp). Every bad
// input is a MapLoadResult whose status names the file; nothing throws from
// load().
#pragma once

#include "aerondt/core/params.hpp"
#include "aerondt/interfaces/map_source.hpp"

#include "cleaning.hpp"
#include "cloud_io.hpp"
#include "fast_insertion.hpp"

#include <string>
#include <vector>

namespace aerondt::octomap_ingest {

/// How the OcTree is built (the stock modes are octomap's own, for comparison).
enum class Insertion { Fast, FastDiscrete, Stock, StockDiscrete };

struct IngestConfig {
  double resolution_m = 0.05;
  double max_range_m = -1.0;
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  double scale = 1.0;  ///< applied to coordinates and origins on reading
  FrameOptions frame;  ///< offset, VIEWPOINT orientation, up axis, transform (before scale)
  OriginMode origin_mode = OriginMode::Auto;
  CleaningOptions cleaning;
  bool build_octree = true;
  Insertion insertion = Insertion::Fast;
  unsigned threads = 2;
  std::string out_bt;
  double prob_hit = 0.7, prob_miss = 0.4, clamp_min = 0.1192, clamp_max = 0.971;
};

/// The declared parameters of the component.
[[nodiscard]] std::vector<ParamDecl> ingestParams();
/// Validated configuration from params; throws ConfigError naming the parameter.
[[nodiscard]] IngestConfig ingestConfig(const ParamSet& params);

class OctomapIngest final : public MapSource {
 public:
  explicit OctomapIngest(IngestConfig config) : config_(std::move(config)) {}
  explicit OctomapIngest(const ParamSet& params) : config_(ingestConfig(params)) {}

  [[nodiscard]] MapLoadResult load(const std::string& path, const Deadline& deadline,
                                   const ProgressFn& progress) override;
  [[nodiscard]] const IngestConfig& config() const { return config_; }

 private:
  IngestConfig config_;
};

}  // namespace aerondt::octomap_ingest
