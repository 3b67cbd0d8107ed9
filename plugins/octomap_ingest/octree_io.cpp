#include "octree_io.hpp"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <exception>
#include <filesystem>
#include <fstream>

namespace aerondt::octomap_ingest {

OctreeReadResult readOctree(const std::string& path) {
  OctreeReadResult r;
  const std::string ext = std::filesystem::path(path).extension().string();
  try {
    if (ext == ".bt") {
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        r.reason = path + ": cannot be opened";
        return r;
      }
      auto tree = std::make_shared<octomap::OcTree>(0.1);
      if (!tree->readBinary(in)) {
        r.reason = path + ": not a valid OctoMap binary (.bt) file (bad header or truncated)";
        return r;
      }
      r.tree = std::move(tree);
    } else if (ext == ".ot") {
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        r.reason = path + ": cannot be opened";
        return r;
      }
      std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
      if (!any) {
        r.reason = path + ": not a valid OctoMap (.ot) file (bad header or truncated)";
        return r;
      }
      auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
      if (tree == nullptr) {
        r.reason = path + ": holds a " + any->getTreeType() + ", only OcTree maps are supported";
        return r;
      }
      any.release();
      r.tree.reset(tree);
    } else {
      r.reason = path + ": not an OctoMap file (.bt or .ot)";
      return r;
    }
  } catch (const std::exception& e) {
    r.reason = path + ": reading the OctoMap failed: " + e.what();
    r.tree.reset();
    return r;
  }
  if (r.tree->size() == 0) {
    r.reason = path + ": the OctoMap is empty";
    r.tree.reset();
    return r;
  }
  r.ok = true;
  return r;
}

std::string writeOctreeBinary(const octomap::OcTree& tree, const std::string& path) {
  try {
    const auto dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
      return path + ": cannot write: directory " + dir.string() + " does not exist";
    // writeBinaryConst: the tree as it is, each node's max-likelihood state;
    // no copy (writeBinary would threshold and prune the tree it is given)
    std::ofstream out(path, std::ios::binary);
    if (!out) return path + ": cannot be opened for writing";
    if (!tree.writeBinaryConst(out) || !out.flush()) return path + ": writing failed (disk full?)";
  } catch (const std::exception& e) {
    return path + ": writing failed: " + e.what();
  }
  return "";
}

}  // namespace aerondt::octomap_ingest
