// report.html from an output folder: gathers what the run left there (see
// report_html.hpp), loads the map through the plugins, finds Debian's
// three.js and chart.js and fills the template (template.html, embedded at
// build time: template_data.cpp is generated from it).
#include "report_html/report_html.hpp"

#include "aerondt/core/deadline.hpp"
#include "aerondt/interfaces/map_source.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/report.hpp"
#include "aerondt/plugin/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace aerondt::report_html {

extern const char* const kTemplate;  // generated from template.html (embed.cmake)
extern const std::size_t kTemplateSize;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string readFile(const fs::path& p, std::size_t max_bytes = std::size_t(1) << 31) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  if (s.size() > max_bytes) return {};
  return s;
}

std::string firstFile(const std::string& dir, std::initializer_list<const char*> names, std::string& found) {
  std::error_code ec;
  for (const char* n : names) {
    const fs::path p = fs::path(dir) / n;
    if (fs::is_regular_file(p, ec)) {
      std::string s = readFile(p);
      if (!s.empty()) {
        found = fs::weakly_canonical(p, ec).string();
        if (found.empty()) found = p.string();
        return s;
      }
    }
  }
  return {};
}

/// Log folders of a run: the output folder, then resume_1, resume_2, ...
std::vector<std::pair<std::string, std::string>> logDirs(const std::string& out) {
  std::vector<std::pair<std::string, std::string>> dirs = {{out, ""}};
  std::vector<std::pair<int, std::string>> resumes;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory(ec) || name.rfind("resume_", 0) != 0) continue;
    const std::string num = name.substr(7);
    if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos) continue;
    resumes.emplace_back(std::stoi(num), name);
  }
  std::sort(resumes.begin(), resumes.end());
  for (const auto& [n, name] : resumes) dirs.emplace_back((fs::path(out) / name).string(), name);
  return dirs;
}

/// events.jsonl: the ids of the targets this log flew, and their events
/// (everything between a "target" event and the next, progress lines left out).
std::set<std::string> readEvents(const std::string& dir, std::map<std::string, json>& by_target) {
  std::set<std::string> flown;
  std::ifstream in(fs::path(dir) / "events.jsonl");
  std::string line, current;
  std::map<std::string, json> mine;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    json e;
    try {
      e = json::parse(line);
    } catch (const std::exception&) {
      continue;  // a line cut by a kill: the rest is still good
    }
    if (!e.is_object()) continue;
    const std::string kind = e.value("kind", "");
    if (kind == "target") {
      current = e.value("id", "");
      if (!current.empty()) {
        flown.insert(current);
        mine[current] = json::array();  // a re-fly in this log replaces nothing earlier in it
      }
      continue;
    }
    if (current.empty() || kind == "survey") continue;
    json& list = mine[current];
    if (list.size() >= 80) continue;
    json ev = {{"t_s", e.value("t_s", 0.0)}, {"kind", kind}, {"message", e.value("message", "")}};
    list.push_back(std::move(ev));
  }
  for (auto& [id, list] : mine) by_target[id] = std::move(list);
  return flown;
}

/// ascans.jsonl: the last A-scan recorded for each target, if the run wrote any.
void readAScans(const std::string& dir, std::map<std::string, AScan>& out) {
  std::ifstream in(fs::path(dir) / "ascans.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    try {
      const json j = json::parse(line);
      AScan a;
      a.t_s = j.value("t_s", 0.0);
      a.sample_rate_hz = j.value("sample_rate_hz", 0.0);
      a.samples = j.at("samples").get<std::vector<float>>();
      if (a.samples.size() > 20000) a.samples.resize(20000);
      out[j.at("target_id").get<std::string>()] = std::move(a);
    } catch (const std::exception&) {
    }
  }
}

