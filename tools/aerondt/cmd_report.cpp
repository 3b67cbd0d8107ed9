// `aerondt report OUT_DIR`: (re)builds OUT_DIR/report.html from what a run
// left in its output folder (report.json, the flight and event logs), with
// the mission's <Map> as the 3D scan (--mission, else OUT_DIR/mission.xml,
// else the mission the previous report.html was built with). `aerondt run`
// writes the same page at the end of every survey.
#include "cli_common.hpp"
#include "report_html/report_html.hpp"
#include "subcommand.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

namespace {

struct ReportOptions {
  std::string dir;
  std::string mission;
  std::string map;
  std::size_t max_points = 60000;
  bool quiet = false;
};

int buildReport(const ReportOptions& a) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(fs::path(a.dir) / "report.json")) {
    std::cerr << "aerondt report: " << a.dir << " has no report.json (is it the --out of `aerondt run`?)\n";
    return 2;
  }
  auto& host = aerondt::cli::host();
  if (!a.quiet) aerondt::cli::warnRejected(host);
  aerondt::report_html::Options o;
  o.out_dir = a.dir;
  o.mission_file = a.mission;
  o.map_file = a.map;
  o.registry = &host.registry();
  o.max_points = a.max_points;
  try {
    const auto r = aerondt::report_html::writeReportHtml(o);
    for (const auto& w : r.warnings) std::cerr << "aerondt report: warning: " << w << "\n";
    std::cout << fmt::format("{} ({} targets, {:.1f} MB)\n", r.path, r.markers, r.bytes / 1e6);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "aerondt report: " << e.what() << "\n";
    return 1;
  }
}

const aerondt::cli::RegisterSubcommand reg("report", [](CLI::App& app, int& rc) {
  auto a = std::make_shared<ReportOptions>();
  auto* sub = app.add_subcommand(
      "report", "Build report.html (3D map with the targets, a card per target, table, histogram) "
                "from an output folder of `aerondt run`");
  sub->add_option("out_dir", a->dir, "output folder of `aerondt run` (has report.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--mission", a->mission,
                  "mission whose <Map> is the 3D scan (default: OUT_DIR/mission.xml, else the one "
                  "the previous report.html names)")
      ->check(CLI::ExistingFile);
  sub->add_option("--map", a->map, "a point cloud (PCD/PLY) to show instead of the mission's map")
      ->check(CLI::ExistingFile);
  sub->add_option("--max-points", a->max_points, "points of the map shown at most")->capture_default_str();
  sub->add_flag("-q,--quiet", a->quiet, "no plugin warnings");
  sub->footer(
      "three.js and chart.js are Debian's (libjs-three, libjs-chart.js), read from\n"
      "/usr/share/javascript (or $AERONDT_JAVASCRIPT_DIR) and inlined: the page opens with\n"
      "no network. Without them the page is written with a note. Exit codes: 0 written;\n"
      "1 not written; 2 no report.json in OUT_DIR.");
  aerondt::cli::addPluginPathOption(*sub);
  sub->callback([a, &rc] { rc = buildReport(*a); });
});

}  // namespace
