// `aerondt map SCAN --resolution 0.05 --out map.bt`: builds the OctoMap of a
// scan (or converts an OctoMap) through the MapSource "octomap_ingest" from
// the plugin registry, with a progress bar and a summary of what was kept,
// dropped and built.
#include "aerondt/core/deadline.hpp"
#include "aerondt/interfaces/map_source.hpp"
#include "aerondt/plugin/registry.hpp"
#include "cli_common.hpp"
#include "subcommand.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct MapArgs {
  std::string scan;
  std::string out;
  std::string source = "octomap_ingest";
  double resolution_m = 0.05;
  double max_range_m = -1.0;
  double voxel_m = 0.0;
  double scale = 1.0;
  std::string crop;
  std::string origin;
  std::string origin_mode = "auto";
  std::string up;
  std::string transform;
  std::string offset;
  int outlier_k = 0;
  double outlier_std = 1.0;
  int threads = 2;
  std::string insertion = "fast";
  double timeout_s = 600.0;
  std::vector<std::string> params;  ///< extra name=value
};

std::vector<double> numbers(const std::string& text, std::size_t n, const char* option) {
  std::string s = text;
  for (char& c : s) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(s);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  if (v.size() != n || !in.eof()) {
    throw std::invalid_argument(fmt::format("{} '{}': expected {} numbers", option, text, n));
  }
  return v;
}

std::string human(double v) {
  if (v >= 1e6) return fmt::format("{:.2f}M", v / 1e6);
  if (v >= 1e4) return fmt::format("{:.1f}k", v / 1e3);
  return fmt::format("{:.0f}", v);
}

