#include "octomap_ingest.hpp"

#include "aerondt/core/error.hpp"
#include "aerondt/core/param_bindings.hpp"

#include "octree_io.hpp"

#include <octomap/OcTree.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace aerondt::octomap_ingest {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

[[noreturn]] void bad(const std::string& param, const std::string& value, const std::string& why) {
  throw ConfigError("MapSource 'octomap_ingest'", 0,
                    "parameter '" + param + "' = " + value + ": " + why);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

struct VoxelCounts {
  double occupied = 0, free = 0;
};
VoxelCounts countVoxels(const octomap::OcTree& t) {
  VoxelCounts c;
  const unsigned depth = t.getTreeDepth();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    const double n = std::pow(8.0, double(depth - it.getDepth()));
    (t.isNodeOccupied(*it) ? c.occupied : c.free) += n;
  }
  return c;
}

Eigen::AlignedBox3d treeBounds(const octomap::OcTree& t) {
  double x0, y0, z0, x1, y1, z1;
  t.getMetricMin(x0, y0, z0);
  t.getMetricMax(x1, y1, z1);
  Eigen::AlignedBox3d b;
  if (t.size() > 0) b.extend(Eigen::Vector3d(x0, y0, z0)).extend(Eigen::Vector3d(x1, y1, z1));
  return b;
}

using C = IngestConfig;

/// "": none; 6 numbers x y z roll pitch yaw (m, rad; R = Rz(yaw) Ry(pitch)
/// Rx(roll)); 16 numbers, a rigid 4x4 row-major; else a file holding either.
Eigen::Matrix4d parseTransform(const std::string& text, int depth = 0) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return T;
  std::string s = text;
  for (char& ch : s) {
    if (ch == ',' || ch == ';' || ch == '[' || ch == ']') ch = ' ';
  }
  std::istringstream in(s);
  std::vector<double> v;
  std::string tok;
  bool numeric = true;
  while (in >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') {
      numeric = false;
      break;
    }
    v.push_back(x);
  }
  if (!numeric) {
    std::ifstream f(text);
    if (depth > 0 || !f) bad("transform", "'" + text + "'", "is neither 6 or 16 numbers nor a readable file");
    std::stringstream body;
    body << f.rdbuf();
    return parseTransform(body.str(), depth + 1);
  }
  for (double x : v) {
    if (!std::isfinite(x)) bad("transform", "'" + text + "'", "holds a non-finite number");
  }
  if (v.size() == 6) {
    if (!(Eigen::Vector3d(v[0], v[1], v[2]).cwiseAbs().maxCoeff() <= 1e7))
      bad("transform", "'" + text + "'", "translation beyond 1e7");
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    T.topLeftCorner<3, 3>() = R;
    T.topRightCorner<3, 1>() = Eigen::Vector3d(v[0], v[1], v[2]);
    return T;
  }
  if (v.size() != 16)
    bad("transform", "'" + text.substr(0, 80) + "'",
        "expected 6 numbers (x y z roll pitch yaw), 16 (a 4x4 matrix) or a file; got " +
            std::to_string(v.size()) + " numbers");
  for (int k = 0; k < 16; ++k) T(k / 4, k % 4) = v[static_cast<std::size_t>(k)];
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0 ||
      !T.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)) ||
      !(T.topRightCorner<3, 1>().cwiseAbs().maxCoeff() <= 1e7))
    bad("transform", "'" + text.substr(0, 80) + "'",
        "the 4x4 matrix is not rigid (orthonormal rotation, last row 0 0 0 1, translation <= 1e7)");
  return T;
}

/// "" or "none": no offset; "auto"; else 3 finite numbers (file units).
void parseOffset(const std::string& text, FrameOptions& f) {
  f.offset_auto = false;
  f.offset.setZero();
  if (text.empty() || text == "none") return;
  if (text == "auto") {
    f.offset_auto = true;
    return;
  }
  std::string s = text;
  for (char& ch : s) {
    if (ch == ',') ch = ' ';
  }
  std::istringstream in(s);
  double x = 0, y = 0, z = 0;
  std::string rest;
  if (!(in >> x >> y >> z) || (in >> rest) || !Eigen::Vector3d(x, y, z).allFinite() ||
      !(Eigen::Vector3d(x, y, z).cwiseAbs().maxCoeff() <= 1e9))
    bad("offset", "'" + text + "'", "expected auto, none or three finite numbers \"X Y Z\" (|X| <= 1e9)");
  f.offset = Eigen::Vector3d(x, y, z);
}

