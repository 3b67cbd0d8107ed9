// `aerondt targets SCAN [--spacing 0.4 | --count N] [--cml cmls.csv]
// [--images DIR] [--resolution 0.05] --out targets.xml`: loads the scan with
// the MapSource "octomap_ingest", runs the TargetExtractor "surface_targets"
// (both from the plugin registry), and writes the targets file a mission
// reads plus CSV, a PLY with normals (CloudCompare / MeshLab), the rejected
// candidates (CSV, and a PLY coloured by reason), a summary of rejections per
// reason (printed and JSON) and, when --offset/--up/--transform moved the
// cloud, the targets in the file's own frame (_source_frame.csv). Every target
// is checked for feasibility on the map (mission/feasibility.hpp) for an
// Elios-3-class cage and the stock procedure (--cage-radius, --probe-reach,
// --standoff, --detach-yaw): one that fails stays in the file with
// <meta key="infeasible" value="reason"/> (and the CSV's infeasible column),
// and a mission flying the file checks it again for its own vehicle.
#include "aerondt/core/deadline.hpp"
#include "aerondt/interfaces/map_source.hpp"
#include "aerondt/interfaces/target_extractor.hpp"
#include "aerondt/map/targets_file.hpp"
#include "aerondt/mission/feasibility.hpp"
#include "aerondt/plugin/registry.hpp"
#include "cli_common.hpp"
#include "subcommand.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace {

struct TargetsArgs {
  std::string scan;
  std::string out;
  double spacing_m = 0.4;
  int count = 0;
  std::string cml;
  std::string images;
  std::string aruco_dict;
  double marker_length_m = 0.0;
  double resolution_m = 0.05;
  double scale = 1.0;
  std::string origin;
  std::string up;
  std::string transform;
  std::string offset;
  double timeout_s = 600.0;
  std::string source = "octomap_ingest";
  std::string extractor = "surface_targets";
  std::vector<std::string> params;      ///< extractor name=value
  std::vector<std::string> map_params;  ///< map source name=value
  bool feasibility = true;
  double cage_radius_m = 0.20;   ///< Elios 3 (sim/vehicles/elios3.xml)
  double probe_reach_m = 0.27;   ///< uncompressed probe tip ahead of the body centre
  double standoff_m = 0.5;       ///< <Approach standoff_m>
  double detach_yaw_deg = 60.0;  ///< <Detach yaw_deg>
};

/// Marks the targets that fail checkFeasible (metadata "infeasible" = the
/// reason); returns how many.
int markInfeasible(std::vector<aerondt::Target>& ts, const aerondt::WorldMap& map, const TargetsArgs& a) {
  if (!a.feasibility) return 0;
  aerondt::VehicleInfo v;
  v.cage_radius_m = a.cage_radius_m;
  v.probe_tip_body = Eigen::Vector3d(a.probe_reach_m, 0, 0);
  aerondt::mission::ContactManeuver mv;
  mv.standoff_m = a.standoff_m;
  mv.detach_standoff_m = a.standoff_m;
  mv.detach_yaw_deg = a.detach_yaw_deg;
  int n = 0;
  for (auto& t : ts) {
    const aerondt::Status why = aerondt::mission::checkFeasible(map, t, v, mv);
    if (why.ok()) continue;
    t.metadata["infeasible"] = why.reason();
    ++n;
  }
  return n;
}

/// Sets name=value on p, validated against the component's declarations.
void setParam(aerondt::ParamSet& p, const aerondt::plugin::ComponentInfo& info, const std::string& name,
              const std::string& value) {
  try {
    p.setFromText(info.params, name, value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{} '{}': {}", aerondt::plugin::toString(info.kind), info.name,
                                            e.what()));
  }
}

void setPairs(aerondt::ParamSet& p, const aerondt::plugin::ComponentInfo& info,
              const std::vector<std::string>& pairs, const char* option) {
  for (const auto& kv : pairs) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument(fmt::format("{} '{}': expected name=value", option, kv));
    }
    setParam(p, info, kv.substr(0, eq), kv.substr(eq + 1));
  }
}