int runMap(const MapArgs& a) {
  namespace fs = std::filesystem;
  if (a.out.size() < 4 || fs::path(a.out).extension() != ".bt") {
    throw std::invalid_argument("--out '" + a.out + "': expected a file name ending in .bt");
  }
  auto& h = aerondt::cli::host();
  aerondt::cli::warnRejected(h);
  const auto& reg = h.registry();
  const aerondt::plugin::ComponentInfo* info = reg.find<aerondt::MapSource>(a.source);
  if (info == nullptr) {
    // create() throws the registry's message listing what is available
    (void)reg.create<aerondt::MapSource>(a.source, {});
  }

  aerondt::ParamSet p;
  auto set = [&](const std::string& name, const std::string& value) {
    try {
      p.setFromText(info->params, name, value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("MapSource '{}': {}", a.source, e.what()));
    }
  };
  auto has = [&](const char* name) {
    for (const auto& d : info->params) {
      if (d.name == name) return true;
    }
    return false;
  };
  set("resolution_m", fmt::format("{}", a.resolution_m));
  if (a.max_range_m > 0) set("max_range_m", fmt::format("{}", a.max_range_m));
  if (a.voxel_m > 0) set("voxel_m", fmt::format("{}", a.voxel_m));
  if (a.scale != 1.0) set("scale", fmt::format("{}", a.scale));
  if (!a.crop.empty()) {
    const auto c = numbers(a.crop, 6, "--crop");
    set("crop", "true");
    set("crop_min", fmt::format("{} {} {}", c[0], c[1], c[2]));
    set("crop_max", fmt::format("{} {} {}", c[3], c[4], c[5]));
  }
  if (!a.origin.empty()) {
    const auto o = numbers(a.origin, 3, "--origin");
    set("origin", fmt::format("{} {} {}", o[0], o[1], o[2]));
  }
  if (has("origin_mode")) set("origin_mode", a.origin_mode);
  if (!a.up.empty()) set("up", a.up);
  if (!a.transform.empty()) set("transform", a.transform);
  if (!a.offset.empty()) set("offset", a.offset);
  if (a.outlier_k > 0) {
    set("outlier_k", std::to_string(a.outlier_k));
    set("outlier_std", fmt::format("{}", a.outlier_std));
  }
  if (has("threads")) set("threads", std::to_string(a.threads));
  if (has("insertion")) set("insertion", a.insertion);
  for (const auto& kv : a.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument("--param '" + kv + "': expected name=value");
    }
    set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  set("out_bt", a.out);

  auto source = reg.create<aerondt::MapSource>(a.source, p);
  source->activate(aerondt::ComponentContext{});
  aerondt::cli::ProgressBar bar("map");
  const aerondt::MapLoadResult r = source->load(a.scan, aerondt::Deadline::in(a.timeout_s), bar);
  bar.finish();
  source->deactivate();

  std::map<std::string, double> s(r.stats.begin(), r.stats.end());
  auto get = [&](const char* k) { return s.count(k) ? s.at(k) : 0.0; };
  if (!r.ok()) {
    std::cerr << "aerondt map: error: " << r.status.reason() << "\n";
    return 1;
  }
  std::cout << "map: " << a.scan << " -> " << a.out << "\n";
  if (s.count("points_in")) {
    std::cout << fmt::format(
        "  points: {} in, {} kept; dropped: {} non-finite, {} outside crop box, {} merged by "
        "voxel grid, {} outliers\n",
        human(get("points_in")), human(get("points_kept")), human(get("dropped_nonfinite")),
        human(get("dropped_crop")), human(get("merged_voxel")), human(get("dropped_outlier")));
    std::cout << fmt::format("  sensor origins: {}", human(get("origins")));
    if (get("out_of_octree_range") > 0) {
      std::cout << fmt::format(", {} endpoints outside the octree's range",
                               human(get("out_of_octree_range")));
    }
    std::cout << "\n";
  }
  if (r.map && (!r.map->source_offset.isZero(0.0) || !r.map->T_map_source.isIdentity(0.0))) {
    const auto& o = r.map->source_offset;
    std::cout << fmt::format("  map frame: p_map = T_map_source (p_file - offset), offset {:.3f} {:.3f} {:.3f}\n",
                             o.x(), o.y(), o.z());
    std::cout << "  T_map_source:";
    for (int k = 0; k < 16; ++k) std::cout << fmt::format(" {:.6g}", r.map->T_map_source(k / 4, k % 4));
    std::cout << "\n";
  }
  if (r.map && r.map->octree) {
    std::cout << fmt::format("  octree: {} m voxels, {} occupied, {} free, {} nodes\n",
                             r.map->resolution_m, human(get("occupied_voxels")),
                             human(get("free_voxels")), human(get("octree_nodes")));
  }
  if (r.map && !r.map->bounds.isEmpty()) {
    const auto& lo = r.map->bounds.min();
    const auto& hi = r.map->bounds.max();
    std::cout << fmt::format("  bounds: [{:.2f} {:.2f} {:.2f}] - [{:.2f} {:.2f} {:.2f}] m\n",
                             lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
  }
  std::cout << fmt::format(
      "  time: read {:.3f} s, clean {:.3f} s, octree {:.3f} s, write {:.3f} s, total {:.3f} s\n",
      get("read_s"), get("clean_s"), get("insert_s"), get("write_s"), get("total_s"));
  return 0;
}

const aerondt::cli::RegisterSubcommand reg("map", [](CLI::App& app, int& rc) {
  auto a = std::make_shared<MapArgs>();
  auto* sub = app.add_subcommand(
      "map", "Build an OctoMap (.bt) from a scan (.pcd/.ply) or convert an OctoMap (.bt/.ot)");
  sub->add_option("scan", a->scan, "input: .pcd, .ply, .bt or .ot")->required();
  sub->add_option("--out,-o", a->out, "output OctoMap, .bt (viewable in octovis)")->required();
  sub->add_option("--resolution", a->resolution_m, "voxel edge in m (> 0)")->capture_default_str();
  sub->add_option("--max-range", a->max_range_m,
                  "m; longer rays clear space up to it but mark no endpoint (default: unlimited)");
  sub->add_option("--voxel", a->voxel_m, "voxel downsampling edge in m (default: off)");
  sub->add_option("--scale", a->scale,
                  "multiply coordinates on reading (0.001: the cloud is in mm)");
  sub->add_option("--crop", a->crop, "crop box \"xmin ymin zmin xmax ymax zmax\" in m");
  sub->add_option("--origin", a->origin,
                  "sensor origin \"x y z\" in m when the file gives none (vp_* fields or "
                  "VIEWPOINT)");
  sub->add_option("--origin-mode", a->origin_mode,
                  "auto: file's origins first; given: always --origin")
      ->check(CLI::IsMember({"auto", "given"}))
      ->capture_default_str();
  sub->add_option("--up", a->up, "the file's up axis: x, -x, y, -y, z (default), -z")
      ->check(CLI::IsMember({"x", "-x", "y", "-y", "z", "-z"}));
  sub->add_option("--transform", a->transform,
                  "rigid transform after --up: \"x y z roll pitch yaw\" (m, rad), 16 numbers or a file");
  sub->add_option("--offset", a->offset, "auto | \"X Y Z\": subtracted first (georeferenced clouds)");
  sub->add_option("--outlier-k", a->outlier_k,
                  "statistical outlier removal with this many neighbours (default: off)");
  sub->add_option("--outlier-std", a->outlier_std, "outlier threshold in std devs")
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "threads for ray casting and tree building")
      ->capture_default_str();
  sub->add_option("--insertion", a->insertion,
                  "fast | fast_discrete | stock | stock_discrete (octomap's own, to compare)")
      ->capture_default_str();
  sub->add_option("--timeout-s", a->timeout_s, "compute time limit")->capture_default_str();
  sub->add_option("--source", a->source, "MapSource component to use")->capture_default_str();
  sub->add_option("--param", a->params, "extra MapSource parameter name=value (repeatable)");
  aerondt::cli::addPluginPathOption(*sub);
  sub->callback([a, &rc] { rc = runMap(*a); });
});

}  // namespace
