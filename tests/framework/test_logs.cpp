// Flight log (CSV) and event log (JSON lines): contents, flush behaviour.
#include "aerondt/log/flight_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace aerondt {
namespace {

namespace fs = std::filesystem;

class LogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("aerondt_test_logs_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  static std::vector<std::string> lines(const std::string& p) {
    std::ifstream in(p);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  fs::path dir_;
};

TEST_F(LogTest, FlightLogWritesHeaderAndRowsThatReadBackExactly) {
  const std::string p = path("flight.csv");
  {
    FlightLog log(p, {"x_m", "force_n"});
    log.row(0.005, {0.1, -2.5});
    log.row(0.01, {1.0 / 3.0, 1e-12});
    EXPECT_EQ(log.rows(), 2u);
  }
  const auto l = lines(p);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0], "t_s,x_m,force_n");
  EXPECT_EQ(l[1], "0.005,0.1,-2.5");
  // Shortest round-trip text: parsing gives the same double back.
  std::istringstream row(l[2]);
  std::string t, a, b;
  std::getline(row, t, ',');
  std::getline(row, a, ',');
  std::getline(row, b, ',');
  EXPECT_EQ(std::stod(a), 1.0 / 3.0);
  EXPECT_EQ(std::stod(b), 1e-12);
}

TEST_F(LogTest, FlightLogIsBufferedAndFlushesOnRequestAndDestruction) {
  const std::string p = path("flight.csv");
  auto log = std::make_unique<FlightLog>(p, std::vector<std::string>{"v"});
  EXPECT_EQ(lines(p).size(), 1u);  // header written at once
  for (int i = 0; i < 100; ++i) log->row(i * 0.01, {static_cast<double>(i)});
  EXPECT_EQ(lines(p).size(), 1u);  // still buffered (100 short rows < one chunk)
  log->flush();
  EXPECT_EQ(lines(p).size(), 101u);
  log->row(1.0, {100.0});
  log.reset();  // destruction flushes
  const auto l = lines(p);
  ASSERT_EQ(l.size(), 102u);
  EXPECT_EQ(l.back(), "1,100");
}

TEST_F(LogTest, FlightLogWritesLargeRunsCompletely) {
  const std::string p = path("flight.csv");
  const int n = 20000;  // several buffer chunks
  {
    FlightLog log(p, {"a", "b", "c"});
    std::vector<double> v(3);
    for (int i = 0; i < n; ++i) {
      v = {static_cast<double>(i), 0.5 * i, -1.0 * i};
      log.row(i * 0.005, v);
    }
  }
  const auto l = lines(p);
  ASSERT_EQ(l.size(), static_cast<std::size_t>(n + 1));
  EXPECT_EQ(l[n], "99.995,19999,9999.5,-19999");
}

TEST_F(LogTest, FlightLogRejectsBadRowsAndColumns) {
  const std::string p = path("flight.csv");
  FlightLog log(p, {"a", "b"});
  EXPECT_THROW(log.row(0.0, {1.0}), std::invalid_argument);
  EXPECT_THROW(FlightLog(path("x.csv"), {"a", "a"}), std::invalid_argument);
  EXPECT_THROW(FlightLog(path("y.csv"), {"t_s"}), std::invalid_argument);
  try {
    FlightLog bad((dir_ / "no_such_dir" / "f.csv").string(), {"a"});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir"), std::string::npos);
  }
}

TEST_F(LogTest, FlightLogQuotesColumnNamesThatNeedIt) {
  const std::string p = path("flight.csv");
  { FlightLog log(p, {"a,b", "c"}); }
  EXPECT_EQ(lines(p)[0], "t_s,\"a,b\",c");
}

TEST_F(LogTest, EventLogWritesOneJsonObjectPerLineAndFlushesEachWrite) {
  const std::string p = path("events.jsonl");
  EventLog log(p);
  log.write(1.5, "state", "Approach");
  // Flushed already, while the log is still open.
  auto l = lines(p);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0], R"({"t_s":1.5,"kind":"state","message":"Approach"})");
  log.writeJson(2.0, "measurement", "ok \"quoted\"\n", R"({"thickness_mm": 6.1, "kind": "x"})");
  l = lines(p);
  ASSERT_EQ(l.size(), 2u);
  const auto j = nlohmann::json::parse(l[1]);
  EXPECT_EQ(j["t_s"], 2.0);
  EXPECT_EQ(j["kind"], "measurement");  // standard fields win over extras
  EXPECT_EQ(j["message"], "ok \"quoted\"\n");
  EXPECT_EQ(j["thickness_mm"], 6.1);
  EXPECT_THROW(log.writeJson(3.0, "k", "m", "[1,2]"), std::invalid_argument);
  EXPECT_THROW(log.writeJson(3.0, "k", "m", "{oops"), std::invalid_argument);
  log.write(4.0, "warning", std::string("bad utf8 \xff"));  // must not throw
  EXPECT_EQ(lines(p).size(), 3u);
}

}  // namespace
}  // namespace aerondt
