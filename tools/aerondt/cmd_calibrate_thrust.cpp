// aerondt calibrate-thrust: the paper's Eq. (3) least squares for the thrust
// coefficient c_f from hover logs with added masses.
//
//   aerondt calibrate-thrust LOG.csv [LOG.csv ...] [--base-mass-kg M] [--discard-s 2.5]
//   aerondt calibrate-thrust --simulate [--world paper_duct] [--out DIR] [--seed N]
//                            [--hover-s 10] [--max-rel-error 0.01]
//
// Hover log format (CSV, one file per hover, header row, any column order,
// extra columns ignored): t_s, and either mass_kg (total) or added_mass_kg
// (then --base-mass-kg gives the vehicle's mass), the odometry attitude
// qw qx qy qz (R_world_body), and the measured rotor speeds w0 w1 w2 w3
// (rad/s, signed about each rotor's axis; axes along body z). Samples with
// t_s < first t_s + discard_s are dropped (take-off / settling transient);
// each file becomes one pair of Eq. (3) by averaging.
//
// --simulate flies the experiment on the simulator through the plugin host:
// for 0, 100, 200, 300, 400 g added, Platform "sim" (world, added_mass_kg,
// seed) hovers `hover_s` under the pd_baseline controller on a 1 kHz
// Executor with a SimClock, each hover is written as DIR/hover_<g>g.csv, and
// the estimate is compared with the simulator's nominal VehicleInfo c_f.
#include "aerondt/calibration/thrust.hpp"
#include "aerondt/core/clock.hpp"
#include "aerondt/core/error.hpp"
#include "aerondt/log/flight_log.hpp"
#include "aerondt/plugin/host.hpp"
#include "aerondt/runtime/executor.hpp"
#include "subcommand.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace {

using aerondt::calibration::HoverSample;
using aerondt::calibration::ThrustPair;

struct Hover {
  std::string name;
  double mass_kg = 0.0;
  std::vector<HoverSample> samples;
};

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

/// Reads one hover log; throws aerondt::ConfigError naming file, line and column.
Hover readHoverLog(const std::string& path, double base_mass_kg, double discard_s) {
  std::ifstream in(path);
  if (!in) throw aerondt::ConfigError(path, 0, "cannot open hover log");
  std::string line;
  if (!std::getline(in, line)) throw aerondt::ConfigError(path, 1, "empty file");
  const std::vector<std::string> header = splitCsv(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  auto need = [&](const std::string& c) {
    auto it = col.find(c);
    if (it == col.end()) {
      throw aerondt::ConfigError(path, 1, "missing column '" + c +
                                              "' (need t_s, mass_kg or added_mass_kg, qw qx "
                                              "qy qz, w0 w1 w2 w3)");
    }
    return it->second;
  };
  const std::size_t ct = need("t_s");
  const bool has_total = col.count("mass_kg") != 0;
  if (!has_total && col.count("added_mass_kg") == 0) need("mass_kg");
  if (!has_total && !(base_mass_kg > 0.0)) {
    throw aerondt::ConfigError(path, 1,
                               "column added_mass_kg needs --base-mass-kg (the vehicle's mass)");
  }
  const std::size_t cm = has_total ? col["mass_kg"] : col["added_mass_kg"];
  const std::size_t cq[4] = {need("qw"), need("qx"), need("qy"), need("qz")};
  const std::size_t cw[4] = {need("w0"), need("w1"), need("w2"), need("w3")};

  Hover h;
  h.name = path;
  double t_first = NAN;
  int lineno = 1;
  double mass_sum = 0.0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCsv(line);
    auto num = [&](std::size_t c, const char* what) {
      if (c >= cells.size()) {
        throw aerondt::ConfigError(path, lineno, std::string("missing value for ") + what);
      }
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (end == cells[c].c_str() || *end != '\0' || !std::isfinite(v)) {
        throw aerondt::ConfigError(path, lineno,
                                   std::string(what) + " = '" + cells[c] + "': not a number");
      }
      return v;
    };
    const double t = num(ct, "t_s");
    if (std::isnan(t_first)) t_first = t;
    if (t < t_first + discard_s) continue;
    HoverSample s;
    s.mass_kg = has_total ? num(cm, "mass_kg") : base_mass_kg + num(cm, "added_mass_kg");
    s.attitude = Eigen::Quaterniond(num(cq[0], "qw"), num(cq[1], "qx"), num(cq[2], "qy"),
                                    num(cq[3], "qz"));
    if (s.attitude.norm() < 0.5) throw aerondt::ConfigError(path, lineno, "quaternion norm ~0");
    static const char* names[4] = {"w0", "w1", "w2", "w3"};
    for (int i = 0; i < 4; ++i) s.rotor_speed_radps[static_cast<std::size_t>(i)] = num(cw[i], names[i]);
    mass_sum += s.mass_kg;
    h.samples.push_back(s);
  }
  if (h.samples.empty()) {
    throw aerondt::ConfigError(path, lineno, "no samples after discarding the first " +
                                                 std::to_string(discard_s) + " s");
  }
  h.mass_kg = mass_sum / static_cast<double>(h.samples.size());
  return h;
}

