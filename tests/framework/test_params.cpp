// Parameter parsing and validation: each error says what was expected; and
// ParamBindings, which declare a parameter and the field it fills at once.
#include "aerondt/core/param_bindings.hpp"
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


// --- ParamBindings ----------------------------------------------------------

enum class Speed { Slow, Fast };

struct Inner {
  double k_yaw = 0.0;
};

struct Config {
  double gain = 0.0;
  Inner inner;
  unsigned window = 0;
  int offset = 0;
  bool armed = false;
  std::string name;
  std::string world;
  std::string mode;
  Speed speed = Speed::Slow;
  Eigen::Vector3d kp = Eigen::Vector3d::Zero();
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  double scaled = 0.0;  ///< set through a setter
};

ParamBindings<Config> configBindings() {
  ParamBindings<Config> b;
  b.real("gain", &Config::gain, 2.0, "1/s", "a gain", 0.0, 10.0)
      .real("k_yaw", [](Config& c) -> auto& { return c.inner.k_yaw; }, 3.0, "1/s", "nested")
      .integer("window", &Config::window, 5, "readings", 1, 64)
      .integer("offset", &Config::offset, -2, "signed")
      .flag("armed", &Config::armed, true, "a flag")
      .text("name", &Config::name, "", "free text")
      .text("mode", &Config::mode, "a", "one of two", {"a", "b"})
      .choice("speed", &Config::speed, "fast", "an enum",
              {{"slow", Speed::Slow}, {"fast", Speed::Fast}})
      .vec3("kp", &Config::kp, Eigen::Vector3d(14, 14, 20), "1/s^2", "diagonal", 0.0, 1e4)
      .vec3("origin", &Config::origin, Eigen::Vector3d(1, 2, 3), "m", "float vector")
      .real("scaled_mm", [](Config& c, double mm) { c.scaled = mm / 1000.0; }, 5.0, "mm", "setter")
      .text("world", &Config::world, "", "required").required();
  return b;
}

TEST(ParamBindings, DeclarationsAreTheBuildersOnes) {
  const auto decls = configBindings().declarations();
  ASSERT_EQ(decls.size(), 12u);
  const ParamDecl& gain = decls[0];
  const ParamDecl ref = ParamDecl::real("gain", 2.0, "1/s", "a gain", 0.0, 10.0);
  EXPECT_EQ(gain.name, ref.name);
  EXPECT_EQ(gain.type, ParamType::Double);
  EXPECT_EQ(gain.unit, ref.unit);
  EXPECT_EQ(gain.help, ref.help);
  EXPECT_EQ(gain.min, ref.min);
  EXPECT_EQ(gain.max, ref.max);
  EXPECT_EQ(std::get<double>(gain.default_value), 2.0);
  EXPECT_EQ(decls[2].type, ParamType::Int);
  EXPECT_EQ(std::get<std::int64_t>(decls[2].default_value), 5);
  EXPECT_EQ(decls[4].type, ParamType::Bool);
  EXPECT_EQ(decls[6].choices, (std::vector<std::string>{"a", "b"}));
  // A choice is a string parameter listing the mapped names.
  EXPECT_EQ(decls[7].type, ParamType::String);
  EXPECT_EQ(decls[7].choices, (std::vector<std::string>{"slow", "fast"}));
  EXPECT_EQ(std::get<std::string>(decls[7].default_value), "fast");
  EXPECT_EQ(decls[8].type, ParamType::Vec3);
  EXPECT_EQ(decls[8].unit, "1/s^2");
  EXPECT_FALSE(decls[10].required);
  EXPECT_TRUE(decls[11].required);
}

TEST(ParamBindings, ReadFillsEveryFieldWithDefaultsForWhatIsNotGiven) {
  const auto b = configBindings();
  ParamSet p;
  p.set("world", std::string("duct"));
  const Config c = b.read(p);
  EXPECT_EQ(c.gain, 2.0);
  EXPECT_EQ(c.inner.k_yaw, 3.0);
  EXPECT_EQ(c.window, 5u);
  EXPECT_EQ(c.offset, -2);
  EXPECT_TRUE(c.armed);
  EXPECT_EQ(c.name, "");
  EXPECT_EQ(c.world, "duct");
  EXPECT_EQ(c.mode, "a");
  EXPECT_EQ(c.speed, Speed::Fast);
  EXPECT_EQ(c.kp, Eigen::Vector3d(14, 14, 20));
  EXPECT_EQ(c.origin, Eigen::Vector3f(1, 2, 3));
  EXPECT_DOUBLE_EQ(c.scaled, 0.005);
}