Eigen::Vector3d vec3(const json& j, const Eigen::Vector3d& fallback) {
  if (!j.is_array() || j.size() != 3) return fallback;
  for (const auto& v : j)
    if (!v.is_number()) return fallback;
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

/// The mission recorded in an earlier report.html (so that `aerondt report
/// DIR` rebuilds with the same map without being told).
std::string missionOfPreviousPage(const std::string& out) {
  const std::string head = readFile(fs::path(out) / "report.html").substr(0, 4096);
  static const std::regex re("<meta name=\"aerondt-mission\" content=\"([^\"]*)\">");
  std::smatch m;
  if (!std::regex_search(head, m, re)) return {};
  std::string s = m[1].str();
  // Undo htmlEscape.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"&quot;", "\""}, {"&#39;", "'"}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
      s.replace(p, from.size(), to);
  }
  return s;
}

std::string base64File(const fs::path& p, std::size_t max_bytes) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec) || fs::file_size(p, ec) > max_bytes) return {};
  return base64(readFile(p));
}

}  // namespace

std::string defaultJavascriptDir() {
  const char* env = std::getenv("AERONDT_JAVASCRIPT_DIR");
  return env != nullptr && *env != '\0' ? env : "/usr/share/javascript";
}

Libraries findLibraries(const std::string& javascript_dir) {
  Libraries l;
  const std::string three = (fs::path(javascript_dir) / "three").string();
  l.three = firstFile(three, {"three.min.js", "build/three.min.js", "three.js", "build/three.js"}, l.three_path);
  if (l.three.empty()) {
    // Only the ES-module build (a newer libjs-three): the page imports it from a Blob.
    l.three = firstFile(three, {"three.module.min.js", "build/three.module.min.js", "three.module.js",
                                "build/three.module.js"},
                        l.three_path);
    l.three_is_module = !l.three.empty();
  }
  l.chart = firstFile((fs::path(javascript_dir) / "chart.js").string(),
                      {"chart.umd.js", "chart.min.js", "chart.js", "Chart.min.js", "Chart.js"}, l.chart_path);
  return l;
}

std::string renderPage(const json& model, const Libraries& libs, const std::string& mission_file) {
  const std::string tpl(kTemplate, kTemplateSize);
  std::map<std::string, std::string> values;
  const std::string mission = model.value("mission", "");
  values["TITLE"] = htmlEscape("Survey report: " + (mission.empty() ? std::string("(unnamed)") : mission));
  values["META"] = fmt::format("<meta name=\"aerondt-mission\" content=\"{}\">", htmlEscape(mission_file));
  values["MODEL_JSON"] = scriptJson(model);
  if (libs.three.empty()) {
    values["THREE_JS"] = "<!-- three.js: not found at generation time (libjs-three) -->";
  } else if (libs.three_is_module) {
    values["THREE_JS"] = fmt::format(
        "<!-- three.js ES module from {} -->\n<script type=\"text/plain\" id=\"three-module\">{}</script>",
        htmlEscape(libs.three_path), inlineScript(libs.three));
  } else {
    values["THREE_JS"] =
        fmt::format("<!-- three.js from {} -->\n<script>{}</script>", htmlEscape(libs.three_path), inlineScript(libs.three));
  }
  values["CHART_JS"] = libs.chart.empty()
                           ? "<!-- chart.js: not found at generation time (libjs-chart.js) -->"
                           : fmt::format("<!-- chart.js from {} -->\n<script>{}</script>",
                                         htmlEscape(libs.chart_path), inlineScript(libs.chart));
  // One pass over the template: the values are never scanned for markers.
  std::string out;
  out.reserve(tpl.size() + libs.three.size() + libs.chart.size() + values["MODEL_JSON"].size() + 1024);
  const std::string open = "@@AERONDT_";
  std::size_t pos = 0;
  for (;;) {
    const std::size_t at = tpl.find(open, pos);
    if (at == std::string::npos) break;
    const std::size_t close = tpl.find("@@", at + open.size());
    if (close == std::string::npos) break;
    const std::string key = tpl.substr(at + open.size(), close - at - open.size());
    out.append(tpl, pos, at - pos);
    const auto it = values.find(key);
    if (it == values.end()) throw std::logic_error("report template: unknown marker " + key);
    out += it->second;
    pos = close + 2;
  }
  out.append(tpl, pos, std::string::npos);
  return out;
}

