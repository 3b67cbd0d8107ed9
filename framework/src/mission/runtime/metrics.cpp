// Metrics from the run's files: flight.csv (or flight.csv.gz), truth.csv,
// events.jsonl. At the default rate rows of flight.csv and truth.csv are
// written at the same ticks, so row i of one matches row i of the other; a
// flight log at another rate (`--log-rate`) is matched to truth by time.
#include "aerondt/mission/metrics.hpp"

#include "aerondt/mission/vehicle_runtime.hpp"
#include "csv_table.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <regex>
#include <fstream>
#include <limits>

namespace aerondt::mission {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Event {
  double t_s = 0.0;
  std::string kind, message;
  nlohmann::json raw;
};

std::vector<Event> readEvents(const std::string& path) {
  std::vector<Event> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) continue;
    Event e;
    e.t_s = j.value("t_s", 0.0);
    e.kind = j.value("kind", "");
    e.message = j.value("message", "");
    e.raw = std::move(j);
    out.push_back(std::move(e));
  }
  return out;
}

/// The last `identification` event's figures (the <Identify/> step writes
/// them in this form: steps/identify_step.cpp).
ExperimentMetrics::Identification identificationOf(const std::vector<Event>& events) {
  ExperimentMetrics::Identification id;
  for (const auto& e : events) {
    if (e.kind == "identification" && e.message.rfind("excitation cut short", 0) != 0) id.message = e.message;
  }
  const auto num = [&](const char* pattern, double scale = 1.0) {
    std::smatch mt;
    return std::regex_search(id.message, mt, std::regex(pattern)) ? scale * std::stod(mt[1].str())
                                                                   : std::numeric_limits<double>::quiet_NaN();
  };
  id.bandwidth_radps = num(R"(inner loop ([0-9.]+) rad/s)");
  id.damping = num(R"(damping ([0-9.]+), delay)");
  id.delay_s = num(R"(delay ([0-9.]+) ms)", 1e-3);
  id.r2 = num(R"(fit r2 (-?[0-9.]+))");
  id.gain_share = num(R"(gains ([0-9.]+) Table I)");
  id.phase_margin_deg = num(R"(phase margin (-?[0-9.]+) deg)");
  id.gain_margin_db = num(R"(gain margin (-?[0-9.]+) dB)");
  id.pivot_compensation = id.message.find("pivot compensation on") != std::string::npos;
  return id;
}

std::string codeOf(const std::string& reason) {
  const auto c = reason.find(':');
  return c == std::string::npos ? reason : reason.substr(0, c);
}

Eigen::Vector3d vec(const nlohmann::json& j, const char* key) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (j.contains(key) && j[key].is_array() && j[key].size() == 3) {
    for (int i = 0; i < 3; ++i) v[i] = j[key][static_cast<std::size_t>(i)].get<double>();
  }
  return v;
}

struct Cols {
  const std::vector<double>*t, *state, *target, *fn;
  const std::vector<double>*p[3], *pr[3], *f[3], *tip[3];
  const std::vector<double>* good;
};

double meanOf(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double stdOf(const std::vector<double>& v) {
  if (v.size() < 2) return v.empty() ? kNaN : 0.0;
  const double m = meanOf(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size()));
}

/// Mean of the finite values of a figure over the measured targets.
template <class F>
double overMeasured(const std::vector<TargetMetrics>& ts, F f) {
  double s = 0.0;
  int n = 0;
  for (const auto& t : ts) {
    const double v = f(t);
    if (t.outcome == "measured" && std::isfinite(v)) {
      s += v;
      ++n;
    }
  }
  if (n > 0) return s / n;
  // Nothing measured: the first target's figure tells what happened.
  return ts.empty() ? kNaN : f(ts.front());
}

}  // namespace