template <class I>
const aerondt::plugin::ComponentInfo& component(const aerondt::plugin::Registry& reg, const std::string& name) {
  const aerondt::plugin::ComponentInfo* info = reg.find<I>(name);
  if (info == nullptr) (void)reg.create<I>(name, {});  // throws, listing what is available
  return *info;
}

/// Writes via a temp file and rename, so a reader never sees half a file.
void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string targetsCsv(const std::vector<aerondt::Target>& ts) {
  std::string s = "id,x,y,z,nx,ny,nz,surface,radius_m,ax,ay,az,source,flags,infeasible\n";
  for (const auto& t : ts) {
    const auto flags = t.metadata.count("flags") ? t.metadata.at("flags") : std::string();
    const auto infeasible = t.metadata.count("infeasible") ? t.metadata.at("infeasible") : std::string();
    s += fmt::format("{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{},{:.6f},{:.6f},{:.6f},{:.6f},{},{},{}\n",
                     csvField(t.id), t.position.x(), t.position.y(), t.position.z(), t.normal.x(), t.normal.y(),
                     t.normal.z(), aerondt::toString(t.surface), t.radius_m, t.axis.x(), t.axis.y(), t.axis.z(),
                     csvField(t.source), csvField(flags), csvField(infeasible));
  }
  return s;
}

std::string rejectedCsv(const std::vector<aerondt::RejectedCandidate>& rs) {
  std::string s = "x,y,z,nx,ny,nz,reason,detail\n";
  for (const auto& r : rs) {
    s += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{},{}\n", r.position.x(), r.position.y(),
                     r.position.z(), r.normal.x(), r.normal.y(), r.normal.z(), csvField(r.reason),
                     csvField(r.detail));
  }
  return s;
}

/// ASCII PLY, points with normals; `surface` as a scalar field (0 unknown, 1 plane, 2 cylinder).
std::string targetsPly(const std::vector<aerondt::Target>& ts, const std::string& source) {
  std::string s = fmt::format(
      "ply\nformat ascii 1.0\ncomment aerondt targets from {}\nelement vertex {}\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar surface\nend_header\n",
      source, ts.size());
  for (const auto& t : ts) {
    s += fmt::format("{:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {}\n", t.position.x(), t.position.y(),
                     t.position.z(), t.normal.x(), t.normal.y(), t.normal.z(), static_cast<int>(t.surface));
  }
  return s;
}

/// A colour per rejection reason (stable: the reasons in the order the checks
/// run, then any other in a fixed fallback).
std::array<int, 3> reasonColour(const std::string& reason) {
  static const std::map<std::string, std::array<int, 3>> k = {
      {"unsegmented", {128, 128, 128}}, {"sparse", {200, 200, 200}},  {"pipe_radius", {255, 0, 255}},
      {"inclination", {0, 0, 255}},     {"edge", {255, 160, 0}},      {"rough", {160, 80, 0}},
      {"curvature", {255, 255, 0}},     {"standoff_blocked", {255, 0, 0}},
      {"corridor_blocked", {150, 0, 0}}, {"no_surface", {0, 0, 0}}};
  const auto it = k.find(reason);
  return it != k.end() ? it->second : std::array<int, 3>{0, 200, 200};
}

/// ASCII PLY of the rejected candidates, coloured by reason (legend in the
/// header comments), with normals and the reason as an index, so a viewer
/// shows why each part of the scan has no target.
std::string rejectedPly(const std::vector<aerondt::RejectedCandidate>& rs, const std::string& source) {
  std::map<std::string, int> index;
  for (const auto& r : rs) index.emplace(r.reason, 0);
  int i = 0;
  std::string legend;
  for (auto& [reason, n] : index) {
    n = i++;
    const auto c = reasonColour(reason);
    legend += fmt::format("comment reason {} = {} (rgb {} {} {})\n", n, reason, c[0], c[1], c[2]);
  }
  std::string s = fmt::format(
      "ply\nformat ascii 1.0\ncomment aerondt rejected candidates from {}\n{}element vertex {}\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar reason\nend_header\n",
      source, legend, rs.size());
  for (const auto& r : rs) {
    const auto c = reasonColour(r.reason);
    s += fmt::format("{:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {} {} {} {}\n", r.position.x(), r.position.y(),
                     r.position.z(), r.normal.x(), r.normal.y(), r.normal.z(), c[0], c[1], c[2], index.at(r.reason));
  }
  return s;
}

