// The page's data: report.json's targets as written (fields this code does
// not know, e.g. a sortie or where a target came from, are kept and shown),
// with each target's trace, events and A-scan added, a summary, and the map
// cloud quantized to 16 bits per axis. Serialized so that nothing in it can
// end the <script> element it is embedded in.
#include "report_html/report_html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

namespace aerondt::report_html {

using nlohmann::json;

namespace {

double finiteOr(const json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return fallback;
  const double v = it->get<double>();
  return std::isfinite(v) ? v : fallback;
}

/// Rounded for the page (3 decimals are well below what a plot shows); NaN is null.
json r3(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::round(v * 1000.0) / 1000.0;
}

json traceJson(const Trace& tr) {
  json t = json::array(), f = json::array(), ft = json::array(), st = json::array(),
       ndt = json::array(), good = json::array();
  const double t0 = tr.t_s.empty() ? 0.0 : tr.t_s.front();
  for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
    t.push_back(r3(tr.t_s[i] - t0));
    f.push_back(i < tr.force_n.size() ? r3(tr.force_n[i]) : json(nullptr));
    if (!tr.force_truth_n.empty()) ft.push_back(i < tr.force_truth_n.size() ? r3(tr.force_truth_n[i]) : json(nullptr));
    st.push_back(i < tr.state.size() ? tr.state[i] : 0);
    ndt.push_back(i < tr.ndt_mm.size() ? r3(tr.ndt_mm[i]) : json(nullptr));
    good.push_back(i < tr.good_stable.size() ? tr.good_stable[i] : 0);
  }
  json j = {{"t0", r3(t0)}, {"t", t},       {"f", f},
            {"state", st},  {"ndt", ndt},   {"good", good},
            {"rows_in", tr.rows_in}, {"points", tr.t_s.size()}, {"log", tr.log}};
  if (!tr.force_truth_n.empty()) j["ft"] = ft;
  return j;
}

json cloudJson(const MapCloud& c) {
  json j = {{"count", c.points.size()}, {"points_in", c.points_in}, {"source", c.source},
            {"note", c.note}};
  if (c.points.empty()) return j;
  Eigen::Vector3f lo = c.points.front(), hi = c.points.front();
  for (const auto& p : c.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3f span = (hi - lo).cwiseMax(Eigen::Vector3f::Constant(1e-6f));
  std::vector<std::uint8_t> bytes;
  bytes.reserve(c.points.size() * 6);
  for (const auto& p : c.points) {
    for (int k = 0; k < 3; ++k) {
      const float u = std::clamp((p[k] - lo[k]) / span[k], 0.0f, 1.0f);
      const auto q = static_cast<std::uint16_t>(std::lround(u * 65535.0f));
      bytes.push_back(static_cast<std::uint8_t>(q & 0xff));  // little-endian
      bytes.push_back(static_cast<std::uint8_t>(q >> 8));
    }
  }
  j["min"] = {lo.x(), lo.y(), lo.z()};
  j["max"] = {hi.x(), hi.y(), hi.z()};
  j["q16"] = base64(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return j;
}

json summaryJson(const json& report, const ModelInputs& in) {
  std::map<std::string, int> counts = {{"measured", 0}, {"failed", 0}, {"skipped", 0}, {"unreachable", 0}};
  json thinnest = nullptr, thickest = nullptr;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0;
  int n_thick = 0;
  double max_end = -1.0;
  std::set<std::string> sorties;
  const json targets = report.value("targets", json::array());
  for (const auto& t : targets) {
    const std::string status = t.value("status", "");
    ++counts[status];
    max_end = std::max(max_end, finiteOr(t, "end_s", -1.0));
    if (const auto s = t.find("sortie"); s != t.end() && !s->is_null()) sorties.insert(s->dump());
    if (status != "measured") continue;
    const double mm = finiteOr(t, "thickness_mm", std::numeric_limits<double>::quiet_NaN());
    if (!std::isfinite(mm)) continue;
    const json where = {{"target_id", t.value("target_id", "")},
                        {"thickness_mm", mm},
                        {"position", t.value("position", json::array())}};
    if (mm < lo) lo = mm, thinnest = where;
    if (mm > hi) hi = mm, thickest = where;
    sum += mm;
    ++n_thick;
  }
  json s = {{"total", targets.size()}, {"thinnest", thinnest}, {"thickest", thickest},
            {"mean_thickness_mm", n_thick ? json(sum / n_thick) : json(nullptr)}};
  for (const auto& [k, v] : counts) s[k] = v;
  // Flight time: the logs' if known, else the last target's end.
  s["flight_time_s"] = in.flight_time_s >= 0.0 ? json(in.flight_time_s)
                       : max_end >= 0.0        ? json(max_end)
                                               : json(nullptr);
  s["flight_time_from"] = in.flight_time_s >= 0.0 ? "flight log" : "report";
  // Sorties: the report's own figure if it has one, else the distinct
  // per-target values; null when the run knows no sorties.
  json sortie_count = nullptr;
  if (const auto it = report.find("sorties"); it != report.end() && !it->is_null()) {
    sortie_count = it->is_array() ? json(it->size()) : *it;
  } else if (!sorties.empty()) {
    sortie_count = sorties.size();
  }
  s["sorties"] = sortie_count;
  return s;
}

}  // namespace

json buildModel(const ModelInputs& in) {
  // A report that is not an object, or targets that are not objects, are left out, not thrown on.
  json report = in.report.is_object() ? in.report : json::object();
  if (!report.contains("targets") || !report["targets"].is_array()) report["targets"] = json::array();
  json& all = report["targets"];
  all.erase(std::remove_if(all.begin(), all.end(), [](const json& t) { return !t.is_object(); }), all.end());
  json targets = json::array();
  for (const auto& t : all) {
    json m = t;  // every field as written, known or not
    const std::string id = t.value("target_id", "");
    if (const auto it = in.traces.find(id); it != in.traces.end() && !it->second.t_s.empty())
      m["trace"] = traceJson(it->second);
    if (const auto it = in.events.find(id); it != in.events.end()) m["events"] = it->second;
    if (const auto it = in.ascans.find(id); it != in.ascans.end()) {
      json samples = json::array();
      for (float v : it->second.samples) samples.push_back(r3(v));
      m["ascan"] = {{"t_s", it->second.t_s}, {"sample_rate_hz", it->second.sample_rate_hz},
                    {"samples", samples}};
    }
    targets.push_back(std::move(m));
  }
  json report_fields = json::object();  // top-level fields other than the targets
  for (auto it = report.begin(); it != report.end(); ++it)
    if (it.key() != "targets") report_fields[it.key()] = it.value();
  json model = {{"mission", report.value("mission", "")},
                {"simulated", report.value("simulated", false)},
                {"complete", report.value("complete", false)},
                {"report", report_fields},
                {"summary", summaryJson(report, in)},
                {"targets", targets},
                {"cloud", cloudJson(in.cloud)},
                {"notes", in.notes}};
  if (!in.experiment_png.empty()) model["experiment_png"] = in.experiment_png;
  return model;
}

std::string base64(std::string_view bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::size_t n = bytes.size();
  const auto b = [&](std::size_t i) -> std::uint32_t {
    return i < n ? static_cast<unsigned char>(bytes[i]) : 0u;
  };
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t v = (b(i) << 16) | (b(i + 1) << 8) | b(i + 2);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < n ? k[(v >> 6) & 63] : '=';
    out += i + 2 < n ? k[v & 63] : '=';
  }
  return out;
}

std::string scriptJson(const json& j) {
  const std::string raw = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(raw.size() + raw.size() / 16);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const char c = raw[i];
    // '<', '>' and '&' only occur inside strings in JSON, where \u escapes
    // mean the same; U+2028/2029 (E2 80 A8/A9) are line ends to old JS parsers.
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else if (c == '\xE2' && i + 2 < raw.size() && raw[i + 1] == '\x80' &&
             (raw[i + 2] == '\xA8' || raw[i + 2] == '\xA9')) {
      out += raw[i + 2] == '\xA8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::string htmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string inlineScript(const std::string& source) {
  // Inside a <script> element the HTML parser ends the element at "</script"
  // (any case) and treats "<!--" specially; in JavaScript source (strings,
  // regular expressions, comments) "<\/" and "<\!" mean the same.
  std::string out;
  out.reserve(source.size());
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (source[i] == '<' && i + 1 < source.size()) {
      if (source[i + 1] == '/') {
        std::string word = source.substr(i + 2, 6);
        std::transform(word.begin(), word.end(), word.begin(),
                       [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
        if (word == "script") {
          out += "<\\/";
          ++i;
          continue;
        }
      }
      if (source.compare(i, 4, "<!--") == 0) {
        out += "<\\!";
        ++i;
        continue;
      }
    }
    out += source[i];
  }
  return out;
}

std::vector<Eigen::Vector3f> subsample(const std::vector<Eigen::Vector3f>& points,
                                       std::size_t max_points) {
  if (points.size() <= max_points) return points;
  std::vector<Eigen::Vector3f> out;
  if (max_points == 0) return out;
  out.reserve(max_points);
  const double step = static_cast<double>(points.size()) / static_cast<double>(max_points);
  for (std::size_t i = 0; i < max_points; ++i) {
    out.push_back(points[std::min(points.size() - 1, static_cast<std::size_t>(i * step))]);
  }
  return out;
}

}  // namespace aerondt::report_html
