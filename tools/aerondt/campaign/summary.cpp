#include "campaign/summary.hpp"

#include "campaign/layout.hpp"

#include "aerondt/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>

namespace aerondt::campaign {

using nlohmann::json;

namespace {

std::string cell(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); }

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// Percentile by linear interpolation between order statistics.
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double x = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - static_cast<double>(i)) * (v[j] - v[i]);
}

std::vector<std::string> drawnColumns(const std::vector<RunRecord>& runs) {
  std::vector<std::string> cols;
  for (const auto& r : runs)
    for (const auto& [n, v] : r.spec.drawn)
      if (std::find(cols.begin(), cols.end(), n) == cols.end()) cols.push_back(n);
  return cols;
}

double drawn(const RunRecord& r, const std::string& c) {
  for (const auto& [n, v] : r.spec.drawn)
    if (n == c) return v;
  return std::nan("");
}

/// The short class of an unsafe reason ("cage contact 12 N > 5 N at ..." -> "cage contact force").
std::string unsafeClass(const std::string& why) {
  if (why.rfind("timeout", 0) == 0) return "timeout";
  if (why.rfind("crash", 0) == 0) return "crash";
  if (why.rfind("cage contact for", 0) == 0) return "cage contact duration";
  if (why.rfind("cage contact", 0) == 0) return "cage contact force";
  if (why.rfind("true contact force", 0) == 0) return "true force above MaxForce";
  return "other: " + why;
}

/// A run's not-measured targets by class, most first: "3 x no_contact in
/// MoveForward; 1 x infeasible".
std::string notMeasuredText(const RunRecord& r) {
  std::map<std::string, int> n;
  for (const auto& t : r.targets)
    if (!t.measured) ++n[t.why];
  std::vector<std::pair<std::string, int>> v(n.begin(), n.end());
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (const auto& [why, k] : v) out += fmt::format("{}{} x {}", out.empty() ? "" : "; ", k, why);
  return out;
}

int severity(const RunRecord& r) {
  if (r.unsafe) return 3;
  if (r.silent_failure) return 2;
  return r.outcome == "failed" ? 1 : 0;
}

}  // namespace

void writeCampaignCsv(const std::string& path, const std::vector<RunRecord>& runs) {
  std::ofstream out(path);
  if (!out) throw ConfigError(path, 0, "cannot write");
  const auto cols = drawnColumns(runs);
  out << "index,seed";
  for (const auto& c : cols) out << ',' << c;
  out << ",exit_code,targets_measured,targets_total,outcome,unsafe,unsafe_why,silent_failure";
  for (const auto& c : metricColumns()) out << ',' << c;
  out << ",unsafe_target,unsafe_state,end_reason,not_measured_why\n";
  for (const auto& r : runs) {
    out << r.spec.index << ',' << r.spec.seed;
    for (const auto& c : cols) out << ',' << cell(drawn(r, c));
    out << ',' << r.process.exit_code << ',' << r.targets_measured << ',' << r.targets_total << ','
        << r.outcome << ',' << (r.unsafe ? 1 : 0) << ',' << quoted(r.unsafe_why) << ','
        << (r.silent_failure ? 1 : 0);
    for (const auto& c : metricColumns()) out << ',' << cell(metric(r, c));
    out << ',' << quoted(r.unsafe_target) << ',' << quoted(r.unsafe_state) << ','
        << quoted(r.end_reason) << ',' << quoted(notMeasuredText(r)) << '\n';
  }
}

