// `aerondt sim check|scan|render`: validate and summarize a world, make its
// LiDAR point cloud, render camera images with known poses.
#include "aerondt/core/error.hpp"
#include "aerondt/sim/camera.hpp"
#include "aerondt/sim/lidar.hpp"
#include "aerondt/sim/world_loader.hpp"
#include "subcommand.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using aerondt::sim::World;

int check(const std::string& world_name) {
  const World w = aerondt::sim::loadWorld(world_name);
  int counts[3] = {0, 0, 0};
  for (const auto& p : w.primitives) ++counts[static_cast<int>(p.shape)];
  std::cout << "world '" << w.name << "' (" << w.file << ")\n"
            << "  vehicle: " << (w.vehicle_file.empty() ? "built-in defaults" : w.vehicle_file)
            << ", mass " << w.vehicle.mass_kg << " kg, c_f " << w.vehicle.thrust_coefficient << "\n"
            << "  primitives: " << w.primitives.size() << " (" << counts[0] << " planes, "
            << counts[1] << " boxes, " << counts[2]
            << " cylinders), materials: " << w.materials.size() << "\n"
            << "  markers: " << w.markers.size() << ", scan poses: " << w.scan_poses.size()
            << ", inspection points: " << w.inspection_points.size() << "\n";
  int warnings = 0;
  const aerondt::sim::Closest sc = w.closest(w.start_position);
  if (sc.distance < w.vehicle.cage_radius_m) {
    std::cout << "  WARNING: start position is " << sc.distance << " m from '"
              << w.primitives[static_cast<std::size_t>(sc.primitive)].name << "' (cage radius "
              << w.vehicle.cage_radius_m << ")\n";
    ++warnings;
  }
  for (const auto& ip : w.inspection_points) {
    Eigen::Vector3d n;
    const int i = w.indexOf(ip.primitive);
    const auto& pr = w.primitives[static_cast<std::size_t>(i)];
    const double d = pr.signedDistance(ip.position, &n);
    const double ang = std::acos(std::clamp(n.dot(ip.normal), -1.0, 1.0)) * 180.0 / M_PI;
    const Eigen::Vector3d standoff = ip.position + (w.vehicle.probe_tip_x_m + 0.5) * ip.normal;
    const aerondt::sim::Closest free = w.closest(standoff);
    std::printf(
        "  %-10s on %-12s wall %5.1f mm %s  |d| %.4f m  normal err %.1f deg  clearance@0.5m %.2f "
        "m\n",
        ip.id.c_str(), pr.name.c_str(), pr.wall_thickness_m * 1e3,
        pr.material.ferromagnetic ? "magnetic    " : "NON-magnetic", std::abs(d), ang,
        free.distance);
    if (std::abs(d) > 0.01 || ang > 5.0) {
      std::cout << "  WARNING: inspection point '" << ip.id << "' is not on a surface\n";
      ++warnings;
    }
  }
  std::cout << (warnings ? "checked with warnings\n" : "ok\n");
  return 0;
}

int scan(const std::string& world_name, const std::string& out,
         const aerondt::sim::ScanOptions& o) {
  aerondt::sim::validate(o);
  if (out.size() < 5 || out.substr(out.size() - 4) != ".pcd") {
    throw std::invalid_argument("--out '" + out + "': expected a file name ending in .pcd");
  }
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) {
    throw std::invalid_argument("--out '" + out + "': directory '" + parent.string() +
                                "' does not exist");
  }
  const World w = aerondt::sim::loadWorld(world_name);
  const auto r = aerondt::sim::scanWorld(w, o);
  aerondt::sim::writePcd(r, out);
  std::cout << "wrote " << r.points.size() << " points (" << r.rays << " rays, "
            << w.scan_poses.size() << " poses, seed " << o.seed << ") to " << out << "\n";
  return 0;
}

