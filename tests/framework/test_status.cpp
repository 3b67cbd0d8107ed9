// aerondt::Status and aerondt::Result<T> (core/status.hpp), and the one
// precondition macro (core/error.hpp).
#include "aerondt/core/status.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace aerondt {
namespace {

Result<double> half(double x) {
  if (!(x > 0.0)) return Status::invalidInput("x = " + std::to_string(x) + ": must be > 0");
  return x / 2.0;
}

TEST(Status, DefaultIsOkWithoutReason) {
  const Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::Ok);
  EXPECT_TRUE(s.reason().empty());
  EXPECT_EQ(s.toString(), "ok");
  EXPECT_EQ(Status::success(), s);
}

TEST(Status, FactoriesSetTheirCodeAndKeepTheReason) {
  const std::pair<Status, StatusCode> cases[] = {
      {Status::invalidInput("a"), StatusCode::InvalidInput},
      {Status::invalidStart("a"), StatusCode::InvalidStart},
      {Status::invalidGoal("a"), StatusCode::InvalidGoal},
      {Status::timeout("a"), StatusCode::Timeout},
      {Status::noSolution("a"), StatusCode::NoSolution},
      {Status::ioError("a"), StatusCode::IoError},
      {Status::unavailable("a"), StatusCode::Unavailable},
      {Status::aborted("a"), StatusCode::Aborted},
      {Status::cancelled("a"), StatusCode::Cancelled},
      {Status::internal("a"), StatusCode::Internal},
  };
  for (const auto& [s, code] : cases) {
    EXPECT_FALSE(s.ok()) << s;
    EXPECT_EQ(s.code(), code);
    EXPECT_EQ(s.reason(), "a");
  }
}

TEST(Status, NamesAreStableAndPrintable) {
  EXPECT_STREQ(toString(StatusCode::Ok), "ok");
  EXPECT_STREQ(toString(StatusCode::InvalidInput), "invalid_input");
  EXPECT_STREQ(toString(StatusCode::InvalidStart), "invalid_start");
  EXPECT_STREQ(toString(StatusCode::InvalidGoal), "invalid_goal");
  EXPECT_STREQ(toString(StatusCode::Timeout), "timeout");
  EXPECT_STREQ(toString(StatusCode::NoSolution), "no_solution");
  EXPECT_STREQ(toString(StatusCode::IoError), "io_error");
  EXPECT_STREQ(toString(StatusCode::Unavailable), "unavailable");
  EXPECT_STREQ(toString(StatusCode::Aborted), "aborted");
  EXPECT_STREQ(toString(StatusCode::Cancelled), "cancelled");
  EXPECT_STREQ(toString(StatusCode::Internal), "internal");
  static_assert(toString(StatusCode::Timeout)[0] == 't', "usable in constant expressions");

  const Status s = Status::timeout("no path found within 1 s");
  EXPECT_EQ(s.toString(), "timeout: no path found within 1 s");
  std::ostringstream os;
  os << s << " / " << StatusCode::NoSolution;
  EXPECT_EQ(os.str(), "timeout: no path found within 1 s / no_solution");
}

TEST(Status, EqualityComparesCodeAndReason) {
  EXPECT_EQ(Status::timeout("x"), Status(StatusCode::Timeout, "x"));
  EXPECT_NE(Status::timeout("x"), Status::timeout("y"));
  EXPECT_NE(Status::timeout("x"), Status::noSolution("x"));
}

TEST(Result, HoldsAValue) {
  Result<double> r = half(3.0);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.status().ok());
  EXPECT_DOUBLE_EQ(r.value(), 1.5);
  EXPECT_DOUBLE_EQ(*r, 1.5);
  *r = 4.0;
  EXPECT_DOUBLE_EQ(r.value(), 4.0);
  EXPECT_DOUBLE_EQ(r.value_or(-1.0), 4.0);
}

TEST(Result, HoldsTheReasonWhenThereIsNoValue) {
  const Result<double> r = half(-1.0);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::InvalidInput);
  EXPECT_NE(r.status().reason().find("must be > 0"), std::string::npos);
  EXPECT_DOUBLE_EQ(r.value_or(-1.0), -1.0);
}

TEST(Result, ValueWithoutOneIsABrokenPrecondition) {
  const Result<double> r = half(0.0);
  try {
    (void)r.value();
    FAIL() << "value() of a failed Result returned";
  } catch (const std::invalid_argument& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("precondition failed"), std::string::npos) << s;
    EXPECT_NE(s.find("invalid_input: x = 0"), std::string::npos) << s;  // the status, printed
  }
  EXPECT_THROW((void)*r, std::invalid_argument);
}

TEST(Result, AnOkStatusIsNoValue) {
  EXPECT_THROW((void)Result<int>{Status::success()}, std::invalid_argument);
}

TEST(Result, MoveOnlyValuesAndArrow) {
  Result<std::unique_ptr<std::string>> r = std::make_unique<std::string>("map");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->get()->size(), 3u);
  std::unique_ptr<std::string> taken = std::move(r).value();
  EXPECT_EQ(*taken, "map");

  struct Plan {
    double length_m = 0.0;
  };
  const Result<Plan> p = Plan{2.5};
  EXPECT_DOUBLE_EQ(p->length_m, 2.5);
}

TEST(Precondition, PrintsTheConditionAndTheValues) {
  const int rate_hz = -3;
  try {
    AERONDT_THROW_UNLESS(rate_hz > 0, "module", "fast", "rate_hz", rate_hz);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("precondition failed: rate_hz > 0 at "), std::string::npos) << s;
    EXPECT_NE(s.find("test_status.cpp:"), std::string::npos) << s;
    EXPECT_NE(s.find("; module fast rate_hz -3"), std::string::npos) << s;
  }
  // No values: the condition and the place are the message.
  EXPECT_THROW(AERONDT_THROW_UNLESS(rate_hz > 0), std::invalid_argument);
  AERONDT_THROW_UNLESS(rate_hz < 0);  // holds: nothing happens
}

}  // namespace
}  // namespace aerondt