/// Each parameter once: declaration and the field it sets (checks: ingestConfig).
ParamBindings<C> bindings() {
  ParamBindings<C> b;
  b.real("resolution_m", &C::resolution_m, 0.05, "m", "OctoMap voxel edge; must be > 0", 0.0, 10.0)
      .real("max_range_m", &C::max_range_m, -1.0, "m",
            "rays longer than this clear space up to it but mark no endpoint "
            "(octomap's maxrange); < 0: unlimited")
      .vec3("origin", &C::origin, Eigen::Vector3d::Zero(), "m",
            "sensor origin when the file gives none (no vp_x/vp_y/vp_z fields, "
            "zero VIEWPOINT)")
      .choice("origin_mode", &C::origin_mode, "auto",
              "auto: per-point vp fields, else the file's VIEWPOINT, else 'origin'; "
              "given: always 'origin'",
              {{"auto", OriginMode::Auto}, {"given", OriginMode::Given}})
      .real("scale", &C::scale, 1.0, "",
            "multiplies coordinates and origins on reading (0.001: a cloud in mm)", 1e-9, 1e9)
      .text("offset", [](C& c, const std::string& v) { parseOffset(v, c.frame); }, "none",
            "subtracted from the file's coordinates first, in double: X Y Z (file units), "
            "auto (the bounding box's centre, rounded, when a coordinate exceeds 1e5: UTM "
            "clouds) or none; recorded in the map and the targets file")
      .flag("viewpoint_orientation", [](C& c) -> auto& { return c.frame.viewpoint_orientation; },
            true,
            "rotate the cloud by the PCD VIEWPOINT's orientation about its position (not for "
            "clouds with per-point vp fields, which are in the world frame)")
      .choice("up", [](C& c) -> auto& { return c.frame.up; }, "z",
              "the file's axis that points up (after the VIEWPOINT orientation): it becomes the "
              "map's +z, against which the probe's inclination is judged",
              {{"x", UpAxis::PlusX}, {"-x", UpAxis::MinusX}, {"y", UpAxis::PlusY},
               {"-y", UpAxis::MinusY}, {"z", UpAxis::PlusZ}, {"-z", UpAxis::MinusZ}})
      .text("transform", [](C& c, const std::string& v) { c.frame.transform = parseTransform(v); },
            "",
            "rigid transform applied after the up axis: \"x y z roll pitch yaw\" (m, rad), 16 "
            "numbers (4x4 row-major) or a file holding either; empty: none")
      .flag("crop", [](C& c) -> auto& { return c.cleaning.crop; }, false,
            "keep only points inside [crop_min, crop_max]")
      .vec3("crop_min", [](C& c) -> auto& { return c.cleaning.crop_min; },
            Eigen::Vector3d::Constant(-1e3), "m", "crop box corner")
      .vec3("crop_max", [](C& c) -> auto& { return c.cleaning.crop_max; },
            Eigen::Vector3d::Constant(1e3), "m", "crop box corner")
      .real("voxel_m", [](C& c) -> auto& { return c.cleaning.voxel_m; }, 0.0, "m",
            "voxel downsampling edge (per origin); 0: off", 0.0)
      .integer("outlier_k", [](C& c) -> auto& { return c.cleaning.outlier_k; }, 0,
               "neighbours for statistical outlier removal; 0: off", 0, 1000)
      .real("outlier_std", [](C& c) -> auto& { return c.cleaning.outlier_std; }, 1.0, "",
            "outlier threshold: mean neighbour distance beyond this many std devs", 0.0)
      .real("max_extent_m", [](C& c) -> auto& { return c.cleaning.max_extent_m; }, 1e4, "m",
            "reject clouds whose bounding box is larger", 0.0)
      .real("max_abs_coord_m", [](C& c) -> auto& { return c.cleaning.max_abs_coord_m; }, 1e6,
            "m", "reject clouds with a larger coordinate", 0.0)
      .flag("build_octree", &C::build_octree, true,
            "build the OctoMap (false: cleaned cloud only)")
      .choice("insertion", &C::insertion, "fast",
              "fast: parallel, equal to octomap's insertPointCloud; fast_discrete: one "
              "ray per endpoint voxel; stock / stock_discrete: octomap's own",
              {{"fast", Insertion::Fast},
               {"fast_discrete", Insertion::FastDiscrete},
               {"stock", Insertion::Stock},
               {"stock_discrete", Insertion::StockDiscrete}})
      .integer("threads", &C::threads, 2, "threads for ray casting and tree building", 1, 64)
      .text("out_bt", &C::out_bt, "", "also write the OctoMap to this .bt file")
      .real("prob_hit", &C::prob_hit, 0.7, "", "occupancy probability of a hit", 0.5, 1.0)
      .real("prob_miss", &C::prob_miss, 0.4, "", "occupancy probability of a miss", 0.0, 0.5)
      .real("clamp_min", &C::clamp_min, 0.1192, "", "lower clamping probability", 0.0, 1.0)
      .real("clamp_max", &C::clamp_max, 0.971, "", "upper clamping probability", 0.0, 1.0);
  return b;
}

}  // namespace

