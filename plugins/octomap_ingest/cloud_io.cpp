// The only translation unit of this plugin that reads files with PCL.
#include "cloud_io.hpp"

#include "pcd_header.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <tuple>

namespace aerondt::octomap_ingest {
namespace {

/// Restores PCL's console verbosity on scope exit (PCL prints its own errors;
/// ours carry the file and the cause instead).
class QuietPcl {
 public:
  QuietPcl() : saved_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(saved_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL saved_;
};

/// Reads one scalar field of every point as float, whatever its stored type.
class FieldReader {
 public:
  FieldReader(const pcl::PCLPointCloud2& c, const std::string& name) : c_(c) {
    for (const auto& f : c.fields) {
      if (f.name == name) {
        field_ = &f;
        break;
      }
    }
  }
  [[nodiscard]] bool present() const { return field_ != nullptr; }
  [[nodiscard]] float at(std::size_t i) const {
    const std::uint8_t* p = c_.data.data() + i * c_.point_step + field_->offset;
    switch (field_->datatype) {
      case pcl::PCLPointField::FLOAT32: return load<float>(p);
      case pcl::PCLPointField::FLOAT64: return static_cast<float>(load<double>(p));
      case pcl::PCLPointField::INT8: return load<std::int8_t>(p);
      case pcl::PCLPointField::UINT8: return load<std::uint8_t>(p);
      case pcl::PCLPointField::INT16: return load<std::int16_t>(p);
      case pcl::PCLPointField::UINT16: return load<std::uint16_t>(p);
      case pcl::PCLPointField::INT32: return static_cast<float>(load<std::int32_t>(p));
      case pcl::PCLPointField::UINT32: return static_cast<float>(load<std::uint32_t>(p));
      default: return std::numeric_limits<float>::quiet_NaN();
    }
  }

 private:
  template <class T>
  static float load(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<float>(v);
  }
  const pcl::PCLPointCloud2& c_;
  const pcl::PCLPointField* field_ = nullptr;
};

CloudReadResult fail(const std::string& path, const std::string& why) {
  CloudReadResult r;
  r.reason = path + ": " + why;
  return r;
}

bool fieldFits(const pcl::PCLPointCloud2& c, const std::string& name) {
  for (const auto& f : c.fields) {
    if (f.name != name) continue;
    const std::size_t sz = pcl::getFieldSize(f.datatype);
    return sz != 0 && f.offset + sz <= c.point_step;
  }
  return true;
}

}  // namespace

CloudReadResult readCloud(const std::string& path, const Eigen::Vector3f& origin, OriginMode mode) {
  const std::string ext = std::filesystem::path(path).extension().string();
  const bool is_pcd = ext == ".pcd" || ext == ".PCD";
  const bool is_ply = ext == ".ply" || ext == ".PLY";
  if (!is_pcd && !is_ply) return fail(path, "not a .pcd or .ply file");

  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f viewpoint = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  try {
    if (is_pcd) {
      const PcdCheck check = checkPcd(path);
      if (!check.ok) return fail(path, "PCD file " + check.reason);
    }
    QuietPcl quiet;
    int version = 0;
    int rc = 0;
    if (is_pcd) {
      pcl::PCDReader reader;
      rc = reader.read(path, blob, viewpoint, orientation, version);
    } else {
      pcl::PLYReader reader;
      rc = reader.read(path, blob, viewpoint, orientation, version);
    }
    if (rc < 0)
      return fail(path, std::string(is_pcd ? "PCD" : "PLY") +
                            " file could not be parsed by PCL (malformed, truncated or corrupt)");
  } catch (const std::bad_alloc&) {
    return fail(path, "its header declares more data than fits in memory (corrupt)");
  } catch (const std::exception& e) {
    return fail(path, std::string("PCL failed to read it: ") + e.what());
  }

  const std::size_t n = std::size_t(blob.width) * blob.height;
  if (n == 0) return fail(path, "is empty: the cloud has 0 points");
  if (blob.point_step == 0 || blob.data.size() < n * blob.point_step)
    return fail(path, "is truncated: " + std::to_string(n) + " points declared but only " +
                          std::to_string(blob.data.size()) + " bytes of point data read");
  for (const char* f : {"x", "y", "z", "vp_x", "vp_y", "vp_z"}) {
    if (!fieldFits(blob, f))
      return fail(path, std::string("is corrupt: field '") + f + "' lies outside the point record");
  }
  const FieldReader x(blob, "x"), y(blob, "y"), z(blob, "z");
  if (!x.present() || !y.present() || !z.present()) return fail(path, "has no x y z fields");
  const FieldReader vx(blob, "vp_x"), vy(blob, "vp_y"), vz(blob, "vp_z");

  CloudReadResult r;
  r.ok = true;
  r.points_in = n;
  PointCloud& c = r.cloud;
  c.points.resize(n);
  for (std::size_t i = 0; i < n; ++i) c.points[i] = Eigen::Vector3f(x.at(i), y.at(i), z.at(i));

  const bool per_point = mode == OriginMode::Auto && vx.present() && vy.present() && vz.present();
  const Eigen::Vector3f vp = viewpoint.head<3>();
  if (per_point) {
    // deduplicate the viewpoints: one origin per scan position
    r.origin_source = "vp fields";
    std::map<std::tuple<float, float, float>, std::uint32_t> ids;
    c.origin_index.resize(n);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3f o(vx.at(i), vy.at(i), vz.at(i));
      if (!o.allFinite()) {  // an unknown origin makes the point unusable
        c.points[i] = Eigen::Vector3f::Constant(nan);
        c.origin_index[i] = 0;
        continue;
      }
      auto [it, inserted] =
          ids.try_emplace({o.x(), o.y(), o.z()}, static_cast<std::uint32_t>(c.origins.size()));
      if (inserted) c.origins.push_back(o);
      c.origin_index[i] = it->second;
    }
    if (c.origins.empty()) c.origins.push_back(origin);
  } else if (mode == OriginMode::Auto && vp.allFinite() && vp.squaredNorm() > 0.0f) {
    r.origin_source = "VIEWPOINT";
    c.origins.push_back(vp);
  } else {
    r.origin_source = "given";
    c.origins.push_back(origin);
  }
  return r;
}

}  // namespace aerondt::octomap_ingest