/// The targets in the source file's frame (WorldMap::sourceFromMap), full precision.
std::string sourceFrameCsv(const std::vector<aerondt::Target>& ts, const aerondt::WorldMap& map) {
  const Eigen::Matrix3d R = map.T_map_source.topLeftCorner<3, 3>().inverse();
  std::string s = "id,x,y,z,nx,ny,nz\n";
  for (const auto& t : ts) {
    const Eigen::Vector3d p = map.sourceFromMap(t.position);
    const Eigen::Vector3d n = (R * t.normal).normalized();
    s += fmt::format("{},{:.4f},{:.4f},{:.4f},{:.6f},{:.6f},{:.6f}\n", csvField(t.id), p.x(), p.y(), p.z(), n.x(),
                     n.y(), n.z());
  }
  return s;
}

int runTargets(const TargetsArgs& a) {
  namespace fs = std::filesystem;
  using Clock = std::chrono::steady_clock;
  if (fs::path(a.out).extension() != ".xml") {
    throw std::invalid_argument("--out '" + a.out + "': expected a file name ending in .xml");
  }
  const std::string stem = (fs::path(a.out).parent_path() / fs::path(a.out).stem()).string();
  auto& h = aerondt::cli::host();
  aerondt::cli::warnRejected(h);
  const auto& reg = h.registry();
  const auto& map_info = component<aerondt::MapSource>(reg, a.source);
  const auto& ex_info = component<aerondt::TargetExtractor>(reg, a.extractor);

  aerondt::ParamSet mp;
  setParam(mp, map_info, "resolution_m", fmt::format("{}", a.resolution_m));
  if (a.scale != 1.0) setParam(mp, map_info, "scale", fmt::format("{}", a.scale));
  if (!a.origin.empty()) setParam(mp, map_info, "origin", a.origin);
  if (!a.up.empty()) setParam(mp, map_info, "up", a.up);
  if (!a.transform.empty()) setParam(mp, map_info, "transform", a.transform);
  if (!a.offset.empty()) setParam(mp, map_info, "offset", a.offset);
  setPairs(mp, map_info, a.map_params, "--map-param");

  aerondt::ParamSet ep;
  setParam(ep, ex_info, "spacing_m", fmt::format("{}", a.spacing_m));
  if (a.count > 0) setParam(ep, ex_info, "count", std::to_string(a.count));
  if (!a.cml.empty()) setParam(ep, ex_info, "cml_csv", a.cml);
  if (!a.images.empty()) setParam(ep, ex_info, "images_dir", a.images);
  if (!a.aruco_dict.empty()) setParam(ep, ex_info, "aruco_dictionary", a.aruco_dict);
  if (a.marker_length_m > 0) setParam(ep, ex_info, "aruco_marker_length_m", fmt::format("{}", a.marker_length_m));
  setPairs(ep, ex_info, a.params, "--param");
  // Created before the (long) map load, so a bad CML file fails fast.
  auto extractor = reg.create<aerondt::TargetExtractor>(a.extractor, ep);
  extractor->activate(aerondt::ComponentContext{});

  const aerondt::Deadline deadline = aerondt::Deadline::in(a.timeout_s);
  auto source = reg.create<aerondt::MapSource>(a.source, mp);
  source->activate(aerondt::ComponentContext{});
  const auto t0 = Clock::now();
  aerondt::MapLoadResult map;
  {
    aerondt::cli::ProgressBar bar("map");
    map = source->load(a.scan, deadline, bar);
    bar.finish();
  }
  source->deactivate();
  if (!map.ok() || !map.map) {
    std::cerr << "aerondt targets: error: "
              << (map.ok() ? "the map source returned no map" : map.status.reason()) << "\n";
    return 1;
  }
  const auto t1 = Clock::now();
  aerondt::ExtractionResult r;
  {
    aerondt::cli::ProgressBar bar("targets");
    r = extractor->extract(*map.map, deadline, bar);
    bar.finish();
  }
  extractor->deactivate();
  const auto t2 = Clock::now();
  if (!r.ok()) {
    std::cerr << "aerondt targets: error: " << r.status.reason() << "\n";
    return 1;
  }

  const aerondt::WorldMap& wm = *map.map;
  const int infeasible = markInfeasible(r.targets, wm, a);
  const bool moved = !wm.source_offset.isZero(0.0) || !wm.T_map_source.isIdentity(0.0);
  writeTargetsFile(a.out, r.targets, a.scan, wm.source_offset, wm.T_map_source);
  writeAtomically(stem + ".csv", targetsCsv(r.targets));
  writeAtomically(stem + ".ply", targetsPly(r.targets, a.scan));
  writeAtomically(stem + "_rejected.csv", rejectedCsv(r.rejected));
  writeAtomically(stem + "_rejected.ply", rejectedPly(r.rejected, a.scan));
  if (moved) writeAtomically(stem + "_source_frame.csv", sourceFrameCsv(r.targets, wm));

  std::map<std::string, int> by_source, flagged;
  for (const auto& t : r.targets) {
    ++by_source[t.source];
    if (t.metadata.count("flags")) ++flagged[t.source];
  }
  std::vector<std::pair<std::string, int>> reasons(r.rejected_by_reason.begin(), r.rejected_by_reason.end());
  std::stable_sort(reasons.begin(), reasons.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
  const double load_s = std::chrono::duration<double>(t1 - t0).count();
  const double extract_s = std::chrono::duration<double>(t2 - t1).count();

  nlohmann::json j;
  j["scan"] = a.scan;
  j["targets_file"] = a.out;
  j["points"] = map.map->cloud.size();
  j["targets"] = r.targets.size();
  j["targets_by_source"] = by_source;
  j["flagged_by_source"] = flagged;
  j["infeasible"] = infeasible;
  j["rejected"] = r.rejected.size();
  j["rejected_by_reason"] = r.rejected_by_reason;
  j["note"] = r.note;
  j["source_offset"] = {wm.source_offset.x(), wm.source_offset.y(), wm.source_offset.z()};
  nlohmann::json Tj = nlohmann::json::array();
  for (int k = 0; k < 16; ++k) Tj.push_back(wm.T_map_source(k / 4, k % 4));
  j["T_map_source"] = Tj;
  j["load_s"] = load_s;
  j["extract_s"] = extract_s;
  writeAtomically(stem + "_summary.json", j.dump(2) + "\n");

  std::cout << fmt::format("targets: {} -> {} ({} points, map {:.2f} s, extraction {:.2f} s)\n", a.scan, a.out,
                           map.map->cloud.size(), load_s, extract_s);
  for (const auto& [src, n] : by_source) {
    std::cout << fmt::format("  {:>5} from {}{}\n", n, src,
                             flagged.count(src) ? fmt::format(" ({} flagged)", flagged.at(src)) : std::string());
  }
  if (infeasible > 0) {
    std::cout << fmt::format("  {} infeasible on the map (kept, meta 'infeasible' gives the reason):\n",
                             infeasible);
    for (const auto& t : r.targets)
      if (t.metadata.count("infeasible")) std::cout << "    " << t.id << ": " << t.metadata.at("infeasible") << "\n";
  }
  if (!r.note.empty()) std::cout << "  note: " << r.note << "\n";
  if (moved) {
    std::cout << fmt::format("  map frame: source offset {:.3f} {:.3f} {:.3f}{}\n", wm.source_offset.x(),
                             wm.source_offset.y(), wm.source_offset.z(),
                             wm.T_map_source.isIdentity(0.0) ? "" : ", rotated/transformed (T_map_source in the targets file)");
  }
  std::cout << fmt::format("  {} candidates rejected:\n", r.rejected.size());
  for (const auto& [reason, n] : reasons) std::cout << fmt::format("  {:>5} {}\n", n, reason);
  std::cout << fmt::format("  wrote {0}.csv, {0}.ply, {0}_rejected.csv, {0}_rejected.ply (coloured by reason), "
                           "{0}_summary.json{1}\n",
                           stem, moved ? fmt::format(", {}_source_frame.csv", stem) : std::string());
  return 0;
}

const aerondt::cli::RegisterSubcommand reg("targets", [](CLI::App& app, int& rc) {
  auto a = std::make_shared<TargetsArgs>();
  auto* sub = app.add_subcommand("targets", "Extract UT inspection targets from a scan (.pcd/.ply)");
  sub->add_option("scan", a->scan, "input scan: .pcd or .ply")->required();
  sub->add_option("--out,-o", a->out,
                  "targets file (.xml); beside it: .csv, .ply, _rejected.csv, _summary.json")
      ->required();
  auto* spacing = sub->add_option("--spacing", a->spacing_m, "m between targets")->capture_default_str();
  sub->add_option("--count", a->count, "number of targets, spread over the feasible surface")->excludes(spacing);
  sub->add_option("--cml", a->cml, "CSV of condition-monitoring locations id,x,y,z[,nx,ny,nz]");
  sub->add_option("--images", a->images, "directory of images + cameras.json with ArUco markers");
  sub->add_option("--aruco-dict", a->aruco_dict, "ArUco dictionary (default DICT_4X4_50)");
  sub->add_option("--marker-length", a->marker_length_m, "ArUco marker side in m (default 0.1)");
  sub->add_option("--resolution", a->resolution_m, "OctoMap voxel edge in m")->capture_default_str();
  sub->add_option("--scale", a->scale, "multiply coordinates on reading (0.001: the cloud is in mm)");
  sub->add_option("--origin", a->origin, "sensor origin \"x y z\" (map frame) when the file gives none");
  sub->add_option("--up", a->up, "the file's up axis: x, -x, y, -y, z (default), -z (an RGB-D frame: y)")
      ->check(CLI::IsMember({"x", "-x", "y", "-y", "z", "-z"}));
  sub->add_option("--transform", a->transform,
                  "rigid transform after --up: \"x y z roll pitch yaw\" (m, rad), 16 numbers or a file");
  sub->add_option("--offset", a->offset,
                  "auto | \"X Y Z\": subtracted first (georeferenced clouds); recorded in the targets file");
  sub->add_option("--timeout-s", a->timeout_s, "compute time limit, map and extraction")->capture_default_str();
  sub->add_option("--source", a->source, "MapSource component")->capture_default_str();
  sub->add_option("--extractor", a->extractor, "TargetExtractor component")->capture_default_str();
  sub->add_option("--param", a->params, "extractor parameter name=value (repeatable; see `aerondt plugins`)");
  sub->add_option("--map-param", a->map_params, "map source parameter name=value (repeatable)");
  auto* nf = sub->add_flag("!--no-feasibility", a->feasibility,
                           "do not check the targets' feasibility on the map (cage at the contact "
                           "pose, approach corridor, detach swing)");
  sub->add_option("--cage-radius", a->cage_radius_m, "feasibility: cage sphere radius, m")
      ->capture_default_str()->excludes(nf);
  sub->add_option("--probe-reach", a->probe_reach_m, "feasibility: probe tip ahead of the body centre, m")
      ->capture_default_str()->excludes(nf);
  sub->add_option("--standoff", a->standoff_m, "feasibility: approach standoff of the probe tip, m")
      ->capture_default_str()->excludes(nf);
  sub->add_option("--detach-yaw", a->detach_yaw_deg, "feasibility: detach twist asked, deg")
      ->capture_default_str()->excludes(nf);
  aerondt::cli::addPluginPathOption(*sub);
  sub->callback([a, &rc] { rc = runTargets(*a); });
});

}  // namespace
