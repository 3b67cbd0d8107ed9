// The VARY file: parsing, errors with their line, and the seeded draws (the
// same seed always gives the same draw; values within their distribution).
#include "aerondt/core/error.hpp"
#include "campaign/apply_draw.hpp"
#include "campaign/vary.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace aerondt::campaign;

namespace {
const char* kVary = R"(<?xml version="1.0"?>
<Vary name="t">
  <Draw name="mass" on="platform" param="added_mass_kg" dist="uniform" min="-0.3" max="0.3"/>
  <Draw name="lat" on="vehicle" param="fc_latency_s" mode="add" dist="normal" mean="0.01" std="0.02" min="0" max="0.05"/>
  <Draw name="ferro" on="world" param="ferromagnetic" dist="flag" probability="0.8"/>
  <Draw name="tilt" on="world" param="surface_tilt_deg" dist="uniform" min="0" max="20"/>
  <Set on="controller" param="inner_loop_bandwidth" value="14"/>
</Vary>)";
}  // namespace

TEST(Vary, ColumnsInDrawOrderWithAzimuthsAndNoSets) {
  const VarySpec s = parseVary(kVary, "t.xml");
  ASSERT_EQ(s.items.size(), 5u);
  EXPECT_EQ(drawColumns(s), (std::vector<std::string>{"mass", "lat", "ferro", "tilt", "tilt_azimuth_deg"}));
}

TEST(Vary, SameSeedSameDrawOtherSeedOtherDraw) {
  const VarySpec s = parseVary(kVary, "t.xml");
  const Draw a = drawRun(s, 7), b = drawRun(s, 7), c = drawRun(s, 8);
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, c.values);
}

TEST(Vary, DrawsStayInTheirDistributions) {
  const VarySpec s = parseVary(kVary, "t.xml");
  int ferro = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const Draw d = drawRun(s, 100 + static_cast<std::uint64_t>(k));
    EXPECT_GE(d.value("mass"), -0.3);
    EXPECT_LE(d.value("mass"), 0.3);
    EXPECT_GE(d.value("lat"), 0.0);   // clamped normal
    EXPECT_LE(d.value("lat"), 0.05);
    EXPECT_GE(d.value("tilt_azimuth_deg"), 0.0);
    EXPECT_LT(d.value("tilt_azimuth_deg"), 360.0);
    ferro += d.value("ferro") > 0.5 ? 1 : 0;
  }
  // Binomial(2000, 0.8): std 17.9, so 5 sigma is +-90.
  EXPECT_NEAR(ferro, 0.8 * n, 90);
}

TEST(Vary, ErrorsNameTheLine) {
  try {
    (void)parseVary("<Vary>\n<Draw name=\"x\" on=\"world\" param=\"gusts\" dist=\"uniform\" min=\"0\" max=\"1\"/>\n</Vary>", "bad.xml");
    FAIL() << "expected a ConfigError";
  } catch (const aerondt::ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("unknown param 'gusts'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parseVary("<Vary><Draw name=\"x\" on=\"vehicle\" param=\"mass_kg\" dist=\"uniform\" min=\"2\" max=\"1\"/></Vary>", "b.xml"),
               aerondt::ConfigError);
  EXPECT_THROW((void)parseVary("<Vary><Draw name=\"x\" on=\"vehicle\" param=\"mass_kg\" dist=\"flag\" probability=\"0.5\" mode=\"scale\"/></Vary>", "b.xml"),
               aerondt::ConfigError);
  EXPECT_THROW((void)parseVary("<Vary><Draw on=\"vehicle\" param=\"mass_kg\" dist=\"uniform\" min=\"1\" max=\"2\" colour=\"red\"/></Vary>", "b.xml"),
               aerondt::ConfigError);
}

TEST(Vary, TangentIsUnitAndPerpendicular) {
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, -0.5, 0.8)}) {
    for (double az : {0.0, 1.0, 4.0}) {
      const Eigen::Vector3d t = detail::tangent(n, az);
      EXPECT_NEAR(t.norm(), 1.0, 1e-12);
      EXPECT_NEAR(t.dot(n.normalized()), 0.0, 1e-12);
    }
  }
}