ExperimentMetrics computeMetrics(const std::string& dir, const MetricsOptions& opt) {
  ExperimentMetrics m;
  const std::string flight_path = detail::logPath(dir, "flight.csv");
  const detail::CsvTable fl = detail::readCsv(flight_path);
  if (!fl.ok) {
    m.status = Status::ioError(fl.reason);
    return m;
  }
  for (const char* c : {"t_s", "state", "target_index", "px", "pr_x", "fx", "f_normal", "tip_x",
                        "ndt_good_stable"}) {
    if (!fl.has(c)) {
      m.status = Status::invalidInput(flight_path + ": missing column " + c);
      return m;
    }
  }
  const detail::CsvTable tr = detail::readCsv(dir + "/truth.csv");
  // truth_row[i]: the truth.csv row of flight row i (the same tick), or -1.
  std::vector<long> truth_row(fl.rows(), -1);
  bool truth = false;
  if (tr.ok && tr.rows() == fl.rows()) {
    for (std::size_t i = 0; i < fl.rows(); ++i) truth_row[i] = static_cast<long>(i);
    truth = true;
  } else if (tr.ok && tr.has("t_s") && fl.rows() > 0) {
    // Another rate: both logs' times are printed from the same tick times.
    const auto& ft = fl.col("t_s");
    const auto& tt = tr.col("t_s");
    std::size_t j = 0;
    for (std::size_t i = 0; i < ft.size(); ++i) {
      while (j < tt.size() && tt[j] < ft[i] - 1e-9) ++j;
      if (j < tt.size() && std::abs(tt[j] - ft[i]) <= 1e-9) {
        truth_row[i] = static_cast<long>(j);
        truth = true;
      }
    }
  }
  const std::vector<Event> events = readEvents(dir + "/events.jsonl");

  Cols c{};
  c.t = &fl.col("t_s");
  c.state = &fl.col("state");
  c.target = &fl.col("target_index");
  c.fn = &fl.col("f_normal");
  c.good = &fl.col("ndt_good_stable");
  const char* ax = "xyz";
  for (int i = 0; i < 3; ++i) {
    c.p[i] = &fl.col(std::string("p") + ax[i]);
    c.pr[i] = &fl.col(std::string("pr_") + ax[i]);
    c.f[i] = &fl.col(std::string("f") + ax[i]);
    c.tip[i] = &fl.col(std::string("tip_") + ax[i]);
  }
  const std::size_t n = fl.rows();
  auto st = [&](std::size_t i) { return static_cast<int>((*c.state)[i]); };
  auto inProcedure = [&](std::size_t i) { return st(i) >= 2 && st(i) <= 6; };
  auto err = [&](std::size_t i) {
    return Eigen::Vector3d((*c.pr[0])[i] - (*c.p[0])[i], (*c.pr[1])[i] - (*c.p[1])[i],
                           (*c.pr[2])[i] - (*c.p[2])[i]);
  };
  auto force = [&](std::size_t i) {
    return Eigen::Vector3d((*c.f[0])[i], (*c.f[1])[i], (*c.f[2])[i]);
  };
  // Flight row i's truth (only where hasTruth(i)).
  auto hasTruth = [&](std::size_t i) { return truth && truth_row[i] >= 0; };
  auto truthAt = [&](const char* col, std::size_t i) {
    return tr.col(col)[static_cast<std::size_t>(truth_row[i])];
  };
  auto truthForce = [&](std::size_t i) {
    return Eigen::Vector3d(truthAt("fx", i), truthAt("fy", i), truthAt("fz", i));
  };

  // --- whole procedure ------------------------------------------------------
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  std::size_t np = 0;
  double t_first = kNaN, t_last = kNaN;
  for (std::size_t i = 0; i < n; ++i) {
    if (!inProcedure(i)) continue;
    sq += err(i).cwiseAbs2();
    ++np;
    if (!std::isfinite(t_first)) t_first = (*c.t)[i];
    t_last = (*c.t)[i];
  }
  if (np > 0) m.rmse_m = (sq / static_cast<double>(np)).cwiseSqrt();
  m.procedure_duration_s = np > 0 ? t_last - t_first : 0.0;

  // --- per target -----------------------------------------------------------
  std::vector<double> target_t;  // start time of each target
  for (const auto& e : events) {
    if (e.kind != "target") continue;
    TargetMetrics t;
    t.index = e.raw.value("index", static_cast<int>(m.targets.size()));
    t.id = e.raw.value("id", "");
    t.position = vec(e.raw, "position");
    t.normal = vec(e.raw, "normal");
    if (t.normal.norm() > 0) t.normal.normalize();
    m.targets.push_back(t);
    target_t.push_back(e.t_s);
  }
  for (std::size_t k = 0; k < m.targets.size(); ++k) {
    TargetMetrics& t = m.targets[k];
    const double t0 = target_t[k];
    const double t1 = k + 1 < target_t.size() ? target_t[k + 1] : std::numeric_limits<double>::infinity();
    std::vector<double> fn, yz, ftruth, th_truth;
    long good = 0;
    double max_f = 0.0, max_ft = 0.0;
    double release_t = kNaN;
    bool attached_before = false;
    std::vector<std::size_t> detach_rows;
    for (std::size_t i = 0; i < n; ++i) {
      if (static_cast<int>((*c.target)[i]) != t.index) continue;
      if (inProcedure(i)) {
        max_f = std::max(max_f, force(i).norm());
        if (hasTruth(i)) max_ft = std::max(max_ft, truthForce(i).norm());
      }
      if (st(i) == static_cast<int>(InspectionState::Measure)) {
        fn.push_back((*c.fn)[i]);
        const Eigen::Vector3d d((*c.tip[0])[i] - t.position.x(), (*c.tip[1])[i] - t.position.y(),
                                (*c.tip[2])[i] - t.position.z());
        yz.push_back((d - t.normal.dot(d) * t.normal).norm());
        if ((*c.good)[i] > 0.5) ++good;
        if (hasTruth(i)) {
          ftruth.push_back(truthForce(i).dot(t.normal));
          if (truthAt("in_contact", i) > 0.5) th_truth.push_back(truthAt("thickness_truth_mm", i));
        }
      }
      if (st(i) == static_cast<int>(InspectionState::Detach)) {
        detach_rows.push_back(i);
        if (hasTruth(i)) {
          const bool att = truthAt("magnet_attached", i) > 0.5 || truthAt("in_contact", i) > 0.5;
          if (att) attached_before = true;
          else if (attached_before && !std::isfinite(release_t)) release_t = (*c.t)[i];
        }
      }
    }
    // The twist actually flown: the largest odometry yaw change from the
    // first Detach row (the step may fly less than it was asked, see
    // checkVehicle).
    t.detach_twist_deg = kNaN;
    if (!detach_rows.empty() && fl.has("yaw")) {
      const auto& yaw = fl.col("yaw");
      const double yaw0 = yaw[detach_rows.front()];
      double most = 0.0;
      for (const std::size_t i : detach_rows)
        most = std::max(most, std::abs(std::remainder(yaw[i] - yaw0, 2.0 * M_PI)));
      t.detach_twist_deg = most * 180.0 / M_PI;
    }
    const double dt = n > 1 ? ((*c.t)[n - 1] - (*c.t)[0]) / static_cast<double>(n - 1) : 0.0;
    t.measure_duration_s = static_cast<double>(fn.size()) * dt;
    t.measure_force_mean_n = meanOf(fn);
    t.measure_force_std_n = stdOf(fn);
    t.measure_force_p2p_n = fn.empty() ? kNaN
                                       : *std::max_element(fn.begin(), fn.end()) -
                                             *std::min_element(fn.begin(), fn.end());
    t.measure_force_truth_mean_n = meanOf(ftruth);
    t.measure_force_truth_std_n = truth ? stdOf(ftruth) : kNaN;
    t.contact_yz_error_m = meanOf(yz);
    t.contact_yz_error_max_m = yz.empty() ? kNaN : *std::max_element(yz.begin(), yz.end());
    t.good_stable_fraction = fn.empty() ? 0.0 : static_cast<double>(good) / static_cast<double>(fn.size());
    t.thickness_truth_mm = meanOf(th_truth);
    t.max_force_n = max_f;
    t.max_force_truth_n = truth ? max_ft : kNaN;
    // Re-convergence: first time after the release from which the tracking
    // error stays under the threshold for the rest of the Detach state.
    t.detach_reconverge_s = kNaN;
    if (std::isfinite(release_t)) {
      double conv_t = kNaN;
      for (std::size_t i : detach_rows) {
        if ((*c.t)[i] < release_t) continue;
        if (err(i).norm() >= opt.reconverge_threshold_m) conv_t = kNaN;
        else if (!std::isfinite(conv_t)) conv_t = (*c.t)[i];
      }
      if (std::isfinite(conv_t)) t.detach_reconverge_s = conv_t - release_t;
    }
    // Outcome: the first failure while this target was active, else measured.
    t.thickness_mm = kNaN;
    for (const auto& e : events) {
      if (e.t_s < t0 || e.t_s >= t1) continue;
      if (e.kind == "measurement" && e.raw.value("target_index", -1) == t.index) {
        t.thickness_mm = e.raw.value("thickness_mm", kNaN);
      }
      if (e.kind == "failure" && t.outcome_detail.empty()) t.outcome_detail = e.message;
    }
    if (!t.outcome_detail.empty()) t.outcome = codeOf(t.outcome_detail);
    else if (std::isfinite(t.thickness_mm)) t.outcome = "measured";
    else t.outcome = "incomplete";
  }

  // --- overall --------------------------------------------------------------
  const auto& ts = m.targets;
  m.contact_yz_error_m = overMeasured(ts, [](const TargetMetrics& t) { return t.contact_yz_error_m; });
  m.measure_force_mean_n = overMeasured(ts, [](const TargetMetrics& t) { return t.measure_force_mean_n; });
  m.measure_force_std_n = overMeasured(ts, [](const TargetMetrics& t) { return t.measure_force_std_n; });
  m.measure_force_p2p_n = overMeasured(ts, [](const TargetMetrics& t) { return t.measure_force_p2p_n; });
  m.measure_force_truth_std_n = overMeasured(ts, [](const TargetMetrics& t) { return t.measure_force_truth_std_n; });
  m.good_stable_fraction = overMeasured(ts, [](const TargetMetrics& t) { return t.good_stable_fraction; });
  m.thickness_mm = overMeasured(ts, [](const TargetMetrics& t) { return t.thickness_mm; });
  m.thickness_truth_mm = overMeasured(ts, [](const TargetMetrics& t) { return t.thickness_truth_mm; });
  m.detach_reconverge_s = overMeasured(ts, [](const TargetMetrics& t) { return t.detach_reconverge_s; });
  m.detach_twist_deg = overMeasured(ts, [](const TargetMetrics& t) { return t.detach_twist_deg; });
  m.max_force_n = 0.0;
  m.max_force_truth_n = 0.0;
  for (const auto& t : ts) {
    m.max_force_n = std::max(m.max_force_n, t.max_force_n);
    if (std::isfinite(t.max_force_truth_n)) m.max_force_truth_n = std::max(m.max_force_truth_n, t.max_force_truth_n);
  }
  if (!truth) m.max_force_truth_n = kNaN;
  m.identification = identificationOf(events);
  m.outcome = ts.empty() ? "no_target" : "success";
  for (const auto& t : ts) {
    if (t.outcome != "measured") {
      m.outcome = t.outcome;
      break;
    }
  }
  m.status = Status::success();
  return m;
}

