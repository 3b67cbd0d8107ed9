// Parameter parsing and validation: each error says what was expected.
#include "aerondt/core/params.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace aerondt {
namespace {

std::string errorOf(const ParamDecl& d, const std::string& text) {
  try {
    (void)parseParam(d, text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Params, ParsesEachType) {
  EXPECT_DOUBLE_EQ(std::get<double>(parseParam(ParamDecl::real("f", 0, "N", ""), " 2.5 ")), 2.5);
  EXPECT_EQ(std::get<std::int64_t>(parseParam(ParamDecl::integer("n", 0, ""), "-7")), -7);
  EXPECT_TRUE(std::get<bool>(parseParam(ParamDecl::flag("b", false, ""), "yes")));
  EXPECT_FALSE(std::get<bool>(parseParam(ParamDecl::flag("b", true, ""), "off")));
  EXPECT_EQ(std::get<std::string>(parseParam(ParamDecl::text("s", "", ""), " abc ")), "abc");
  const auto v = std::get<Eigen::Vector3d>(
      parseParam(ParamDecl::vec3("p", Eigen::Vector3d::Zero(), "m", ""), "1, 2 3"));
  EXPECT_EQ(v, Eigen::Vector3d(1, 2, 3));
}

TEST(Params, RangeErrorNamesParameterValueAndRange) {
  const auto d = ParamDecl::real("force_n", 5.0, "N", "contact force", 0.0, 20.0);
  const std::string e = errorOf(d, "25");
  EXPECT_NE(e.find("force_n"), std::string::npos) << e;
  EXPECT_NE(e.find("'25'"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 20]"), std::string::npos) << e;
  EXPECT_NE(e.find("N"), std::string::npos) << e;
  EXPECT_EQ(errorOf(d, "20"), "");  // bounds are inclusive
  EXPECT_NE(errorOf(d, "-0.001"), "");
}

TEST(Params, RejectsMalformedNumbers) {
  const auto d = ParamDecl::real("x", 0, "m", "");
  for (const char* bad : {"", "abc", "1.0m", "nan", "inf", "1e999"}) {
    EXPECT_NE(errorOf(d, bad).find("not a finite number"), std::string::npos) << bad;
  }
  const auto n = ParamDecl::integer("count", 0, "", 1, 5);
  EXPECT_NE(errorOf(n, "2.5").find("not an integer"), std::string::npos);
  EXPECT_NE(errorOf(n, "9").find("out of range"), std::string::npos);
}

TEST(Params, ChoicesListTheAllowedValues) {
  const auto d = ParamDecl::text("mode", "fast", "", {"fast", "safe"});
  EXPECT_EQ(std::get<std::string>(parseParam(d, "safe")), "safe");
  const std::string e = errorOf(d, "reckless");
  EXPECT_NE(e.find("fast|safe"), std::string::npos) << e;
}

TEST(Params, Vec3NeedsExactlyThreeNumbersEachInRange) {
  const auto d = ParamDecl::vec3("p", Eigen::Vector3d::Zero(), "m", "", -1.0, 1.0);
  EXPECT_NE(errorOf(d, "1 2").find("three numbers"), std::string::npos);
  EXPECT_NE(errorOf(d, "1 2 3 4").find("three numbers"), std::string::npos);
  EXPECT_NE(errorOf(d, "0 0 x").find("three numbers"), std::string::npos);
  EXPECT_NE(errorOf(d, "0 0 1.5").find("out of range"), std::string::npos);
}

TEST(Params, BoolErrorSaysWhatIsAccepted) {
  const std::string e = errorOf(ParamDecl::flag("armed", false, ""), "maybe");
  EXPECT_NE(e.find("armed"), std::string::npos) << e;
  EXPECT_NE(e.find("true|false"), std::string::npos) << e;
}

TEST(ParamSet, DefaultsSkipRequiredAndSetFromTextValidates) {
  ParamDecl req = ParamDecl::real("mass_kg", 0, "kg", "vehicle mass");
  req.required = true;
  const std::vector<ParamDecl> decls = {ParamDecl::real("gain", 2.0, "", ""), req};
  ParamSet p = ParamSet::defaults(decls);
  EXPECT_TRUE(p.has("gain"));
  EXPECT_FALSE(p.has("mass_kg"));
  p.setFromText(decls, "mass_kg", "2.3");
  EXPECT_DOUBLE_EQ(p.real("mass_kg"), 2.3);
  try {
    p.setFromText(decls, "masss_kg", "2.3");
    FAIL() << "unknown parameter accepted";
  } catch (const std::invalid_argument& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("unknown parameter 'masss_kg'"), std::string::npos) << s;
    EXPECT_NE(s.find("gain, mass_kg"), std::string::npos) << s;
  }
  EXPECT_THROW((void)p.text("gain"), std::invalid_argument);  // wrong type
  EXPECT_THROW((void)p.real("missing"), std::out_of_range);
}

TEST(ParamSet, IntegerReadsAsReal) {
  ParamSet p;
  p.set("n", std::int64_t{3});
  EXPECT_DOUBLE_EQ(p.real("n"), 3.0);
}

TEST(Params, FormatRoundTrips) {
  EXPECT_EQ(formatParam(ParamValue{0.1}), "0.1");
  EXPECT_EQ(formatParam(ParamValue{true}), "true");
  EXPECT_EQ(formatParam(ParamValue{Eigen::Vector3d(1, -2, 0.5)}), "1 -2 0.5");
  const auto d = ParamDecl::vec3("p", Eigen::Vector3d::Zero(), "m", "");
  const ParamValue v = Eigen::Vector3d(0.1, 1e-7, -3);
  EXPECT_EQ(std::get<Eigen::Vector3d>(parseParam(d, formatParam(v))), std::get<Eigen::Vector3d>(v));
}

}  // namespace
}  // namespace aerondt
