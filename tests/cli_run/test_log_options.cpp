// `aerondt run --log-rate HZ` and `--log-compress` (issue 15, item 4): the
// flight log at a chosen rate and gzip-compressed, on the paper's single-point
// mission (< 1 s of CPU a flight). The log never changes the flight: the
// report, the thickness and truth.csv are those of the default run of the
// same seed; a compressed log decompresses to the plain log byte for byte.
#include "cli_helpers.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace aerondt::test;  // NOLINT(google-build-using-namespace): test helpers

constexpr const char* kSeed = "3";

/// The whole content of a gzip file (every member), or "" with `ok` false.
std::string gunzip(const fs::path& p, bool& ok) {
  ok = false;
  gzFile gz = gzopen(p.string().c_str(), "rb");
  if (gz == nullptr) return {};
  std::string out;
  std::vector<char> buf(1 << 16);
  int n = 0;
  while ((n = gzread(gz, buf.data(), static_cast<unsigned>(buf.size()))) > 0) out.append(buf.data(), n);
  int err = Z_OK;
  gzerror(gz, &err);
  ok = n == 0 && err == Z_OK;
  gzclose(gz);
  return out;
}

/// True if the file starts with the gzip magic (1f 8b).
bool isGzip(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char m[2] = {0, 0};
  in.read(reinterpret_cast<char*>(m), 2);
  return in && m[0] == 0x1f && m[1] == 0x8b;
}

std::vector<double> timeColumn(const std::string& csv) {
  std::vector<double> t;
  std::size_t pos = csv.find('\n');  // after the header
  while (pos != std::string::npos && pos + 1 < csv.size()) {
    t.push_back(std::strtod(csv.c_str() + pos + 1, nullptr));
    pos = csv.find('\n', pos + 1);
  }
  return t;
}

nlohmann::json json(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

/// `aerondt run PAPER --out DIR --seed 3 -q [extra]`; its exit code.
int fly(const fs::path& dir, std::vector<std::string> extra) {
  std::vector<std::string> args{"run", kPaper, "--out", dir.string(), "--seed", kSeed, "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessOutcome o = runAerondt(args, dir.string() + ".log");
  EXPECT_TRUE(o.error.empty()) << o.error;
  return o.exit_code;
}

/// The default run (200 Hz, plain), flown once for the suite.
class LogOptions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One per test process: CTest runs each test of the suite in its own,
    // in parallel, and two flights into one folder collide.
    base_ = freshDir("log_default_" + std::to_string(::getpid()));
    base_rc_ = fly(base_, {});
  }
  void SetUp() override {
    ASSERT_EQ(base_rc_, 0) << slurp(base_.string() + ".log");
    ASSERT_TRUE(fs::exists(base_ / "flight.csv"));
  }
  static fs::path base_;
  static int base_rc_;
};
fs::path LogOptions::base_;
int LogOptions::base_rc_ = -1;

/// The flight's figures (report.json) are the default run's.
void expectSameReport(const fs::path& a, const fs::path& b) {
  const auto ra = json(a / "report.json"), rb = json(b / "report.json");
  ASSERT_EQ(ra.at("targets").size(), 1u);
  ASSERT_EQ(rb.at("targets").size(), 1u);
  const auto& ta = ra.at("targets")[0];
  const auto& tb = rb.at("targets")[0];
  EXPECT_EQ(tb.at("status"), "measured");
  EXPECT_EQ(ta.at("status"), tb.at("status"));
  EXPECT_EQ(ta.at("thickness_mm").get<double>(), tb.at("thickness_mm").get<double>());
  EXPECT_NEAR(ta.at("force_mean_n").get<double>(), tb.at("force_mean_n").get<double>(), 1e-9);
  EXPECT_NEAR(ta.at("force_std_n").get<double>(), tb.at("force_std_n").get<double>(), 1e-9);
  EXPECT_EQ(ta.at("end_s").get<double>(), tb.at("end_s").get<double>());
}