TEST(ParamBindings, ApplyTakesTheGivenValues) {
  const auto b = configBindings();
  const auto decls = b.declarations();
  ParamSet p = ParamSet::defaults(decls);
  p.setFromText(decls, "gain", "7.5");
  p.setFromText(decls, "k_yaw", "0.5");
  p.setFromText(decls, "window", "12");
  p.setFromText(decls, "armed", "false");
  p.setFromText(decls, "speed", "slow");
  p.setFromText(decls, "kp", "1 2 3");
  p.setFromText(decls, "origin", "0.5 0 -1");
  p.setFromText(decls, "scaled_mm", "250");
  p.setFromText(decls, "world", "plant");
  Config c;
  b.apply(p, c);
  EXPECT_EQ(c.gain, 7.5);
  EXPECT_EQ(c.inner.k_yaw, 0.5);
  EXPECT_EQ(c.window, 12u);
  EXPECT_FALSE(c.armed);
  EXPECT_EQ(c.speed, Speed::Slow);
  EXPECT_EQ(c.kp, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(c.origin, Eigen::Vector3f(0.5f, 0.0f, -1.0f));
  EXPECT_DOUBLE_EQ(c.scaled, 0.25);
  EXPECT_EQ(c.world, "plant");
  // A real may be given as an integer (as ParamSet::real reads it).
  p.set("gain", std::int64_t{4});
  EXPECT_EQ(b.read(p).gain, 4.0);
}

TEST(ParamBindings, RangesAndChoicesAreStillCheckedWhereTextIsParsed) {
  const auto decls = configBindings().declarations();
  ParamSet p = ParamSet::defaults(decls);
  EXPECT_THROW(p.setFromText(decls, "gain", "10.5"), std::invalid_argument);
  EXPECT_THROW(p.setFromText(decls, "window", "0"), std::invalid_argument);
  EXPECT_THROW(p.setFromText(decls, "kp", "1 2 -3"), std::invalid_argument);
  EXPECT_THROW(p.setFromText(decls, "mode", "c"), std::invalid_argument);
  EXPECT_NE(errorOf(decls[7], "medium").find("slow|fast"), std::string::npos);
  EXPECT_EQ(p.real("gain"), 2.0);  // unchanged
}

TEST(ParamBindings, UnknownMissingAndMistypedValuesAreRejected) {
  const auto b = configBindings();
  ParamSet p;
  p.set("world", std::string("duct"));
  p.set("gian", 1.0);  // a misspelling set in code
  try {
    (void)b.read(p);
    FAIL() << "unknown parameter accepted";
  } catch (const std::invalid_argument& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("unknown parameter 'gian'"), std::string::npos) << s;
  }
  // Required and not given.
  try {
    (void)b.read(ParamSet{});
    FAIL() << "missing required parameter accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'world' is required"), std::string::npos) << e.what();
  }
  ParamSet q;
  q.set("world", std::string("duct"));
  q.set("armed", 1.0);  // wrong type
  EXPECT_THROW((void)b.read(q), std::invalid_argument);
  q = ParamSet{};
  q.set("world", std::string("duct"));
  q.set("window", std::int64_t{-1});  // does not fit the unsigned field
  EXPECT_THROW((void)b.read(q), std::invalid_argument);
  q.set("window", std::int64_t{3});
  q.set("speed", std::string("medium"));  // a choice set in code skips parseParam
  EXPECT_THROW((void)b.read(q), std::invalid_argument);
}

TEST(ParamBindings, ANameIsDeclaredOnce) {
  ParamBindings<Config> b;
  b.real("gain", &Config::gain, 1.0, "", "");
  EXPECT_THROW(b.flag("gain", &Config::armed, false, ""), std::logic_error);
  EXPECT_THROW(b.choice("speed", &Config::speed, "medium", "", {{"slow", Speed::Slow}}),
               std::logic_error);  // the default must be a choice
  EXPECT_EQ(b.declarations().size(), 1u);
}

}  // namespace
}  // namespace aerondt