std::vector<ParamDecl> ingestParams() { return bindings().declarations(); }

IngestConfig ingestConfig(const ParamSet& p) {
  IngestConfig c;
  try {
    c = bindings().read(p);
  } catch (const std::invalid_argument& e) {  // unknown name, wrong type, choice
    throw ConfigError("MapSource 'octomap_ingest'", 0, e.what());
  }
  // Set in code, values skip the declared ranges: checked here.
  if (!(c.resolution_m > 0.0) || !std::isfinite(c.resolution_m))
    bad("resolution_m", num(c.resolution_m), "must be a finite number > 0 m");
  if (c.resolution_m > 10.0) bad("resolution_m", num(c.resolution_m), "must be <= 10 m");
  if (!std::isfinite(c.max_range_m)) bad("max_range_m", num(c.max_range_m), "must be finite");
  if (c.max_range_m == 0.0) c.max_range_m = -1.0;  // 0 would clear nothing: treat as unlimited
  if (!c.origin.allFinite()) bad("origin", "non-finite", "must be finite");
  if (!(c.scale > 0.0) || !std::isfinite(c.scale)) bad("scale", num(c.scale), "must be > 0");
  if (c.cleaning.crop && !(c.cleaning.crop_min.array() < c.cleaning.crop_max.array()).all())
    bad("crop_min", "", "crop_min must be below crop_max on every axis");
  if (!(c.cleaning.voxel_m >= 0.0)) bad("voxel_m", num(c.cleaning.voxel_m), "must be >= 0");
  if (c.cleaning.outlier_k < 0)
    bad("outlier_k", std::to_string(c.cleaning.outlier_k), "must be >= 0");
  if (c.threads < 1 || c.threads > 64)
    bad("threads", std::to_string(c.threads), "must be in [1, 64]");
  if (!(c.prob_hit > 0.5 && c.prob_hit < 1.0))
    bad("prob_hit", num(c.prob_hit), "must be in (0.5, 1)");
  if (!(c.prob_miss > 0.0 && c.prob_miss < 0.5))
    bad("prob_miss", num(c.prob_miss), "must be in (0, 0.5)");
  if (!(c.clamp_min > 0.0 && c.clamp_min < c.clamp_max && c.clamp_max < 1.0))
    bad("clamp_min", num(c.clamp_min), "need 0 < clamp_min < clamp_max < 1");
  return c;
}