TEST_F(LogOptions, RateFiftyLogsEveryFourthRowAndFliesTheSame) {
  const fs::path d = freshDir("log_rate_50");
  ASSERT_EQ(fly(d, {"--log-rate", "50", "--no-plots"}), 0) << slurp(d.string() + ".log");
  const std::string base = slurp(base_ / "flight.csv"), low = slurp(d / "flight.csv");
  EXPECT_EQ(base.substr(0, base.find('\n')), low.substr(0, low.find('\n')));  // the same columns
  const auto tb = timeColumn(base), tl = timeColumn(low);
  ASSERT_GT(tl.size(), 100u);
  EXPECT_NEAR(static_cast<double>(tl.size()), tb.size() / 4.0, 2.0) << tb.size() << " rows at 200 Hz";
  for (std::size_t i = 1; i < tl.size(); ++i) {
    ASSERT_NEAR(tl[i] - tl[i - 1], 0.02, 1e-9) << "row " << i;
  }
  // Each row is the default log's row of the same instant.
  std::vector<std::string> lines_b, lines_l;
  for (const auto* s : {&base, &low}) {
    auto& v = s == &base ? lines_b : lines_l;
    std::size_t a = 0;
    for (std::size_t e; (e = s->find('\n', a)) != std::string::npos; a = e + 1) v.push_back(s->substr(a, e - a));
  }
  ASSERT_GE(lines_b.size(), 4 * (lines_l.size() - 1) - 3);
  for (std::size_t i = 1; i < lines_l.size(); ++i) {
    ASSERT_EQ(lines_l[i], lines_b[4 * (i - 1) + 1]) << "row " << i;
  }
  // truth.csv is not the log: 200 Hz, as the default's, byte for byte.
  EXPECT_EQ(slurp(d / "truth.csv"), slurp(base_ / "truth.csv"));
  expectSameReport(base_, d);
  // metrics.json from the 50 Hz log: the same thickness and outcome, the
  // force figures from every fourth row (close), truth matched by time.
  const auto mb = json(base_ / "metrics.json"), ml = json(d / "metrics.json");
  EXPECT_TRUE(ml.at("ok").get<bool>()) << ml.dump();
  EXPECT_EQ(ml.at("outcome"), mb.at("outcome"));
  EXPECT_EQ(ml.at("thickness_mm").get<double>(), mb.at("thickness_mm").get<double>());
  EXPECT_NEAR(ml.at("measure_force_mean_n").get<double>(), mb.at("measure_force_mean_n").get<double>(), 0.02);
  EXPECT_NEAR(ml.at("thickness_truth_mm").get<double>(), mb.at("thickness_truth_mm").get<double>(), 1e-9);
  ASSERT_TRUE(ml.at("max_force_truth_n").is_number()) << "truth not matched to the 50 Hz log";
  EXPECT_LE(ml.at("max_force_truth_n").get<double>(), mb.at("max_force_truth_n").get<double>() + 1e-12);
}

TEST_F(LogOptions, CompressedLogIsThePlainLogGzipped) {
  const fs::path d = freshDir("log_compress");
  ASSERT_EQ(fly(d, {"--log-compress"}), 0) << slurp(d.string() + ".log");
  EXPECT_FALSE(fs::exists(d / "flight.csv"));
  ASSERT_TRUE(fs::exists(d / "flight.csv.gz"));
  EXPECT_TRUE(isGzip(d / "flight.csv.gz"));
  bool ok = false;
  const std::string content = gunzip(d / "flight.csv.gz", ok);
  EXPECT_TRUE(ok) << "the gzip stream is not complete (no trailer?)";
  const std::string plain = slurp(base_ / "flight.csv");
  EXPECT_EQ(content.size(), plain.size());
  EXPECT_TRUE(content == plain) << "the decompressed log differs from the plain run's";
  EXPECT_LT(fs::file_size(d / "flight.csv.gz") * 3, plain.size());
  // truth.csv stays plain; the report, metrics and report.html are built from the .gz.
  EXPECT_EQ(slurp(d / "truth.csv"), slurp(base_ / "truth.csv"));
  expectSameReport(base_, d);
  EXPECT_EQ(slurp(d / "metrics.json"), slurp(base_ / "metrics.json"));
  // report.html (built when three.js and chart.js are installed): the
  // target's traces from the .gz, as many rows as from the plain log, truth included.
  if (fs::exists(base_ / "report.html")) {
    ASSERT_TRUE(fs::exists(d / "report.html"));
    const auto rowsIn = [](const std::string& html) {
      const auto at = html.find("\"rows_in\":");
      return at == std::string::npos ? std::string() : html.substr(at, html.find_first_of(",}", at) - at);
    };
    const std::string html = slurp(d / "report.html");
    EXPECT_FALSE(rowsIn(html).empty());
    EXPECT_EQ(rowsIn(html), rowsIn(slurp(base_ / "report.html")));
    EXPECT_NE(html.find("\"ft\":["), std::string::npos) << "no truth trace";
  }
  if (fs::exists(base_ / "experiment.png")) {
    EXPECT_TRUE(fs::exists(d / "experiment.png")) << slurp(d / "plot.log");
  }
}