int render(const std::string& world_name, const std::vector<std::string>& poses,
           const std::string& out_dir, const aerondt::sim::CameraIntrinsics& K, unsigned seed) {
  if (poses.empty()) throw std::invalid_argument("--pose: at least one is required");
  std::vector<Eigen::Isometry3d> T;
  for (const auto& s : poses) {
    std::istringstream in(s);
    double v[6];
    for (double& x : v) {
      if (!(in >> x) || !std::isfinite(x)) {
        throw std::invalid_argument("--pose '" + s +
                                    "': expected six numbers \"x y z roll pitch yaw\" (m, deg)");
      }
    }
    std::string rest;
    if (in >> rest) throw std::invalid_argument("--pose '" + s + "': more than six numbers");
    const double k = M_PI / 180.0;
    T.push_back(aerondt::sim::cameraPoseFromBody({v[0], v[1], v[2]}, v[3] * k, v[4] * k, v[5] * k));
  }
  const World w = aerondt::sim::loadWorld(world_name);
  fs::create_directories(out_dir);
  nlohmann::json cams = nlohmann::json::array();
  for (std::size_t i = 0; i < T.size(); ++i) {
    aerondt::sim::RenderOptions ro;
    ro.seed = seed + static_cast<unsigned>(i);
    const auto img = aerondt::sim::renderImage(w, K, T[i], ro);
    char name[32];
    std::snprintf(name, sizeof(name), "img_%03zu.png", i);
    aerondt::sim::writePng(img, (fs::path(out_dir) / name).string());
    nlohmann::json c;
    c["image"] = name;
    c["width"] = K.width;
    c["height"] = K.height;
    c["fx"] = K.fx;
    c["fy"] = K.fy;
    c["cx"] = K.cx;
    c["cy"] = K.cy;
    std::vector<double> m;
    const Eigen::Matrix4d M = T[i].matrix();
    for (int r = 0; r < 4; ++r) {
      for (int col = 0; col < 4; ++col) m.push_back(M(r, col));
    }
    c["T_world_camera"] = m;
    cams.push_back(c);
  }
  std::ofstream(fs::path(out_dir) / "cameras.json") << cams.dump(2) << "\n";
  std::cout << "wrote " << T.size() << " images and cameras.json to " << out_dir << "\n";
  return 0;
}

const aerondt::cli::RegisterSubcommand reg("sim", [](CLI::App& app, int& rc) {
  auto* sim =
      app.add_subcommand("sim", "Simulator tools: check a world, LiDAR scan, render images");
  sim->require_subcommand(1);

  auto* chk = sim->add_subcommand("check", "Validate a world file and summarize it");
  auto world_c = std::make_shared<std::string>();
  chk->add_option("world", *world_c, "world file or name (paper_duct, plant)")->required();
  chk->callback([world_c, &rc] {
    try {
      rc = check(*world_c);
    } catch (const std::exception& e) {
      std::cerr << "aerondt sim check: " << e.what() << "\n";
      rc = 2;
    }
  });

  auto* sc =
      sim->add_subcommand("scan", "Ray-cast the world's scan poses into a PCD (with viewpoints)");
  auto world_s = std::make_shared<std::string>();
  auto out_s = std::make_shared<std::string>();
  auto opts = std::make_shared<aerondt::sim::ScanOptions>();
  sc->add_option("world", *world_s, "world file or name")->required();
  sc->add_option("--out", *out_s, "output .pcd file")->required();
  sc->add_option("--seed", opts->seed, "noise seed (same seed, same cloud)");
  sc->add_option("--points", opts->points, "approximate number of points");
  sc->add_option("--range-noise", opts->range_noise_m, "range noise std, m");
  sc->add_option("--dropout", opts->dropout, "random dropout fraction");
  sc->callback([=, &rc] {
    try {
      rc = scan(*world_s, *out_s, *opts);
    } catch (const std::exception& e) {
      std::cerr << "aerondt sim scan: " << e.what() << "\n";
      rc = 2;
    }
  });

  auto* rd = sim->add_subcommand(
      "render", "Render grayscale camera images; writes DIR/img_NNN.png and DIR/cameras.json");
  auto world_r = std::make_shared<std::string>();
  auto poses = std::make_shared<std::vector<std::string>>();
  auto out_r = std::make_shared<std::string>();
  auto K = std::make_shared<aerondt::sim::CameraIntrinsics>();
  auto seed = std::make_shared<unsigned>(1);
  rd->add_option("world", *world_r, "world file or name")->required();
  rd->add_option("--pose", *poses,
                 "camera pose \"x y z roll pitch yaw\" (m, deg; body convention x forward, "
                 "z up: yaw 0 looks along world +x); repeatable")
      ->required();
  rd->add_option("--out", *out_r, "output directory")->required();
  rd->add_option("--width", K->width, "image width, px")->check(CLI::Range(16, 4096));
  rd->add_option("--height", K->height, "image height, px")->check(CLI::Range(16, 4096));
  auto fx = std::make_shared<double>(500.0);
  rd->add_option("--focal", *fx, "focal length fx = fy, px")->check(CLI::Range(10.0, 20000.0));
  rd->add_option("--seed", *seed, "pixel noise seed");
  rd->callback([=, &rc] {
    try {
      K->fx = K->fy = *fx;
      K->cx = (K->width - 1) / 2.0;
      K->cy = (K->height - 1) / 2.0;
      rc = render(*world_r, *poses, *out_r, *K, *seed);
    } catch (const std::exception& e) {
      std::cerr << "aerondt sim render: " << e.what() << "\n";
      rc = 2;
    }
  });
});

}  // namespace