MapLoadResult OctomapIngest::load(const std::string& path, const Deadline& deadline,
                                  const ProgressFn& progress_in) {
  const auto t0 = Clock::now();
  MapLoadResult r;
  auto& st = r.stats;
  const ProgressFn progress = progress_in ? progress_in : [](double, const std::string&) {};
  // Past the checks that the file is there and readable, a failure is the
  // content's (InvalidInput) unless said otherwise.
  auto fail = [&](std::string why, StatusCode code = StatusCode::InvalidInput) {
    r.status = Status(code, std::move(why));
    r.map.reset();
    return r;
  };
  auto expired = [&](const char* phase) {
    return fail(
        path + ": deadline expired while " + phase + " (after " + num(secondsSince(t0)) + " s)",
        StatusCode::Timeout);
  };

  try {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (path.empty()) return fail("no map file given");
    if (!fs::exists(path, ec)) return fail(path + ": file does not exist", StatusCode::IoError);
    if (fs::is_directory(path, ec))
      return fail(path + ": is a directory, not a map file", StatusCode::IoError);
    if (fs::file_size(path, ec) == 0 || ec) return fail(path + ": file is empty (0 bytes)");
    if (!std::ifstream(path, std::ios::binary))
      return fail(path + ": cannot be opened for reading", StatusCode::IoError);
    const std::string ext = lower(fs::path(path).extension().string());
    const bool octree_file = ext == ".bt" || ext == ".ot";
    if (!octree_file && ext != ".pcd" && ext != ".ply")
      return fail(path + ": unsupported extension '" + ext + "' (expected .pcd, .ply, .bt or .ot)");

    auto map = std::make_shared<WorldMap>();
    map->source = path;
    progress(0.0, "reading");

    if (octree_file) {
      auto tr = readOctree(path);
      if (!tr.ok) return fail(tr.reason);
      st.emplace_back("read_s", secondsSince(t0));
      const VoxelCounts vc = countVoxels(*tr.tree);
      map->resolution_m = tr.tree->getResolution();
      map->bounds = treeBounds(*tr.tree);
      st.emplace_back("occupied_voxels", vc.occupied);
      st.emplace_back("free_voxels", vc.free);
      st.emplace_back("octree_nodes", double(tr.tree->size()));
      if (!config_.out_bt.empty()) {
        const std::string w = writeOctreeBinary(*tr.tree, config_.out_bt);
        if (!w.empty()) return fail(w, StatusCode::IoError);
      }
      map->octree = std::move(tr.tree);
      st.emplace_back("total_s", secondsSince(t0));
      progress(1.0, "done");
      r.status = Status::success();
      r.map = std::move(map);
      return r;
    }

    CloudReadResult raw = readCloud(path, config_.origin, config_.origin_mode, config_.frame);
    if (!raw.ok) return fail(raw.reason);
    st.emplace_back("points_in", double(raw.points_in));
    map->source_offset = raw.offset;
    map->T_map_source = raw.T_map_source;
    if (config_.scale != 1.0) {
      map->T_map_source.topRows<3>() *= config_.scale;
    }
    st.emplace_back("offset_x", raw.offset.x());
    st.emplace_back("offset_y", raw.offset.y());
    st.emplace_back("offset_z", raw.offset.z());
    if (config_.scale != 1.0) {
      const auto k = static_cast<float>(config_.scale);
      for (auto& q : raw.cloud.points) q *= k;
      for (auto& q : raw.cloud.origins) q *= k;
    }
    st.emplace_back("read_s", secondsSince(t0));
    if (deadline.expired()) return expired("reading");
    progress(0.05, "cleaning");

    const auto t_clean = Clock::now();
    CleaningResult cr = cleanCloud(raw.cloud, config_.cleaning, path);
    st.emplace_back("dropped_nonfinite", double(cr.stats.dropped_nonfinite));
    st.emplace_back("dropped_crop", double(cr.stats.dropped_crop));
    st.emplace_back("merged_voxel", double(cr.stats.merged_voxel));
    st.emplace_back("dropped_outlier", double(cr.stats.dropped_outlier));
    if (!cr.ok) return fail(cr.reason);
    st.emplace_back("points_kept", double(cr.stats.kept));
    st.emplace_back("origins", double(raw.cloud.origins.size()));
    st.emplace_back("clean_s", secondsSince(t_clean));
    if (deadline.expired()) return expired("cleaning");
    map->cloud = std::move(raw.cloud);
    map->resolution_m = config_.resolution_m;

    Eigen::AlignedBox3d cloud_box;
    for (const auto& p : map->cloud.points) cloud_box.extend(p.cast<double>());
    for (const auto& o : map->cloud.origins) cloud_box.extend(o.cast<double>());
    map->bounds = cloud_box;

    if (config_.build_octree) {
      const auto t_ins = Clock::now();
      auto tree = std::make_shared<octomap::OcTree>(config_.resolution_m);
      tree->setProbHit(config_.prob_hit);
      tree->setProbMiss(config_.prob_miss);
      tree->setClampingThresMin(config_.clamp_min);
      tree->setClampingThresMax(config_.clamp_max);
      const ProgressFn sub = [&](double f, const std::string& phase) {
        progress(0.1 + 0.85 * f, phase);
      };
      std::size_t out_of_range = 0;
      if (config_.insertion == Insertion::Fast || config_.insertion == Insertion::FastDiscrete) {
        InsertionOptions io;
        io.max_range_m = config_.max_range_m;
        io.threads = config_.threads;
        io.mode = config_.insertion == Insertion::Fast ? RayMode::Exact : RayMode::Discrete;
        const InsertionStats is = insertCloud(*tree, map->cloud, io, deadline, sub);
        if (!is.completed) return expired("building the octree");
        out_of_range = is.out_of_bounds;
        st.emplace_back("rays", double(is.rays));
      } else {
        sub(0.0, "octomap insertPointCloud");
        insertCloudStock(*tree, map->cloud, config_.max_range_m,
                         config_.insertion == Insertion::StockDiscrete,
                         config_.insertion == Insertion::StockDiscrete);
      }
      st.emplace_back("out_of_octree_range", double(out_of_range));
      st.emplace_back("insert_s", secondsSince(t_ins));
      if (tree->size() == 0 || out_of_range * 2 > map->cloud.size()) {
        std::ostringstream why;
        why << path << ": " << out_of_range << " of " << map->cloud.size()
            << " points lie outside the octree's range of +-" << tree->getResolution() * 32768.0
            << " m at " << config_.resolution_m << " m resolution (cloud bounds "
            << cloud_box.min().transpose() << " - " << cloud_box.max().transpose()
            << " m); "
            << (cloud_box.min().cwiseAbs().cwiseMax(cloud_box.max().cwiseAbs()).maxCoeff() >
                        0.25 * tree->getResolution() * 32768.0 &&
                    cloud_box.sizes().maxCoeff() < tree->getResolution() * 32768.0
                    ? "the cloud is small but far from 0 (georeferenced?): set offset=auto"
                    : "if the cloud is in millimetres, set scale=0.001");
        return fail(why.str());
      }
      const VoxelCounts vc = countVoxels(*tree);
      st.emplace_back("occupied_voxels", vc.occupied);
      st.emplace_back("free_voxels", vc.free);
      st.emplace_back("octree_nodes", double(tree->size()));
      map->bounds = treeBounds(*tree).extend(cloud_box);
      if (!config_.out_bt.empty()) {
        progress(0.96, "writing " + config_.out_bt);
        const auto t_write = Clock::now();
        const std::string w = writeOctreeBinary(*tree, config_.out_bt);
        if (!w.empty()) return fail(w, StatusCode::IoError);
        st.emplace_back("write_s", secondsSince(t_write));
      }
      map->octree = std::move(tree);
    }
    st.emplace_back("total_s", secondsSince(t0));
    progress(1.0, "done");
    r.status = Status::success();
    r.map = std::move(map);
    return r;
  } catch (const std::bad_alloc&) {
    return fail(path + ": out of memory while loading (is the cloud or resolution absurd?)");
  } catch (const std::exception& e) {
    return fail(path + ": loading failed: " + e.what(), StatusCode::Internal);
  }
}

}  // namespace aerondt::octomap_ingest