struct SimSetup {
  std::string world = "paper_duct";
  std::string out_dir = "calibrate-thrust";
  unsigned seed = 1;
  double hover_s = 10.0;
  double discard_s = 2.5;
};

/// Flies the added-mass hovers on the simulator; returns the hovers and the nominal c_f.
std::vector<Hover> simulateHovers(const SimSetup& cfg, double& nominal_cf) {
  namespace fs = std::filesystem;
  fs::create_directories(cfg.out_dir);
  aerondt::plugin::Host host;
  const aerondt::plugin::Registry& reg = host.registry();
  std::vector<Hover> hovers;
  const double added_g[] = {0, 100, 200, 300, 400};
  for (std::size_t j = 0; j < 5; ++j) {
    aerondt::ParamSet pp;
    pp.set("world", cfg.world);
    pp.set("added_mass_kg", added_g[j] / 1000.0);
    auto platform = reg.create<aerondt::Platform>("sim", pp);
    auto ctrl = reg.create<aerondt::InteractionController>("pd_baseline", aerondt::ParamSet{});
    aerondt::SimClock clock(0.0);
    aerondt::ComponentContext ctx;
    ctx.clock = &clock;
    ctx.seed = cfg.seed + static_cast<unsigned>(j);  // each hover its own noise
    platform->activate(ctx);
    ctrl->activate(ctx);
    const aerondt::VehicleInfo info = platform->info();
    nominal_cf = info.thrust_coefficient;
    ctrl->setVehicle(info);
    const aerondt::ControllerRates rates = ctrl->rates();

    Hover h;
    h.name = "hover_" + std::to_string(static_cast<int>(added_g[j])) + "g";
    h.mass_kg = info.mass_kg + added_g[j] / 1000.0;
    const std::string path = (fs::path(cfg.out_dir) / (h.name + ".csv")).string();
    aerondt::FlightLog log(path, {"mass_kg", "added_mass_kg", "qw", "qx", "qy", "qz", "w0", "w1",
                                  "w2", "w3", "px", "py", "pz"});
    std::vector<double> row(13);

    // Order within a tick (fixed): physics, observer, reference, PD + command, log.
    aerondt::Executor ex(platform->update_rate_hz(), clock);
    ex.add("platform", platform->update_rate_hz(), [&](double t) { platform->update(t); });
    ex.add("estimator", rates.estimator_hz,
           [&](double) { ctrl->updateEstimator(platform->telemetry()); });
    ex.add("reference", rates.reference_hz, [&](double t) { ctrl->updateReference(t); });
    ex.add("control", rates.control_hz,
           [&](double) { platform->command(ctrl->computeSetpoint(platform->telemetry())); });
    ex.add("log", 100.0, [&](double t) {
      const aerondt::Telemetry& tel = platform->telemetry();
      const Eigen::Quaterniond& q = tel.pose.orientation;
      row = {h.mass_kg, added_g[j] / 1000.0, q.w(), q.x(), q.y(), q.z(),
             tel.rotor_speed_radps[0], tel.rotor_speed_radps[1], tel.rotor_speed_radps[2],
             tel.rotor_speed_radps[3], tel.pose.position.x(), tel.pose.position.y(),
             tel.pose.position.z()};
      log.row(t, row);
      if (t < cfg.discard_s) return;
      HoverSample s;
      s.mass_kg = h.mass_kg;
      s.attitude = q;
      s.rotor_speed_radps = tel.rotor_speed_radps;
      h.samples.push_back(s);
    });
    ex.runUntil([] { return false; }, cfg.hover_s);
    log.flush();
    ctrl->deactivate();
    platform->deactivate();
    std::cout << "  " << h.name << ": " << h.samples.size() << " samples -> " << path << "\n";
    hovers.push_back(std::move(h));
  }
  return hovers;
}

