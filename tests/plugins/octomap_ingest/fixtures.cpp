#include "fixtures.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <fstream>
#include <random>
#include <stdexcept>

namespace aerondt::test {

TempDir::TempDir() {
  static int counter = 0;
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() /
          ("aerondt_map_test_" + std::to_string(rd()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(path_);
}
TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

namespace {
template <class Cloud>
void write(const std::string& path, const Cloud& c, PcdEncoding e) {
  pcl::PCDWriter w;
  int rc = 0;
  switch (e) {
    case PcdEncoding::Ascii: rc = w.writeASCII(path, c); break;
    case PcdEncoding::Binary: rc = w.writeBinary(path, c); break;
    case PcdEncoding::BinaryCompressed: rc = w.writeBinaryCompressed(path, c); break;
  }
  if (rc != 0) throw std::runtime_error("fixture: cannot write " + path);
}
}  // namespace

void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points,
              PcdEncoding encoding, const Eigen::Vector3f& viewpoint, bool is_dense) {
  pcl::PointCloud<pcl::PointXYZ> c;
  for (const auto& p : points) c.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  c.is_dense = is_dense;
  c.sensor_origin_ = Eigen::Vector4f(viewpoint.x(), viewpoint.y(), viewpoint.z(), 0.0f);
  write(path, c, encoding);
}

void writePcdWithViewpoints(const std::string& path, const PointCloud& cloud,
                            PcdEncoding encoding) {
  pcl::PointCloud<pcl::PointWithViewpoint> c;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    const auto o = cloud.originOf(i);
    c.push_back(pcl::PointWithViewpoint(p.x(), p.y(), p.z(), o.x(), o.y(), o.z()));
  }
  write(path, c, encoding);
}

void writePly(const std::string& path, const std::vector<Eigen::Vector3f>& points, bool binary) {
  pcl::PointCloud<pcl::PointXYZ> c;
  for (const auto& p : points) c.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::PLYWriter w;
  if (w.write(path, c, binary) != 0) throw std::runtime_error("fixture: cannot write " + path);
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void truncateFile(const std::string& path, double fraction) {
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, static_cast<std::uintmax_t>(double(size) * fraction));
}

std::vector<Eigen::Vector3f> smallRoomPoints(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const float a = u(rng), b = u(rng);
    switch (i % 3) {
      case 0: pts.emplace_back(2.0f, a, b * 0.5f); break;   // wall x = 2
      case 1: pts.emplace_back(a, -2.0f, b * 0.5f); break;  // wall y = -2
      default: pts.emplace_back(a, b, -1.0f); break;        // floor z = -1
    }
  }
  return pts;
}

}  // namespace aerondt::test
