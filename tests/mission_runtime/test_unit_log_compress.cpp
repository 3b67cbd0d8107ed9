// The flight log gzip-compressed as it is written (`aerondt run
// --log-compress`): the same rows as the plain log once read back, a file
// complete after the recorder is gone, a failed write that stops that log
// alone (the recorder never throws, truth.csv goes on), and the readers
// (readCsv, logPath, computeMetrics) taking flight.csv.gz.
#include "csv_table.hpp"
#include "flight_recorder.hpp"

#include "aerondt/mission/metrics.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace aerondt::mission {
namespace {

namespace fs = std::filesystem;
using detail::FlightRecorder;
using detail::FlightSample;

std::string dirFor(const std::string& name) {
  const auto d = fs::path(AERONDT_TEST_OUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

struct Rows {
  Telemetry tel;
  ControllerState ctrl;
  Setpoint sp;
  GroundTruth gt;
  FlightSample sample(int i) {
    tel.pose.position = Eigen::Vector3d(0.001 * i, 1.0 / 3.0, 1.4 + 1e-7 * i);
    ctrl.force_estimate_world = Eigen::Vector3d(-2.0 + 0.01 * std::sin(i), 0.0, 0.1);
    FlightSample s;
    s.state = 2 + i % 5;
    s.target_index = 0;
    s.tel = &tel;
    s.ctrl = &ctrl;
    s.setpoint = &sp;
    s.force_normal_n = 2.0 + 0.01 * std::sin(i);
    return s;
  }
};

void record(const std::string& dir, bool compress, int rows) {
  FlightRecorder rec(dir, true, compress);
  Rows r;
  for (int i = 0; i < rows; ++i) {
    rec.flight(0.005 * i, r.sample(i));
    rec.truth(0.005 * i, 2, r.gt);
    if (i % 1000 == 0) rec.flush();
  }
  EXPECT_EQ(rec.takeError(), "");
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FlightLogCompressed, ReadsBackAsThePlainLog) {
  const std::string plain = dirFor("log_plain"), gz = dirFor("log_gz");
  record(plain, false, 5000);
  record(gz, true, 5000);
  EXPECT_FALSE(fs::exists(gz + "/flight.csv"));
  ASSERT_TRUE(fs::exists(gz + "/flight.csv.gz"));
  EXPECT_EQ(slurp(gz + "/flight.csv.gz").substr(0, 2), "\x1f\x8b");
  EXPECT_LT(fs::file_size(gz + "/flight.csv.gz") * 3, fs::file_size(plain + "/flight.csv"));
  EXPECT_EQ(slurp(gz + "/truth.csv"), slurp(plain + "/truth.csv"));  // truth stays plain
  EXPECT_EQ(detail::logPath(gz, "flight.csv"), gz + "/flight.csv.gz");
  EXPECT_EQ(detail::logPath(plain, "flight.csv"), plain + "/flight.csv");
  const detail::CsvTable a = detail::readCsv(plain + "/flight.csv");
  const detail::CsvTable b = detail::readCsv(gz + "/flight.csv.gz");
  ASSERT_TRUE(a.ok) << a.reason;
  ASSERT_TRUE(b.ok) << b.reason;
  EXPECT_EQ(a.names, b.names);
  ASSERT_EQ(b.rows(), 5000u);
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    for (std::size_t i = 0; i < a.rows(); ++i) {
      const double x = a.columns[c][i], y = b.columns[c][i];
      ASSERT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << a.names[c] << " row " << i;
    }
  }
}

TEST(FlightLogCompressed, ATruncatedFileGivesTheRowsBeforeTheCut) {
  // A run killed mid-flight: no gzip trailer; what was flushed reads back.
  const std::string gz = dirFor("log_gz_cut");
  record(gz, true, 3000);
  const std::string whole = slurp(gz + "/flight.csv.gz");
  std::ofstream(gz + "/cut.csv.gz", std::ios::binary) << whole.substr(0, whole.size() * 2 / 3);
  const detail::CsvTable t = detail::readCsv(gz + "/cut.csv.gz");
  ASSERT_TRUE(t.ok) << t.reason;
  EXPECT_GT(t.rows(), 1000u);
  EXPECT_LT(t.rows(), 3000u);
}

/// The descriptor of the open file `path` in this process, or -1.
int openFd(const std::string& path) {
  for (const auto& e : fs::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const fs::path target = fs::read_symlink(e.path(), ec);
    if (!ec && target == fs::path(path)) return std::stoi(e.path().filename().string());
  }
  return -1;
}

TEST(FlightLogCompressed, AFailedWriteStopsThatLogAloneAndNeverThrows) {
  const std::string dir = dirFor("log_gz_full");
  {
    FlightRecorder rec(dir, true, true);
    Rows r;
    for (int i = 0; i < 200; ++i) {
      rec.flight(0.005 * i, r.sample(i));
      rec.truth(0.005 * i, 2, r.gt);
    }
    rec.flush();
    ASSERT_EQ(rec.takeError(), "");
    // The disk fills for flight.csv.gz (its descriptor now writes to /dev/full).
    const int fd = openFd(fs::canonical(dir + "/flight.csv.gz").string());
    ASSERT_GE(fd, 0);
    const int full = ::open("/dev/full", O_WRONLY);
    ASSERT_GE(full, 0);
    ASSERT_GE(::dup2(full, fd), 0);
    ::close(full);
    std::string error;
    for (int i = 200; i < 20000 && error.empty(); ++i) {
      EXPECT_NO_THROW(rec.flight(0.005 * i, r.sample(i)));
      EXPECT_NO_THROW(rec.truth(0.005 * i, 2, r.gt));
      if (i % 500 == 0) {
        EXPECT_NO_THROW(rec.flush());
      }
      error = rec.takeError();
    }
    EXPECT_EQ(error.rfind("flight.csv.gz: flight log", 0), 0u) << error;
    EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
    for (int i = 0; i < 10; ++i) {
      EXPECT_NO_THROW(rec.flight(200.0 + i, r.sample(i)));
      EXPECT_NO_THROW(rec.truth(200.0 + i, 2, r.gt));
    }
    EXPECT_NO_THROW(rec.flush());
    EXPECT_EQ(rec.takeError(), "");  // handed over once
  }  // the destructor closes both files, throwing nothing
  const detail::CsvTable truth = detail::readCsv(dir + "/truth.csv");
  ASSERT_TRUE(truth.ok);
  EXPECT_GT(truth.rows(), 200u);  // truth.csv went on
  const detail::CsvTable flight = detail::readCsv(dir + "/flight.csv.gz");
  ASSERT_TRUE(flight.ok) << flight.reason;
  EXPECT_EQ(flight.rows(), 200u);  // what was flushed before the disk filled
}

TEST(FlightLogCompressed, MetricsReadTheCompressedLogAndTruthAtAnotherRate) {
  // 50 Hz flight log (compressed), 200 Hz truth: truth matched by time.
  const std::string dir = dirFor("log_gz_metrics");
  {
    FlightRecorder rec(dir, true, true);
    Rows r;
    for (int i = 0; i < 2000; ++i) {
      r.gt.contact_force_world_n = Eigen::Vector3d(-2.5, 0.0, 0.0);
      r.gt.probe_in_contact = true;
      r.gt.thickness_truth_mm = 4.0;
      if (i % 4 == 0) rec.flight(0.005 * i, r.sample(i));
      rec.truth(0.005 * i, 5, r.gt);
    }
  }
  std::ofstream(dir + "/events.jsonl")
      << R"({"t_s":0.0,"kind":"target","message":"t","index":0,"id":"a","position":[0,0,0],"normal":[-1,0,0]})"
      << "\n";
  const ExperimentMetrics m = computeMetrics(dir);
  ASSERT_TRUE(m.ok()) << m.status.reason();
  ASSERT_EQ(m.targets.size(), 1u);
  EXPECT_NEAR(m.targets[0].max_force_truth_n, 2.5, 1e-12);
  EXPECT_NEAR(m.targets[0].thickness_truth_mm, 4.0, 1e-12);
  EXPECT_NEAR(m.targets[0].measure_force_truth_mean_n, 2.5, 1e-12);
}

}  // namespace
}  // namespace aerondt::mission
