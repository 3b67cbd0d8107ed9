// The data part of report.html (tools/aerondt/report_html/): the model built
// from report.json and the logs, its serialization into the page (nothing in
// a reason or an id can close the <script> element), the traces read from a
// flight log, the libraries found or missing.
#include "report_html/report_html.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
namespace rh = aerondt::report_html;
using nlohmann::json;

const std::string kEvil =
    "</script><script>document.body.setAttribute('data-pwned','1')</script> \"q\" & <!-- <SCRIPT> \xE2\x80\xA8";

json target(const std::string& id, const std::string& status, double mm, const std::string& reason = "") {
  return {{"target_id", id},
          {"status", status},
          {"reason", reason},
          {"thickness_mm", std::isfinite(mm) ? json(mm) : json(nullptr)},
          {"thickness_truth_mm", 4.0},
          {"quality", 0.95},
          {"position", {1.0, 2.0, 3.0}},
          {"normal", {-1.0, 0.0, 0.0}},
          {"start_s", 10.0},
          {"end_s", 20.0}};
}

json report(const json& targets) {
  return {{"mission", "unit"}, {"simulated", true}, {"complete", true}, {"targets", targets}};
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("aerondt_report_html_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

TEST(ReportHtmlModel, ScriptJsonCannotCloseTheScriptElement) {
  rh::ModelInputs in;
  in.report = report({target("ok", "measured", 4.0), target("bad</script>", "failed", NAN, kEvil)});
  const json model = rh::buildModel(in);
  const std::string text = rh::scriptJson(model);
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(text.find('>'), std::string::npos);
  EXPECT_EQ(text.find('&'), std::string::npos);
  EXPECT_EQ(text.find("\xE2\x80\xA8"), std::string::npos);
  EXPECT_NE(text.find("\\u003c/script\\u003e"), std::string::npos);
  // Still the same JSON: the page reads back exactly what was written.
  const json back = json::parse(text);
  EXPECT_EQ(back, model);
  EXPECT_EQ(back["targets"][1]["reason"].get<std::string>(), kEvil);
  EXPECT_EQ(back["targets"][1]["target_id"].get<std::string>(), "bad</script>");
}

TEST(ReportHtmlModel, InvalidUtf8IsReplacedNotThrown) {
  rh::ModelInputs in;
  in.report = report(json::array({target("x", "failed", NAN, "bad byte \xff here")}));
  std::string text;
  EXPECT_NO_THROW(text = rh::scriptJson(rh::buildModel(in)));
  EXPECT_TRUE(json::accept(text));
}

TEST(ReportHtmlModel, PageHoldsTheModelInOneScriptElement) {
  rh::ModelInputs in;
  in.report = report({target("a", "measured", 4.1), target("b", "failed", NAN, kEvil)});
  const json model = rh::buildModel(in);
  rh::Libraries none;  // no three.js, no chart.js
  const std::string page = rh::renderPage(model, none, "/m/mission \"x\".xml");
  const std::string open = "<script type=\"application/json\" id=\"model\">";
  const auto at = page.find(open);
  ASSERT_NE(at, std::string::npos);
  const auto start = at + open.size();
  const auto end = lower(page).find("</script", start);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(json::parse(page.substr(start, end - start)), model);
  EXPECT_EQ(page.find(kEvil), std::string::npos);
  EXPECT_EQ(page.find("@@AERONDT_"), std::string::npos);
  EXPECT_NE(page.find("libjs-three"), std::string::npos);
  EXPECT_NE(page.find("<meta name=\"aerondt-mission\" content=\"/m/mission &quot;x&quot;.xml\">"), std::string::npos);
  EXPECT_NE(page.find("<title>Survey report: unit</title>"), std::string::npos);
}

TEST(ReportHtmlModel, InlinedLibraryCannotCloseItsElement) {
  const std::string js = "var a='</script>', b=\"</SCRIPT \", c=/<!--/; // </ScRiPt";
  const std::string safe = rh::inlineScript(js);
  EXPECT_EQ(lower(safe).find("</script"), std::string::npos);
  EXPECT_EQ(safe.find("<!--"), std::string::npos);
  EXPECT_EQ(count(safe, "<\\/"), 3u);
  EXPECT_EQ(rh::inlineScript("a < b && c </div>"), "a < b && c </div>");
}

TEST(ReportHtmlModel, SummaryCountsThinnestAndSorties) {
  rh::ModelInputs in;
  json ts = {target("p1", "measured", 4.2), target("p2", "measured", 3.1), target("p3", "failed", NAN, "slipped"),
             target("p4", "skipped", NAN), target("p5", "unreachable", NAN)};
  in.report = report(ts);
  in.flight_time_s = 321.0;
  json s = rh::buildModel(in)["summary"];
  EXPECT_EQ(s["total"], 5);
  EXPECT_EQ(s["measured"], 2);
  EXPECT_EQ(s["failed"], 1);
  EXPECT_EQ(s["skipped"], 1);
  EXPECT_EQ(s["unreachable"], 1);
  EXPECT_EQ(s["thinnest"]["target_id"], "p2");
  EXPECT_DOUBLE_EQ(s["thinnest"]["thickness_mm"].get<double>(), 3.1);
  EXPECT_EQ(s["thinnest"]["position"], json({1.0, 2.0, 3.0}));
  EXPECT_EQ(s["thickest"]["target_id"], "p1");
  EXPECT_DOUBLE_EQ(s["flight_time_s"].get<double>(), 321.0);
  EXPECT_TRUE(s["sorties"].is_null());  // the run knows no sorties

  // Without a log the flight time is the last target's end.
  in.flight_time_s = -1.0;
  EXPECT_DOUBLE_EQ(rh::buildModel(in)["summary"]["flight_time_s"].get<double>(), 20.0);

  // Per-target sorties (written by a multi-sortie run) are counted, and kept on the target.
  ts[0]["sortie"] = 1;
  ts[1]["sortie"] = 2;
  ts[2]["sortie"] = 2;
  in.report = report(ts);
  const json m = rh::buildModel(in);
  EXPECT_EQ(m["summary"]["sorties"], 2);
  EXPECT_EQ(m["targets"][1]["sortie"], 2);
  // A report-level figure wins.
  in.report["sorties"] = json::array({json::object(), json::object(), json::object()});
  EXPECT_EQ(rh::buildModel(in)["summary"]["sorties"], 3);
}

TEST(ReportHtmlModel, UnknownFieldsAreKeptAndTracesRelative) {
  rh::ModelInputs in;
  json t = target("p1", "measured", 4.0);
  t["source"] = "extracted: cylinder 2";
  in.report = report(json::array({t}));
  rh::Trace tr;
  tr.t_s = {10.0, 10.5, 11.0};
  tr.force_n = {0.0, 1.23456, NAN};
  tr.state = {2, 5, 5};
  tr.ndt_mm = {NAN, 4.0001, 4.0002};
  tr.good_stable = {0, 1, 1};
  tr.rows_in = 30;
  in.traces["p1"] = tr;
  in.events["p1"] = json::array({{{"t_s", 10.2}, {"kind", "contact"}, {"message", "contact at 1.3 N"}}});
  const json m = rh::buildModel(in)["targets"][0];
  EXPECT_EQ(m["source"], "extracted: cylinder 2");
  EXPECT_EQ(m["trace"]["t0"], 10.0);
  EXPECT_EQ(m["trace"]["t"], json({0.0, 0.5, 1.0}));
  EXPECT_EQ(m["trace"]["f"], json({0.0, 1.235, nullptr}));
  EXPECT_EQ(m["trace"]["ndt"], json({nullptr, 4.0, 4.0}));
  EXPECT_EQ(m["trace"]["rows_in"], 30);
  EXPECT_FALSE(m["trace"].contains("ft"));  // no truth
  EXPECT_EQ(m["events"][0]["kind"], "contact");
}

TEST(ReportHtmlModel, CloudIsQuantizedWithinItsBounds) {
  rh::ModelInputs in;
  in.report = report(json::array());
  for (int i = 0; i < 10; ++i) in.cloud.points.emplace_back(0.1f * i, -1.0f, 2.0f + 0.5f * i);
  in.cloud.points_in = 1000;
  in.cloud.source = "maps/x.pcd";
  const json c = rh::buildModel(in)["cloud"];
  EXPECT_EQ(c["count"], 10);
  EXPECT_EQ(c["points_in"], 1000);
  EXPECT_NEAR(c["min"][2].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(c["max"][2].get<double>(), 6.5, 1e-6);
  EXPECT_EQ(c["q16"].get<std::string>().size(), (10u * 6u + 2u) / 3u * 4u);
}

TEST(ReportHtmlModel, SubsampleKeepsAtMostMaxPointsSpreadEvenly) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100; ++i) pts.emplace_back(static_cast<float>(i), 0.0f, 0.0f);
  const auto s = rh::subsample(pts, 10);
  ASSERT_EQ(s.size(), 10u);
  EXPECT_EQ(s.front().x(), 0.0f);
  EXPECT_EQ(s[5].x(), 50.0f);
  EXPECT_EQ(rh::subsample(pts, 1000).size(), 100u);
}

TEST(ReportHtmlModel, Base64) {
  EXPECT_EQ(rh::base64(""), "");
  EXPECT_EQ(rh::base64("f"), "Zg==");
  EXPECT_EQ(rh::base64("fo"), "Zm8=");
  EXPECT_EQ(rh::base64("foobar"), "Zm9vYmFy");
}

// A flight log of 2 Hz rows: t 0..9.5 s; targets a in [2, 4], b in [4, 9].
void writeLogs(const fs::path& d, bool with_truth) {
  std::string f = "t_s,state,target_index,f_normal,ndt_valid,ndt_good_stable,ndt_thickness_mm\n";
  std::string t = "t_s,state,fx,fy,fz\n";
  for (int i = 0; i < 20; ++i) {
    const double ts = 0.5 * i;
    f += std::to_string(ts) + ",5,0," + std::to_string(0.1 * i) + "," + (i % 2 ? "1" : "0") + ",1," +
         std::to_string(4.0 + 0.001 * i) + "\n";
    t += std::to_string(ts) + ",5," + std::to_string(-0.2 * i) + ",0,0\n";
  }
  write(d / "flight.csv", f);
  if (with_truth) write(d / "truth.csv", t);
}

TEST(ReportHtmlTraces, WindowsFromTheFlightLog) {
  const fs::path d = tempDir("traces");
  writeLogs(d, true);
  std::map<std::string, rh::Window> w = {{"a", {2.0, 4.0, Eigen::Vector3d(-2, 0, 0)}},
                                         {"b", {4.0, 9.0, Eigen::Vector3d(-1, 0, 0)}}};
  std::map<std::string, rh::Trace> tr;
  std::string error;
  const double last = rh::readTraces(d.string(), w, 4, tr, error);
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_DOUBLE_EQ(last, 9.5);
  ASSERT_EQ(tr["a"].t_s.size(), 4u);  // 2.0 2.5 3.0 3.5 4.0 decimated to 4
  EXPECT_EQ(tr["a"].rows_in, 5u);
  EXPECT_DOUBLE_EQ(tr["a"].t_s.front(), 2.0);
  EXPECT_DOUBLE_EQ(tr["a"].t_s.back(), 4.0);
  EXPECT_NEAR(tr["a"].force_n.front(), 0.4, 1e-9);
  // Truth along the (normalized) normal: f = (-0.2 i, 0, 0), n = (-1, 0, 0).
  ASSERT_EQ(tr["a"].force_truth_n.size(), 4u);
  EXPECT_NEAR(tr["a"].force_truth_n.front(), 0.8, 1e-9);
  // ndt only where the reading is valid (odd rows).
  EXPECT_TRUE(std::isnan(tr["a"].ndt_mm.front()));
  EXPECT_EQ(tr["b"].rows_in, 11u);  // 4.0 .. 9.0: a row on a boundary is in both
  EXPECT_EQ(tr["b"].state.front(), 5);
}

TEST(ReportHtmlTraces, MismatchedTruthIsDropped) {
  const fs::path d = tempDir("truth_mismatch");
  writeLogs(d, false);
  write(d / "truth.csv", "t_s,state,fx,fy,fz\n0.25,5,1,0,0\n");
  std::map<std::string, rh::Trace> tr;
  std::string error;
  (void)rh::readTraces(d.string(), {{"a", {0.0, 9.5, Eigen::Vector3d::UnitX()}}}, 100, tr, error);
  EXPECT_EQ(tr["a"].t_s.size(), 20u);
  EXPECT_TRUE(tr["a"].force_truth_n.empty());
}

TEST(ReportHtmlTraces, NoLogIsAnErrorNotAThrow) {
  const fs::path d = tempDir("nolog");
  std::map<std::string, rh::Trace> tr;
  std::string error;
  EXPECT_LT(rh::readTraces(d.string(), {}, 10, tr, error), 0.0);
  EXPECT_NE(error.find("flight.csv"), std::string::npos);
}

TEST(ReportHtmlLibraries, UmdModuleOrNone) {
  const fs::path d = tempDir("libs");
  rh::Libraries l = rh::findLibraries(d.string());
  EXPECT_TRUE(l.three.empty());
  EXPECT_TRUE(l.chart.empty());
  fs::create_directories(d / "three");
  write(d / "three" / "three.module.js", "export const REVISION = '999';\n");
  l = rh::findLibraries(d.string());
  EXPECT_TRUE(l.three_is_module);
  EXPECT_FALSE(l.three.empty());
  write(d / "three" / "three.min.js", "var THREE={};\n");
  fs::create_directories(d / "chart.js");
  write(d / "chart.js" / "chart.min.js", "var Chart=function(){};\n");
  l = rh::findLibraries(d.string());
  EXPECT_FALSE(l.three_is_module);
  EXPECT_EQ(l.three, "var THREE={};\n");
  EXPECT_EQ(l.chart, "var Chart=function(){};\n");
  const std::string page = rh::renderPage(rh::buildModel({}), l, "");
  EXPECT_NE(page.find("<script>var THREE={};\n</script>"), std::string::npos);
}

TEST(ReportHtmlFolder, WrittenWithoutLibrariesWithWarnings) {
  const fs::path d = tempDir("folder");
  writeLogs(d, true);
  json ts = {target("a", "measured", 4.0), target("b", "failed", NAN, kEvil)};
  ts[0]["start_s"] = 2.0;
  ts[0]["end_s"] = 4.0;
  ts[1]["start_s"] = 4.0;
  ts[1]["end_s"] = 9.0;
  write(d / "report.json", report(ts).dump(2));
  write(d / "events.jsonl",
        "{\"t_s\":0,\"kind\":\"target\",\"id\":\"a\"}\n{\"t_s\":3,\"kind\":\"contact\",\"message\":\"touch\"}\n"
        "{\"t_s\":4,\"kind\":\"target\",\"id\":\"b\"}\n{\"t_s\":5,\"kind\":\"step\",\"message\":\"Measure failed\"}\n"
        "{\"t_s\":5,\"kind\":\"cut");  // a line cut by a kill
  const fs::path nojs = tempDir("folder_nojs");
  rh::Options o;
  o.out_dir = d.string();
  o.javascript_dir = nojs.string();
  const rh::Result r = rh::writeReportHtml(o);
  EXPECT_EQ(r.path, (d / "report.html").string());
  EXPECT_EQ(r.markers, 2u);
  std::string warnings;
  for (const auto& w : r.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("libjs-three"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("libjs-chart.js"), std::string::npos) << warnings;
  std::ifstream in(r.path);
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(page.size(), r.bytes);
  const std::string open = "<script type=\"application/json\" id=\"model\">";
  const auto start = page.find(open) + open.size();
  const json model = json::parse(page.substr(start, page.find("</script>", start) - start));
  EXPECT_EQ(model["targets"][1]["reason"], kEvil);
  EXPECT_EQ(model["targets"][0]["events"][0]["message"], "touch");
  EXPECT_EQ(model["targets"][1]["events"][0]["message"], "Measure failed");
  EXPECT_EQ(model["targets"][1]["trace"]["rows_in"], 11);
  EXPECT_TRUE(model["targets"][1]["trace"].contains("ft"));
  EXPECT_DOUBLE_EQ(model["summary"]["flight_time_s"].get<double>(), 9.5);
  EXPECT_FALSE(model["libs"]["three"].get<bool>());
  EXPECT_EQ(model["cloud"]["count"], 0);

  // No report.json: an error, not a page.
  const fs::path empty = tempDir("folder_empty");
  o.out_dir = empty.string();
  EXPECT_THROW((void)rh::writeReportHtml(o), std::runtime_error);
  std::ostringstream warn;
  EXPECT_EQ(rh::writeReportHtmlWarn(o, warn, "x: "), "");
  EXPECT_NE(warn.str().find("x: warning: no report.html"), std::string::npos);
}

TEST(ReportHtmlFolder, ResumedRunsTracesFromTheirOwnLog) {
  const fs::path d = tempDir("resume");
  writeLogs(d, false);
  fs::create_directories(d / "resume_1");
  writeLogs(d / "resume_1", false);
  json ts = {target("a", "measured", 4.0), target("b", "measured", 4.1)};
  ts[0]["start_s"] = 2.0;
  ts[0]["end_s"] = 4.0;
  ts[1]["start_s"] = 0.0;
  ts[1]["end_s"] = 1.0;
  write(d / "report.json", report(ts).dump(2));
  write(d / "events.jsonl", "{\"t_s\":0,\"kind\":\"target\",\"id\":\"a\"}\n{\"t_s\":0,\"kind\":\"target\",\"id\":\"b\"}\n");
  write(d / "resume_1" / "events.jsonl", "{\"t_s\":0,\"kind\":\"target\",\"id\":\"b\"}\n");
  rh::Options o;
  o.out_dir = d.string();
  o.javascript_dir = tempDir("resume_nojs").string();
  (void)rh::writeReportHtml(o);
  std::ifstream in(d / "report.html");
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string open = "<script type=\"application/json\" id=\"model\">";
  const auto start = page.find(open) + open.size();
  const json model = json::parse(page.substr(start, page.find("</script>", start) - start));
  EXPECT_EQ(model["targets"][0]["trace"]["log"], "");
  EXPECT_EQ(model["targets"][1]["trace"]["log"], "resume_1");
  EXPECT_DOUBLE_EQ(model["summary"]["flight_time_s"].get<double>(), 19.0);  // both logs
}

}  // namespace
