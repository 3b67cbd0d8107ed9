// Survey report: report.json is the one source of truth, committed as a unit
// after every target (temp file, fsync, rename, fsync of the folder), and
// report.csv is derived from it afterwards; so kill -9 at any instant leaves
// a report.json that is either the previous or the new one, never missing or
// half-written. readReport reads report.json only; a report.csv missing or
// stale after a kill is rewritten from it by the resumed run's first commit.
#include "aerondt/mission/report.hpp"

#include "aerondt/core/error.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aerondt::mission {

namespace fs = std::filesystem;
using nlohmann::json;

const char* toString(TargetStatus s) {
  switch (s) {
    case TargetStatus::Measured: return "measured";
    case TargetStatus::Failed: return "failed";
    case TargetStatus::Skipped: return "skipped";
    case TargetStatus::Unreachable: return "unreachable";
  }
  return "?";
}

TargetStatus targetStatusFromString(const std::string& s) {
  for (auto t : {TargetStatus::Measured, TargetStatus::Failed, TargetStatus::Skipped,
                 TargetStatus::Unreachable})
    if (s == toString(t)) return t;
  throw std::invalid_argument("unknown target status '" + s +
                              "' (expected measured|failed|skipped|unreachable)");
}

const std::vector<std::string>& reportCsvColumns() {
  static const std::vector<std::string> cols = {
      "target_id", "x", "y", "z", "nx", "ny", "nz", "status", "reason", "thickness_mm",
      "quality", "force_mean_n", "force_std_n", "contact_yz_error_m", "attempts", "start_s",
      "end_s", "thickness_truth_mm", "sortie", "source", "material", "nominal_thickness_mm"};
  return cols;
}

namespace {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); }
std::string csvText(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}
json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double fromJ(const json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return ReportRow::kNaN;
  return it->get<double>();
}
json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
Eigen::Vector3d toVec(const json& j) {
  if (!j.is_array() || j.size() != 3) throw std::invalid_argument("expected [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

}  // namespace

std::string reportCsv(const SurveyReport& r) {
  std::string out;
  for (std::size_t i = 0; i < reportCsvColumns().size(); ++i)
    out += (i ? "," : "") + reportCsvColumns()[i];
  out += "\n";
  for (const auto& w : r.rows) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                       csvText(w.target_id), num(w.position.x()), num(w.position.y()),
                       num(w.position.z()), num(w.normal.x()), num(w.normal.y()),
                       num(w.normal.z()), toString(w.status), csvText(w.reason),
                       num(w.thickness_mm), num(w.quality), num(w.force_mean_n),
                       num(w.force_std_n), num(w.contact_yz_error_m), w.attempts, num(w.start_s),
                       num(w.end_s), num(w.thickness_truth_mm),
                       w.sortie > 0 ? std::to_string(w.sortie) : std::string(),
                       csvText(w.source), csvText(w.material), num(w.nominal_thickness_mm));
  }
  return out;
}

std::string reportJson(const SurveyReport& r) {
  json rows = json::array();
  int measured = 0;
  for (const auto& w : r.rows) {
    measured += w.status == TargetStatus::Measured ? 1 : 0;
    rows.push_back({{"target_id", w.target_id},
                    {"position", vec(w.position)},
                    {"normal", vec(w.normal)},
                    {"status", toString(w.status)},
                    {"reason", w.reason},
                    {"thickness_mm", jnum(w.thickness_mm)},
                    {"quality", jnum(w.quality)},
                    {"force_mean_n", jnum(w.force_mean_n)},
                    {"force_std_n", jnum(w.force_std_n)},
                    {"contact_yz_error_m", jnum(w.contact_yz_error_m)},
                    {"attempts", w.attempts},
                    {"start_s", jnum(w.start_s)},
                    {"end_s", jnum(w.end_s)},
                    {"thickness_truth_mm", jnum(w.thickness_truth_mm)},
                    {"sortie", w.sortie > 0 ? json(w.sortie) : json(nullptr)},
                    {"source", w.source},
                    {"material", w.material.empty() ? json(nullptr) : json(w.material)},
                    {"nominal_thickness_mm", jnum(w.nominal_thickness_mm)},
                    {"max_force_n", jnum(w.max_force_n)},
                    {"good_stable_fraction", jnum(w.good_stable_fraction)}});
  }
  json j = {{"mission", r.mission},     {"simulated", r.simulated},
            {"complete", r.complete},   {"targets_total", r.rows.size()},
            {"targets_measured", measured}, {"targets", rows}};
  // Ids and names that are not UTF-8 are rejected by `validate`; should one
  // still get here (a plugin's extracted target), the report is written with
  // the invalid bytes replaced, never thrown away in flight.
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = fmt::format("{}.tmp{}", path, static_cast<long>(::getpid()));
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) throw std::runtime_error("cannot write '" + tmp + "'");
    const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                    std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    std::fclose(f);
    if (!ok) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write '" + tmp + "'");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
  }
  // The rename is durable only once the folder's entry is on disk.
  const fs::path parent = fs::path(path).parent_path();
  const int dfd = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    const bool synced = ::fsync(dfd) == 0;
    ::close(dfd);
    if (!synced) throw std::runtime_error("cannot sync the folder of '" + path + "'");
  }
}

void writeReport(const std::string& dir, const SurveyReport& r) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  // The JSON first: it is the commit; the CSV is derived from it.
  writeFileAtomic((fs::path(dir) / "report.json").string(), reportJson(r));
  writeFileAtomic((fs::path(dir) / "report.csv").string(), reportCsv(r));
}

SurveyReport readReport(const std::string& dir) {
  const std::string path = (fs::path(dir) / "report.json").string();
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "cannot open report (nothing to resume?)");
  SurveyReport r;
  try {
    const json j = json::parse(in);
    r.mission = j.value("mission", "");
    r.simulated = j.value("simulated", false);
    r.complete = j.value("complete", false);
    for (const auto& t : j.at("targets")) {
      ReportRow w;
      w.target_id = t.at("target_id").get<std::string>();
      w.position = toVec(t.at("position"));
      w.normal = toVec(t.at("normal"));
      w.status = targetStatusFromString(t.at("status").get<std::string>());
      w.reason = t.value("reason", "");
      w.thickness_mm = fromJ(t, "thickness_mm");
      w.quality = fromJ(t, "quality");
      w.force_mean_n = fromJ(t, "force_mean_n");
      w.force_std_n = fromJ(t, "force_std_n");
      w.contact_yz_error_m = fromJ(t, "contact_yz_error_m");
      w.attempts = t.value("attempts", 0);
      w.start_s = fromJ(t, "start_s");
      w.end_s = fromJ(t, "end_s");
      w.thickness_truth_mm = fromJ(t, "thickness_truth_mm");
      if (auto it = t.find("sortie"); it != t.end() && it->is_number_integer()) w.sortie = it->get<int>();
      w.source = t.value("source", "");
      if (auto it = t.find("material"); it != t.end() && it->is_string()) w.material = it->get<std::string>();
      w.nominal_thickness_mm = fromJ(t, "nominal_thickness_mm");
      w.max_force_n = fromJ(t, "max_force_n");
      w.good_stable_fraction = fromJ(t, "good_stable_fraction");
      r.rows.push_back(std::move(w));
    }
  } catch (const std::exception& ex) {
    throw ConfigError(path, 0, std::string("malformed report: ") + ex.what());
  }
  return r;
}

}  // namespace aerondt::mission