std::string metricsToJson(const ExperimentMetrics& m) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  auto v3 = [&](const Eigen::Vector3d& v) { return json::array({num(v.x()), num(v.y()), num(v.z())}); };
  json j;
  j["ok"] = m.ok();
  if (!m.status.ok()) j["reason"] = m.status.reason();
  j["rmse_m"] = v3(m.rmse_m);
  j["procedure_duration_s"] = num(m.procedure_duration_s);
  j["contact_yz_error_m"] = num(m.contact_yz_error_m);
  j["measure_force_mean_n"] = num(m.measure_force_mean_n);
  j["measure_force_std_n"] = num(m.measure_force_std_n);
  j["measure_force_p2p_n"] = num(m.measure_force_p2p_n);
  j["measure_force_truth_std_n"] = num(m.measure_force_truth_std_n);
  j["good_stable_fraction"] = num(m.good_stable_fraction);
  j["thickness_mm"] = num(m.thickness_mm);
  j["thickness_truth_mm"] = num(m.thickness_truth_mm);
  j["detach_reconverge_s"] = num(m.detach_reconverge_s);
  j["detach_twist_deg"] = num(m.detach_twist_deg);
  j["max_force_n"] = num(m.max_force_n);
  j["max_force_truth_n"] = num(m.max_force_truth_n);
  j["outcome"] = m.outcome;
  if (m.identification.message.empty()) {
    j["identification"] = nullptr;
  } else {
    const auto& id = m.identification;
    j["identification"] = {{"message", id.message},
                           {"bandwidth_radps", num(id.bandwidth_radps)},
                           {"damping", num(id.damping)},
                           {"delay_s", num(id.delay_s)},
                           {"r2", num(id.r2)},
                           {"gain_share", num(id.gain_share)},
                           {"phase_margin_deg", num(id.phase_margin_deg)},
                           {"gain_margin_db", num(id.gain_margin_db)},
                           {"pivot_compensation", id.pivot_compensation}};
  }
  json ts = json::array();
  for (const auto& t : m.targets) {
    ts.push_back({{"index", t.index},
                  {"id", t.id},
                  {"position", v3(t.position)},
                  {"normal", v3(t.normal)},
                  {"outcome", t.outcome},
                  {"outcome_detail", t.outcome_detail},
                  {"measure_duration_s", num(t.measure_duration_s)},
                  {"contact_yz_error_m", num(t.contact_yz_error_m)},
                  {"contact_yz_error_max_m", num(t.contact_yz_error_max_m)},
                  {"measure_force_mean_n", num(t.measure_force_mean_n)},
                  {"measure_force_std_n", num(t.measure_force_std_n)},
                  {"measure_force_p2p_n", num(t.measure_force_p2p_n)},
                  {"measure_force_truth_mean_n", num(t.measure_force_truth_mean_n)},
                  {"measure_force_truth_std_n", num(t.measure_force_truth_std_n)},
                  {"good_stable_fraction", num(t.good_stable_fraction)},
                  {"thickness_mm", num(t.thickness_mm)},
                  {"thickness_truth_mm", num(t.thickness_truth_mm)},
                  {"detach_reconverge_s", num(t.detach_reconverge_s)},
                  {"detach_twist_deg", num(t.detach_twist_deg)},
                  {"max_force_n", num(t.max_force_n)},
                  {"max_force_truth_n", num(t.max_force_truth_n)}});
  }
  j["targets"] = ts;
  return j.dump(2);
}

ExperimentMetrics writeMetrics(const std::string& out_dir, const MetricsOptions& options) {
  ExperimentMetrics m;
  try {
    m = computeMetrics(out_dir, options);
    std::ofstream f(out_dir + "/metrics.json");
    if (!f) {
      m.status = Status::ioError("cannot write " + out_dir + "/metrics.json");
      return m;
    }
    f << metricsToJson(m) << '\n';
  } catch (const std::exception& e) {
    m.status = Status::internal(std::string("metrics: ") + e.what());
  }
  return m;
}

}  // namespace aerondt::mission
