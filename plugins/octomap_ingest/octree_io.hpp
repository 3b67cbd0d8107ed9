// OctoMap files: reading .bt (binary, max-likelihood) and .ot (full
// probabilities) as maps, and writing the built map as .bt for octovis.
#pragma once

#include <memory>
#include <string>

namespace octomap {
class OcTree;
}

namespace aerondt::octomap_ingest {

struct OctreeReadResult {
  bool ok = false;
  std::string reason;  ///< names the file and the cause when !ok
  std::shared_ptr<octomap::OcTree> tree;
};

/// Reads an OcTree from .bt or .ot. Never throws.
[[nodiscard]] OctreeReadResult readOctree(const std::string& path);

/// Writes `tree` as .bt (max-likelihood state of each node; `tree` is unchanged).
/// Returns "" on success, else the reason naming the file.
[[nodiscard]] std::string writeOctreeBinary(const octomap::OcTree& tree, const std::string& path);

}  // namespace aerondt::octomap_ingest
