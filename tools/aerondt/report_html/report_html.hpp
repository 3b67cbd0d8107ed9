// report.html: one self-contained page per survey (opens from a USB stick,
// no network). A 3D view of the mission's map with a marker per target
// coloured by thickness and status, a card per target (thickness, quality,
// truth in simulation, force over the target's window from the flight log,
// the UT readings or a recorded A-scan, why it failed), a table sortable by
// any column, a summary and a thickness histogram. three.js and chart.js are
// Debian's (libjs-three, libjs-chart.js), read from /usr/share/javascript at
// generation time and inlined; without them the page is still written, with
// a note saying what is missing.
//
//   report_html::Options o;
//   o.out_dir = "out/duct_survey";
//   o.mission_file = "missions/duct_survey.xml";   // its <Map> is the 3D scan
//   o.registry = &host.registry();
//   const auto r = report_html::writeReportHtml(o);  // out/duct_survey/report.html
//   for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
//
// The data part (buildModel, scriptJson) is separate from the file system so
// that it is unit-tested (tests/report/).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <iosfwd>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace aerondt::plugin {
class Registry;
}

namespace aerondt::report_html {

/// The map's points for the 3D view, already subsampled.
struct MapCloud {
  std::vector<Eigen::Vector3f> points;
  std::size_t points_in = 0;  ///< before subsampling
  std::string source;         ///< the file the points came from
  std::string note;           ///< why there are none (empty when there are)
  bool failed = false;        ///< a map was named but could not be loaded (a warning)
};

/// A target's time series from the flight log, inside [start_s, end_s].
struct Trace {
  std::vector<double> t_s;
  std::vector<double> force_n;        ///< estimated force along the target normal (f_normal)
  std::vector<double> force_truth_n;  ///< simulator truth along the normal (empty: none)
  std::vector<int> state;             ///< InspectionState number
  std::vector<double> ndt_mm;         ///< UT thickness where the reading is valid, NaN elsewhere
  std::vector<int> good_stable;       ///< 0/1
  std::size_t rows_in = 0;            ///< log rows in the window before decimation
  std::string log;                    ///< log folder, relative to the output folder ("" = itself)
};

/// A raw A-scan of a target, if the run recorded one (ascans.jsonl in a log
/// folder: {"target_id", "t_s", "sample_rate_hz", "samples": [...]} a line).
struct AScan {
  double t_s = 0.0;
  double sample_rate_hz = 0.0;
  std::vector<float> samples;
};

/// Everything the page shows, gathered from the output folder.
struct ModelInputs {
  nlohmann::json report;                      ///< report.json as written (unknown fields kept)
  std::map<std::string, Trace> traces;        ///< by target id
  std::map<std::string, nlohmann::json> events;  ///< by target id: [{t_s, kind, message}]
  std::map<std::string, AScan> ascans;        ///< by target id
  MapCloud cloud;
  double flight_time_s = -1.0;  ///< summed over the logs; < 0: unknown
  std::string experiment_png;   ///< base64 of the paper-style figure (single-target runs)
  std::vector<std::string> notes;
};

/// The page's data (JSON, read by its script). Pure: no files.
[[nodiscard]] nlohmann::json buildModel(const ModelInputs& in);

/// `j` as text that is safe inside <script type="application/json">: '<',
/// '>', '&', U+2028 and U+2029 written as \u escapes (still valid JSON), so
/// no string in it (a target id, a failure reason) can close the element;
/// invalid UTF-8 replaced.
[[nodiscard]] std::string scriptJson(const nlohmann::json& j);

/// Standard base64 (RFC 4648, padded).
[[nodiscard]] std::string base64(std::string_view bytes);

/// Text safe inside an HTML element or a quoted attribute.
[[nodiscard]] std::string htmlEscape(const std::string& s);

/// A JavaScript library file's text made safe to inline in a <script>
/// element ("</script" and "<!--" escaped inside it).
[[nodiscard]] std::string inlineScript(const std::string& source);

/// Debian's JavaScript libraries as found under `javascript_dir`
/// (normally /usr/share/javascript).
struct Libraries {
  std::string three;            ///< three.js source ("" = not found)
  bool three_is_module = false; ///< only the ES-module build was found
  std::string three_path;
  std::string chart;            ///< chart.js UMD source ("" = not found)
  std::string chart_path;
};
[[nodiscard]] Libraries findLibraries(const std::string& javascript_dir);
/// $AERONDT_JAVASCRIPT_DIR, else /usr/share/javascript.
[[nodiscard]] std::string defaultJavascriptDir();

/// The page: the embedded template filled with the model and the libraries.
[[nodiscard]] std::string renderPage(const nlohmann::json& model, const Libraries& libs,
                                     const std::string& mission_file);

/// Rows of a flight log (flight.csv, or flight.csv.gz when built with zlib)
/// inside each target's window, decimated to <= max_points per target; the
/// simulator's truth.csv beside it gives force_truth_n. `windows`: target id
/// -> (start_s, end_s, unit normal). Returns the log's last t_s (< 0: no rows).
struct Window {
  double start_s = 0.0;
  double end_s = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
};
double readTraces(const std::string& log_dir, const std::map<std::string, Window>& windows,
                  std::size_t max_points, std::map<std::string, Trace>& traces,
                  std::string& error);

/// The mission's <Map> (or `map_file` directly, with the default map source),
/// loaded through the registry's MapSource without building an OctoMap, and
/// subsampled to <= max_points. Never throws: a problem is the cloud's note.
[[nodiscard]] MapCloud loadMapCloud(const std::string& mission_file, const std::string& map_file,
                                    const plugin::Registry& registry, std::size_t max_points);
/// Every `stride`-th point, evenly, to at most max_points.
[[nodiscard]] std::vector<Eigen::Vector3f> subsample(const std::vector<Eigen::Vector3f>& points,
                                                     std::size_t max_points);

struct Options {
  std::string out_dir;
  std::string mission_file;  ///< for its <Map>; "" = out_dir/mission.xml, then none
  std::string map_file;      ///< a point cloud instead of the mission's map
  const plugin::Registry* registry = nullptr;  ///< null: no map
  std::string javascript_dir;  ///< "" = defaultJavascriptDir()
  std::size_t max_points = 60000;
  std::size_t max_trace_points = 800;
};

struct Result {
  std::string path;  ///< out_dir/report.html
  std::size_t bytes = 0;
  std::size_t markers = 0;  ///< targets in the page
  std::vector<std::string> warnings;
};

/// Gathers the inputs from out_dir (report.json; flight.csv, truth.csv,
/// events.jsonl and ascans.jsonl of out_dir and its resume_N folders;
/// experiment.png), builds the model and writes out_dir/report.html
/// atomically. Throws std::runtime_error when report.json cannot be read or
/// the page cannot be written; everything else is a warning.
Result writeReportHtml(const Options& o);

/// writeReportHtml for `aerondt run`: never throws; each warning, and the
/// error if the page could not be written, goes to `warn` as one
/// "<prefix>warning: ..." line. Returns the page's path, or "" if none.
std::string writeReportHtmlWarn(const Options& o, std::ostream& warn, const std::string& prefix);

}  // namespace aerondt::report_html