MapCloud loadMapCloud(const std::string& mission_file, const std::string& map_file,
                      const plugin::Registry& registry, std::size_t max_points) {
  MapCloud c;
  std::string component = "octomap_ingest", file = map_file;
  ParamSet params;
  bool have_params = false;
  if (file.empty()) {
    if (mission_file.empty()) {
      c.note = "no mission given: no map";
      return c;
    }
    const auto loaded = mission::loadMission(mission_file, registry);
    if (!loaded.ok()) {
      std::string first;
      for (const auto& d : loaded.diagnostics)
        if (d.severity == mission::Diagnostic::Severity::Error) {
          first = d.text();
          break;
        }
      c.note = "the mission " + mission_file + " does not load (" + first + "): no map";
      c.failed = true;
      return c;
    }
    if (!loaded.mission->map) {
      c.note = "the mission has no <Map>: markers only";
      return c;
    }
    component = loaded.mission->map->component;
    file = loaded.mission->map->file;
    params = loaded.mission->map->params;
    have_params = true;
  }
  const plugin::ComponentInfo* info = registry.find<MapSource>(component);
  if (info == nullptr) {
    c.note = "no MapSource '" + component + "' (is its plugin loaded?): no map";
    c.failed = true;
    return c;
  }
  if (!have_params) params = ParamSet::defaults(info->params);
  // The points are all the page needs: no OctoMap, no .bt written.
  if (params.has("build_octree")) params.set("build_octree", ParamValue(false));
  if (params.has("out_bt")) params.set("out_bt", ParamValue(std::string()));
  try {
    auto source = registry.create<MapSource>(component, params);
    const MapLoadResult r = source->load(file, Deadline::in(300.0), ProgressFn{});
    if (!r.ok() || !r.map) {
      c.note = "map " + file + ": " + (r.ok() ? "no map returned" : r.status.reason());
      c.failed = true;
      return c;
    }
    c.points_in = r.map->cloud.points.size();
    c.points = subsample(r.map->cloud.points, max_points);
    c.source = file;
    if (c.points.empty()) c.note = "map " + file + " has no points";
  } catch (const std::exception& e) {
    c.note = "map " + file + ": " + e.what();
    c.failed = true;
  }
  return c;
}