json summarize(const CampaignInfo& info, const std::vector<RunRecord>& runs) {
  int measured = 0, total = 0, fully = 0, unsafe = 0, silent = 0, failed = 0;
  std::map<std::string, int> why;
  std::map<std::string, int> where;  ///< "target in state" of the first truth violation
  std::map<std::string, int> not_measured, ended_by;
  json per_target = json::object();
  for (const auto& r : runs) {
    for (const auto& t : r.targets) {
      if (!t.measured) ++not_measured[t.why];
      json& e = per_target[t.id.empty() ? std::string("(unnamed)") : t.id];
      if (!e.is_object()) e = {{"measured", 0}, {"total", 0}, {"unsafe", 0}};
      e["total"] = e["total"].get<int>() + 1;
      if (t.measured) e["measured"] = e["measured"].get<int>() + 1;
      if (r.unsafe && t.id == r.unsafe_target) e["unsafe"] = e["unsafe"].get<int>() + 1;
    }
    if (!r.end_reason.empty() && r.end_reason != "success") ++ended_by[r.end_reason];
    measured += r.targets_measured;
    total += r.targets_total;
    fully += r.outcome == "measured" ? 1 : 0;
    failed += r.outcome == "failed" ? 1 : 0;
    silent += r.silent_failure ? 1 : 0;
    if (r.unsafe) {
      ++unsafe;
      std::map<std::string, bool> seen;  // count each class once per run
      std::string rest = r.unsafe_why;
      for (std::size_t at = 0; at != std::string::npos;) {
        const std::size_t sep = rest.find("; ", at);
        const std::string part = rest.substr(at, sep == std::string::npos ? std::string::npos : sep - at);
        seen[unsafeClass(part)] = true;
        at = sep == std::string::npos ? sep : sep + 2;
      }
      for (const auto& [k, v] : seen) ++why[k];
      if (!r.unsafe_state.empty()) {
        ++where[(r.unsafe_target.empty() ? std::string("between targets") : r.unsafe_target) + " in " +
                r.unsafe_state];
      }
    }
  }
  json metrics = json::object();
  for (const auto& c : metricColumns()) {
    if (c == "wall_s") continue;  // timing, below: it differs between machines
    std::vector<double> v;
    for (const auto& r : runs)
      if (std::isfinite(metric(r, c))) v.push_back(metric(r, c));
    metrics[c] = {{"n", v.size()},
                  {"p5", jnum(percentile(v, 0.05))},
                  {"p50", jnum(percentile(v, 0.5))},
                  {"p95", jnum(percentile(v, 0.95))},
                  {"max", jnum(v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()))}};
  }
  std::vector<const RunRecord*> order;
  for (const auto& r : runs)
    if (severity(r) > 0) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const RunRecord* a, const RunRecord* b) {
    if (severity(*a) != severity(*b)) return severity(*a) > severity(*b);
    const double fa = std::isfinite(a->peak_true_force_n) ? a->peak_true_force_n : 1e9;
    const double fb = std::isfinite(b->peak_true_force_n) ? b->peak_true_force_n : 1e9;
    return fa > fb;
  });
  json worst = json::array();
  for (std::size_t i = 0; i < order.size() && i < 10; ++i) {
    const RunRecord& r = *order[i];
    json drawn_values = json::object();
    for (const auto& [n, v] : r.spec.drawn) drawn_values[n] = v;
    worst.push_back({{"index", r.spec.index},
                     {"seed", r.spec.seed},
                     {"outcome", r.outcome},
                     {"silent_failure", r.silent_failure},
                     {"why", r.unsafe ? r.unsafe_why : fmt::format("{} of {} targets measured, exit code {}", r.targets_measured, r.targets_total, r.process.exit_code)},
                     {"peak_true_force_n", jnum(r.peak_true_force_n)},
                     {"drawn", drawn_values},
                     {"command", shellLine(r.spec.argv)}});
  }
  std::vector<double> wall;
  for (const auto& r : runs) wall.push_back(r.process.wall_s);
  const double n = static_cast<double>(std::max<std::size_t>(runs.size(), 1));
  return {{"mission", info.mission},
          {"vary", info.vary},
          {"seed", info.seed},
          {"runs", runs.size()},
          {"targets_measured", measured},
          {"targets_total", total},
          {"measured_fraction", jnum(total > 0 ? static_cast<double>(measured) / total : std::nan(""))},
          {"runs_measured", fully},
          {"runs_measured_fraction", static_cast<double>(fully) / n},
          {"runs_failed", failed},
          {"unsafe", unsafe},
          {"unsafe_why", why},
          {"unsafe_at", where},
          {"not_measured_why", not_measured},
          {"runs_ended_by", ended_by},
          {"targets", per_target},
          {"silent_failures", silent},
          {"metrics", metrics},
          {"worst", worst},
          {"timing", {{"wall_s_p50", jnum(percentile(wall, 0.5))},
                      {"wall_s_p95", jnum(percentile(wall, 0.95))},
                      {"wall_s_sum", std::accumulate(wall.begin(), wall.end(), 0.0)}}}};
}

void writeSummaryJson(const std::string& path, const json& summary) {
  std::ofstream out(path);
  out << summary.dump(2) << "\n";
  if (!out) throw ConfigError(path, 0, "cannot write");
}

void writeCampaignInfo(const std::string& dir, const CampaignInfo& info) {
  std::ofstream out(dir + "/campaign.json");
  out << json{{"mission", info.mission}, {"vary", info.vary}, {"runs", info.runs}, {"seed", info.seed}}.dump(2) << "\n";
}

CampaignInfo readCampaignInfo(const std::string& dir) {
  CampaignInfo c;
  const auto j = readJsonFile(dir + "/campaign.json");
  if (!j) return c;
  try {
    c.mission = j->value("mission", "");
    c.vary = j->value("vary", "");
    c.runs = j->value("runs", 0);
    c.seed = j->value("seed", std::uint64_t{1});
  } catch (const json::exception&) {  // a field of the wrong type: the defaults
  }
  return c;
}

}  // namespace aerondt::campaign
