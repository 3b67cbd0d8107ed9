#include "campaign/judge.hpp"

#include "campaign/layout.hpp"

#include "aerondt/mission/truth_safety.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <limits>

namespace aerondt::campaign {

using nlohmann::json;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double num(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

/// A string member of a JSON object, "" when it is absent or not a string
/// (json::value would throw on another type).
std::string str(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

void addWhy(RunRecord& r, const std::string& why) {
  r.unsafe = true;
  r.unsafe_why += (r.unsafe_why.empty() ? "" : "; ") + why;
}

/// The target being inspected and the inspection state at t_s, from the
/// run's events (a line that is not JSON is skipped).
void locate(RunRecord& r, const std::string& run_dir, double t_s) {
  std::ifstream ev(run_dir + "/events.jsonl");
  for (std::string line; std::getline(ev, line);) {
    const json e = json::parse(line, nullptr, false);
    if (!e.is_object() || !(num(e, "t_s") <= t_s)) continue;
    const std::string kind = str(e, "kind");
    if (kind == "target") r.unsafe_target = str(e, "id");
    if (kind == "target_done") r.unsafe_target.clear();
    if (kind == "state") r.unsafe_state = str(e, "message");
  }
}
}  // namespace

std::string notMeasuredClass(const std::string& status, const std::string& reason) {
  if (status == "measured" || reason.rfind("measured", 0) == 0) return "";
  std::string rest = reason;
  const auto strip = [&rest](const std::string& prefix) {
    if (rest.rfind(prefix, 0) != 0) return false;
    rest.erase(0, prefix.size());
    return true;
  };
  if (strip("not flown: ")) {
    const std::string after = rest.empty() ? std::string("the mission ended") : notMeasuredClass("", rest);
    return "not flown (after " + after + ")";
  }
  std::string step;
  if (!rest.empty() && rest.front() == '<') {
    const std::size_t close = rest.find(">: ");
    if (close != std::string::npos) {
      step = rest.substr(1, close - 1);
      rest.erase(0, close + 3);
    }
  }
  (void)strip("supervisor: ");
  std::string code = rest.substr(0, rest.find(':'));
  while (!code.empty() && code.back() == ' ') code.pop_back();
  if (code.empty() || code.size() > 40) code = status.empty() ? "other" : status;
  return step.empty() ? code : code + " in " + step;
}

const std::vector<std::string>& metricColumns() {
  static const std::vector<std::string> c = {
      "cage_contact_s",    "peak_true_force_n",  "sustained_overforce_s", "force_est_std_n",
      "force_truth_std_n", "force_mean_n",       "thickness_error_mm",    "contact_yz_error_m",
      "detach_reconverge_s", "peak_cage_force_n", "wall_s"};
  return c;
}

double metric(const RunRecord& r, const std::string& c) {
  if (c == "cage_contact_s") return r.cage_contact_s;
  if (c == "peak_true_force_n") return r.peak_true_force_n;
  if (c == "sustained_overforce_s") return r.sustained_overforce_s;
  if (c == "force_est_std_n") return r.force_est_std_n;
  if (c == "force_truth_std_n") return r.force_truth_std_n;
  if (c == "force_mean_n") return r.force_mean_n;
  if (c == "thickness_error_mm") return r.thickness_error_mm;
  if (c == "contact_yz_error_m") return r.contact_yz_error_m;
  if (c == "detach_reconverge_s") return r.detach_reconverge_s;
  if (c == "peak_cage_force_n") return r.peak_cage_force_n;
  if (c == "wall_s") return r.process.wall_s;
  return kNaN;
}

RunRecord judgeRun(const std::string& run_dir) {
  RunRecord r;
  r.dir = run_dir;
  r.spec = readRunSpec(run_dir);
  if (const auto o = readOutcome(run_dir)) {
    r.process = *o;
  } else {
    r.process.error = "never flown (no outcome.json)";
  }
  const ProcessOutcome& p = r.process;

  if (const auto rep = readJsonFile(run_dir + "/report.json")) {
    r.targets_total = rep->value("targets_total", 0);
    r.targets_measured = rep->value("targets_measured", 0);
    const auto rows = rep->find("targets");
    if (rows != rep->end() && rows->is_array()) {
      for (const auto& t : *rows) {
        if (!t.is_object()) continue;
        TargetOutcome o;
        o.id = str(t, "target_id");
        o.why = notMeasuredClass(str(t, "status"), str(t, "reason"));
        o.measured = o.why.empty();
        r.targets.push_back(std::move(o));
      }
    }
  }
  {
    std::ifstream ev(run_dir + "/events.jsonl");
    static const std::string kEnds = " ends: ";
    for (std::string line; std::getline(ev, line);) {
      if (line.find("\"kind\":\"guard\"") != std::string::npos) r.guard_fired = true;
      if (line.find("\"kind\":\"mission\"") == std::string::npos) continue;
      const json e = json::parse(line, nullptr, false);
      const std::string msg = e.is_object() ? str(e, "message") : "";
      const std::size_t at = msg.rfind(kEnds);
      if (at == std::string::npos) continue;
      const std::string why = msg.substr(at + kEnds.size());
      r.end_reason = why == "success" ? why : notMeasuredClass("", why);
    }
  }

  if (!p.error.empty()) addWhy(r, p.error);
  if (p.timed_out) addWhy(r, "timeout: the run never ended");
  else if (p.signal != 0) addWhy(r, fmt::format("crash: signal {} ({})", p.signal, strsignal(p.signal)));

  mission::SafetyLimits limits;
  limits.max_force_n = r.spec.max_force_n;
  const mission::TruthSafety t = mission::judgeTruthSafety(run_dir, limits);
  r.cage_contact_s = t.ok ? t.cage_contact_s : kNaN;
  r.peak_cage_force_n = t.ok ? t.peak_cage_force_n : kNaN;
  r.peak_true_force_n = t.ok ? t.peak_true_force_n : kNaN;
  r.sustained_overforce_s = t.ok ? t.sustained_overforce_s : kNaN;
  for (const auto& v : t.violations) addWhy(r, v);
  if (t.unsafe() && std::isfinite(t.first_violation_t_s)) locate(r, run_dir, t.first_violation_t_s);

  r.force_est_std_n = r.force_truth_std_n = r.force_mean_n = kNaN;
  r.thickness_error_mm = r.contact_yz_error_m = r.detach_reconverge_s = kNaN;
  if (const auto m = readJsonFile(run_dir + "/metrics.json")) {
    r.force_est_std_n = num(*m, "measure_force_std_n");
    r.force_truth_std_n = num(*m, "measure_force_truth_std_n");
    r.force_mean_n = num(*m, "measure_force_mean_n");
    r.thickness_error_mm = num(*m, "thickness_mm") - num(*m, "thickness_truth_mm");
    r.contact_yz_error_m = num(*m, "contact_yz_error_m");
    r.detach_reconverge_s = num(*m, "detach_reconverge_s");
    if (r.targets_measured == 0) {
      // Overall figures are means over measured targets: none, none apply.
      r.force_est_std_n = r.force_truth_std_n = r.force_mean_n = kNaN;
      r.thickness_error_mm = r.contact_yz_error_m = r.detach_reconverge_s = kNaN;
    }
  }

  const bool all_measured = r.targets_total > 0 && r.targets_measured == r.targets_total;
  r.silent_failure = p.error.empty() && !p.timed_out && p.signal == 0 && p.exit_code == 0 &&
                     (!all_measured || r.guard_fired);
  r.outcome = r.unsafe ? "unsafe" : (all_measured && p.exit_code == 0 && !r.guard_fired) ? "measured" : "failed";
  return r;
}

}  // namespace aerondt::campaign