Result writeReportHtml(const Options& o) {
  Result res;
  const fs::path out(o.out_dir);
  const std::string report_path = (out / "report.json").string();
  std::ifstream in(report_path);
  if (!in) throw std::runtime_error("cannot open " + report_path);
  ModelInputs mi;
  try {
    mi.report = json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(report_path + ": malformed: " + e.what());
  }
  if (!mi.report.is_object() || !mi.report.contains("targets") || !mi.report["targets"].is_array())
    throw std::runtime_error(report_path + ": no \"targets\" array");
  const json& targets = mi.report["targets"];

  // Which log flew each target: the last that has it in its events (a
  // resumed run re-flies what the first did not measure, in its own time).
  const auto dirs = logDirs(o.out_dir);
  std::map<std::string, std::size_t> log_of;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const auto flown = readEvents(dirs[i].first, mi.events);
    for (const auto& id : flown) log_of[id] = i;
    readAScans(dirs[i].first, mi.ascans);
  }
  std::vector<std::map<std::string, Window>> windows(dirs.size());
  for (const auto& t : targets) {
    const std::string id = t.value("target_id", "");
    const double a = t.contains("start_s") && t["start_s"].is_number() ? t["start_s"].get<double>() : NAN;
    const double b = t.contains("end_s") && t["end_s"].is_number() ? t["end_s"].get<double>() : NAN;
    if (id.empty() || !std::isfinite(a) || !std::isfinite(b)) continue;
    const auto it = log_of.find(id);
    windows[it == log_of.end() ? 0 : it->second][id] =
        Window{a, b, vec3(t.value("normal", json()), Eigen::Vector3d::UnitX())};
  }
  double flight_time = 0.0;
  bool any_log = false;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    std::map<std::string, Trace> tr;
    std::string error;
    const double last = readTraces(dirs[i].first, windows[i], o.max_trace_points, tr, error);
    if (last < 0.0) {
      if (i == 0 || !windows[i].empty()) res.warnings.push_back(error + ": no force traces");
      continue;
    }
    any_log = true;
    flight_time += last;
    for (auto& [id, trace] : tr) {
      trace.log = dirs[i].second;
      mi.traces[id] = std::move(trace);
    }
  }
  mi.flight_time_s = any_log ? flight_time : -1.0;
  if (mi.ascans.empty())
    mi.notes.push_back("No A-scan waveforms are recorded by this run; each card shows the UT readings "
                       "(thickness per reading, good-and-stable flag) from the flight log.");

  // The paper-style figure of a single-target run, embedded.
  if (targets.size() == 1) mi.experiment_png = base64File(out / "experiment.png", 4u << 20);

  // The 3D scan: the mission's <Map>.
  std::string mission_file = o.mission_file;
  std::error_code ec;
  if (mission_file.empty() && fs::is_regular_file(out / "mission.xml", ec)) mission_file = (out / "mission.xml").string();
  if (mission_file.empty() && o.map_file.empty()) mission_file = missionOfPreviousPage(o.out_dir);
  if (!mission_file.empty()) {
    const fs::path abs = fs::absolute(mission_file, ec);
    if (!ec) mission_file = abs.lexically_normal().string();
  }
  if (o.registry != nullptr && (!mission_file.empty() || !o.map_file.empty())) {
    mi.cloud = loadMapCloud(mission_file, o.map_file, *o.registry, o.max_points);
  } else {
    mi.cloud.note = o.registry == nullptr ? "no plugins: no map" : "no mission or map given: markers only";
  }
  if (mi.cloud.failed) res.warnings.push_back(mi.cloud.note);
  if (mission_file.empty() && o.map_file.empty())
    res.warnings.push_back("no --mission or --map, and none recorded in " + o.out_dir +
                           ": the 3D view shows the targets without the scan");

  const Libraries libs = findLibraries(o.javascript_dir.empty() ? defaultJavascriptDir() : o.javascript_dir);
  const std::string js_dir = o.javascript_dir.empty() ? defaultJavascriptDir() : o.javascript_dir;
  if (libs.three.empty())
    res.warnings.push_back("three.js not found under " + js_dir +
                           "/three (Debian package libjs-three): report.html has no 3D view");
  if (libs.chart.empty())
    res.warnings.push_back("chart.js not found under " + js_dir +
                           "/chart.js (Debian package libjs-chart.js): report.html has no charts");

  json model = buildModel(mi);
  model["libs"] = {{"three", !libs.three.empty()},
                   {"three_module", libs.three_is_module},
                   {"three_path", libs.three_path},
                   {"chart", !libs.chart.empty()},
                   {"chart_path", libs.chart_path},
                   {"javascript_dir", js_dir}};
  const std::string page = renderPage(model, libs, mission_file);
  res.path = (out / "report.html").string();
  mission::writeFileAtomic(res.path, page);
  res.bytes = page.size();
  res.markers = targets.size();
  return res;
}

std::string writeReportHtmlWarn(const Options& o, std::ostream& warn, const std::string& prefix) {
  try {
    const Result r = writeReportHtml(o);
    for (const auto& w : r.warnings) warn << prefix << "warning: " << w << "\n";
    return r.path;
  } catch (const std::exception& e) {
    warn << prefix << "warning: no report.html: " << e.what() << "\n";
    return {};
  }
}

}  // namespace aerondt::report_html