int run(const std::vector<std::string>& files, bool simulate, const SimSetup& sim,
        double base_mass_kg, double discard_s, double max_rel_error) {
  std::vector<Hover> hovers;
  double nominal_cf = 0.0;
  if (simulate) {
    std::cout << "simulating hovers on world '" << sim.world << "' (seed " << sim.seed << ")\n";
    hovers = simulateHovers(sim, nominal_cf);
  } else {
    if (files.empty()) {
      std::cerr << "calibrate-thrust: give hover logs or --simulate\n";
      return 2;
    }
    for (const auto& f : files) hovers.push_back(readHoverLog(f, base_mass_kg, discard_s));
  }
  std::vector<ThrustPair> pairs;
  std::printf("%-28s %9s %14s %14s\n", "hover", "mass_kg", "weight_n", "rotor_term");
  for (const Hover& h : hovers) {
    ThrustPair p;
    if (!aerondt::calibration::averagePair(h.samples, p)) {
      std::cerr << "calibrate-thrust: " << h.name << ": no usable samples\n";
      return 1;
    }
    std::printf("%-28s %9.4f %14.4f %14.1f\n", h.name.c_str(), h.mass_kg, p.weight_n.z(),
                p.rotor_term.norm());
    pairs.push_back(p);
  }
  const auto r = aerondt::calibration::estimateThrustCoefficient(pairs);
  if (!r.ok()) {
    std::cerr << "calibrate-thrust: " << r.status.reason() << "\n";
    return 1;
  }
  std::printf("c_f = %.6e N/(rad/s)^2 from %zu pairs, residual %.4f N rms (%.3f%% of weight)\n",
              r.thrust_coefficient, r.pairs, r.residual_rms_n, 100.0 * r.relative_residual);
  if (nominal_cf > 0.0) {
    const double rel = r.thrust_coefficient / nominal_cf - 1.0;
    std::printf("simulator nominal c_f = %.6e, relative error %+.3f%%\n", nominal_cf, 100.0 * rel);
    if (max_rel_error > 0.0 && std::abs(rel) > max_rel_error) {
      std::printf("FAIL: |relative error| > %.3f%%\n", 100.0 * max_rel_error);
      return 3;
    }
  }
  return 0;
}

const aerondt::cli::RegisterSubcommand reg("calibrate-thrust", [](CLI::App& app, int& rc) {
  auto* sub = app.add_subcommand(
      "calibrate-thrust",
      "Estimate the rotor thrust coefficient c_f (paper Eq. 3) from hover logs with added "
      "masses, or fly that experiment on the simulator (--simulate)");
  auto files = std::make_shared<std::vector<std::string>>();
  auto simulate = std::make_shared<bool>(false);
  auto sim = std::make_shared<SimSetup>();
  auto base_mass = std::make_shared<double>(0.0);
  auto discard = std::make_shared<double>(2.5);
  auto max_rel = std::make_shared<double>(0.0);
  sub->add_option("logs", *files, "hover logs (CSV: t_s, mass_kg|added_mass_kg, qw..qz, w0..w3)");
  sub->add_flag("--simulate", *simulate, "fly 0..400 g hovers on the simulator");
  sub->add_option("--world", sim->world, "simulator world (with --simulate)");
  sub->add_option("--out", sim->out_dir, "directory for the simulated hover logs");
  sub->add_option("--seed", sim->seed, "simulator seed");
  sub->add_option("--hover-s", sim->hover_s, "hover duration per mass, s")->check(CLI::Range(3.0, 600.0));
  sub->add_option("--discard-s", *discard, "transient dropped at the start of each hover, s")
      ->check(CLI::Range(0.0, 60.0));
  sub->add_option("--base-mass-kg", *base_mass, "vehicle mass when logs give added_mass_kg");
  sub->add_option("--max-rel-error", *max_rel,
                  "with --simulate: exit 3 if |c_f / nominal - 1| exceeds this");
  sub->callback([&rc, files, simulate, sim, base_mass, discard, max_rel] {
    SimSetup s = *sim;
    s.discard_s = *discard;
    if (!(s.hover_s > s.discard_s + 1.0)) {
      std::cerr << "calibrate-thrust: --hover-s must exceed --discard-s by at least 1 s\n";
      rc = 2;
      return;
    }
    rc = run(*files, *simulate, s, *base_mass, *discard, *max_rel);
  });
});

}  // namespace
