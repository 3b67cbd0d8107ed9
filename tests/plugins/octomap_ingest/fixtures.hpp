// Test fixtures for map ingestion: clouds written to a temporary directory
// in every format PCL writes (PCL stays in fixtures.cpp), and corrupt files.
#pragma once

#include "aerondt/map/world_map.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace aerondt::test {

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

/// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// x y z cloud; `viewpoint` goes to the VIEWPOINT header; `is_dense` is
/// written as claimed, whatever the points hold.
void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points,
              PcdEncoding encoding, const Eigen::Vector3f& viewpoint = Eigen::Vector3f::Zero(),
              bool is_dense = true);
/// pcl::PointWithViewpoint cloud (x y z vp_x vp_y vp_z), as `aerondt sim scan` writes.
void writePcdWithViewpoints(const std::string& path, const PointCloud& cloud, PcdEncoding encoding);
void writePly(const std::string& path, const std::vector<Eigen::Vector3f>& points, bool binary);
/// Writes raw bytes.
void writeText(const std::string& path, const std::string& text);
/// Cuts the file to `fraction` of its size.
void truncateFile(const std::string& path, double fraction);

/// Points on a few planes around the origin (a small room), deterministic.
[[nodiscard]] std::vector<Eigen::Vector3f> smallRoomPoints(std::size_t n, unsigned seed);

}  // namespace aerondt::test