TEST_F(LogOptions, ResumeOfACompressedFolderWritesItsOwnCompressedLog) {
  // A resume never appends to the first run's log: its logs go to
  // DIR/resume_N/ (plain or compressed as the resume asks), the first run's
  // flight.csv.gz is left as it was.
  const fs::path d = freshDir("log_compress_resume");
  ASSERT_EQ(fly(d, {"--log-compress", "--no-plots"}), 0) << slurp(d.string() + ".log");
  const std::string first = slurp(d / "flight.csv.gz");
  const ProcessOutcome o = runAerondt({"run", kPaper, "--resume", d.string(), "--seed", kSeed, "-q",
                                       "--log-compress", "--log-rate", "100"},
                                      d.string() + ".resume.log");
  EXPECT_EQ(o.exit_code, 0) << slurp(d.string() + ".resume.log");
  EXPECT_EQ(slurp(d / "flight.csv.gz"), first);
  ASSERT_TRUE(fs::exists(d / "resume_1" / "flight.csv.gz")) << slurp(d.string() + ".resume.log");
  EXPECT_FALSE(fs::exists(d / "resume_1" / "flight.csv"));
  bool ok = false;
  const std::string resumed = gunzip(d / "resume_1" / "flight.csv.gz", ok);
  EXPECT_TRUE(ok);
  const std::string header = slurp(base_ / "flight.csv").substr(0, slurp(base_ / "flight.csv").find('\n') + 1);
  EXPECT_EQ(resumed.substr(0, header.size()), header);
  const auto t = timeColumn(resumed);
  for (std::size_t i = 1; i < t.size(); ++i) ASSERT_NEAR(t[i] - t[i - 1], 0.01, 1e-9) << "row " << i;
  const auto r = json(d / "report.json");
  ASSERT_EQ(r.at("targets").size(), 1u);
  EXPECT_EQ(r.at("targets")[0].at("status"), "measured");
  if (fs::exists(base_ / "report.html")) {
    EXPECT_TRUE(fs::exists(d / "report.html"));
  }
}

TEST(LogOptionsRefused, RateNotDividingThePlatformRateIsInvalidInput) {
  for (const std::string rate : {"7", "0", "-50", "nan", "inf", "abc", "300"}) {
    const fs::path d = freshDir("log_rate_bad");
    const fs::path err = d.string() + ".log";
    const ProcessOutcome o = runAerondt({"run", kPaper, "--out", d.string(), "-q", "--log-rate", rate}, err);
    EXPECT_EQ(o.exit_code, 2) << rate << ": " << slurp(err);
    const std::string text = slurp(err);
    EXPECT_NE(text.find("--log-rate " + rate), std::string::npos) << text;
    if (rate == "7" || rate == "300") {
      EXPECT_NE(text.find("valid rates: 1000, 500, 250, 200, 125, 100, 50"), std::string::npos) << text;
    }
    EXPECT_FALSE(fs::exists(d)) << rate << ": something was written to --out";
  }
}

}  // namespace
