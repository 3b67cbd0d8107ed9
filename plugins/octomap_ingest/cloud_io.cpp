// The only translation unit of this plugin that reads files with PCL.
#include "cloud_io.hpp"

#include "pcd_header.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <Eigen/Geometry>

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
  [[nodiscard]] float at(std::size_t i) const { return static_cast<float>(atDouble(i)); }
  /// Full precision (a FLOAT64 field keeps it until the offset is taken off).
  [[nodiscard]] double atDouble(std::size_t i) const {
    const std::uint8_t* p = c_.data.data() + i * c_.point_step + field_->offset;
    switch (field_->datatype) {
      case pcl::PCLPointField::FLOAT32: return load<float>(p);
      case pcl::PCLPointField::FLOAT64: return load<double>(p);
      case pcl::PCLPointField::INT8: return load<std::int8_t>(p);
      case pcl::PCLPointField::UINT8: return load<std::uint8_t>(p);
      case pcl::PCLPointField::INT16: return load<std::int16_t>(p);
      case pcl::PCLPointField::UINT16: return load<std::uint16_t>(p);
      case pcl::PCLPointField::INT32: return static_cast<float>(load<std::int32_t>(p));
      case pcl::PCLPointField::UINT32: return static_cast<float>(load<std::uint32_t>(p));
      default: return std::numeric_limits<double>::quiet_NaN();
    }
  }

 private:
  template <class T>
  static double load(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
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

Eigen::Matrix3d upRotation(UpAxis up) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  constexpr double kHalfPi = 1.57079632679489661923;
  switch (up) {
    case UpAxis::PlusX: return AngleAxisd(-kHalfPi, Vector3d::UnitY()).toRotationMatrix();  // x -> z
    case UpAxis::MinusX: return AngleAxisd(kHalfPi, Vector3d::UnitY()).toRotationMatrix();
    case UpAxis::PlusY: return AngleAxisd(kHalfPi, Vector3d::UnitX()).toRotationMatrix();  // y -> z
    case UpAxis::MinusY: return AngleAxisd(-kHalfPi, Vector3d::UnitX()).toRotationMatrix();
    case UpAxis::MinusZ: return AngleAxisd(2 * kHalfPi, Vector3d::UnitX()).toRotationMatrix();
    case UpAxis::PlusZ: break;
  }
  return Eigen::Matrix3d::Identity();
}

CloudReadResult readCloud(const std::string& path, const Eigen::Vector3f& origin, OriginMode mode,
                          const FrameOptions& frame) {
  const std::string ext = std::filesystem::path(path).extension().string();
  const bool is_pcd = ext == ".pcd" || ext == ".PCD";
  const bool is_ply = ext == ".ply" || ext == ".PLY";
  if (!is_pcd && !is_ply) return fail(path, "not a .pcd or .ply file");

  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f viewpoint = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  PcdCheck check;
  try {
    if (is_pcd) {
      check = checkPcd(path);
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

  // The VIEWPOINT as the file writes it: our own parse for PCD (PCL's of a
  // NaN differs from run to run; checkPcd rejected those), PCL's for PLY.
  Eigen::Vector3d vp_pos = viewpoint.head<3>().cast<double>();
  Eigen::Quaterniond vp_q = orientation.cast<double>();
  if (is_pcd) {
    const auto& v = check.header.viewpoint;
    vp_pos = Eigen::Vector3d(v[0], v[1], v[2]);
    vp_q = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
  }
  if (!vp_pos.allFinite() || !vp_q.coeffs().allFinite() || !(vp_q.norm() > 1e-6))
    return fail(path, "its viewpoint (position or orientation) is not finite");
  vp_q.normalize();
  const bool has_vp_fields = vx.present() && vy.present() && vz.present();
  const bool per_point = mode == OriginMode::Auto && has_vp_fields;

  CloudReadResult r;
  r.ok = true;
  r.points_in = n;
  // The frame: offset first (double), then the viewpoint's rotation about its
  // position, the up axis and the user's transform.
  Eigen::Vector3d offset = frame.offset;
  if (frame.offset_auto) {
    Eigen::AlignedBox3d box;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d p(x.atDouble(i), y.atDouble(i), z.atDouble(i));
      if (p.allFinite()) box.extend(p);
    }
    offset.setZero();
    if (!box.isEmpty() && box.min().cwiseAbs().cwiseMax(box.max().cwiseAbs()).maxCoeff() > kAutoOffsetBeyond)
      offset = box.center().array().round().matrix();
  }
  Eigen::Affine3d A = Eigen::Affine3d::Identity();
  if (frame.viewpoint_orientation && !has_vp_fields && !vp_q.isApprox(Eigen::Quaterniond::Identity())) {
    const Eigen::Vector3d t = vp_pos - offset;
    A = Eigen::Translation3d(t) * vp_q * Eigen::Translation3d(-t);
  }
  A = Eigen::Affine3d(frame.transform) * Eigen::Affine3d(upRotation(frame.up)) * A;
  r.offset = offset;
  r.T_map_source = A.matrix();
  const bool identity = A.matrix().isIdentity(0.0);
  auto toMap = [&](const Eigen::Vector3d& p_file) -> Eigen::Vector3f {
    return (identity ? Eigen::Vector3d(p_file - offset) : Eigen::Vector3d(A * (p_file - offset))).cast<float>();
  };
  PointCloud& c = r.cloud;
  c.points.resize(n);
  for (std::size_t i = 0; i < n; ++i) c.points[i] = toMap({x.atDouble(i), y.atDouble(i), z.atDouble(i)});

  const Eigen::Vector3f vp = toMap(vp_pos);
  const bool vp_given = vp_pos.squaredNorm() > 0.0;
  if (per_point) {
    // deduplicate the viewpoints: one origin per scan position
    r.origin_source = "vp fields";
    std::map<std::tuple<float, float, float>, std::uint32_t> ids;
    c.origin_index.resize(n);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d o_file(vx.atDouble(i), vy.atDouble(i), vz.atDouble(i));
      const Eigen::Vector3f o = o_file.allFinite() ? toMap(o_file) : Eigen::Vector3f::Constant(nan);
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
  } else if (mode == OriginMode::Auto && vp.allFinite() && vp_given) {
    r.origin_source = "VIEWPOINT";
    c.origins.push_back(vp);
  } else {
    r.origin_source = "given";
    c.origins.push_back(origin);
  }
  return r;
}

}  // namespace aerondt::octomap_ingest
