// World files: the shipped worlds load; every bad file gives a ConfigError
// naming the line and what was expected.
#include "aerondt/core/error.hpp"
#include "aerondt/sim/world_loader.hpp"

#include <gtest/gtest.h>

#include <string>

namespace aerondt::sim {
namespace {

TEST(WorldLoader, ShippedWorldsLoad) {
  const World duct = loadWorld("paper_duct");
  EXPECT_EQ(duct.name, "paper_duct");
  EXPECT_GE(duct.inspection_points.size(), 1u);
  const int i = duct.indexOf("duct");
  ASSERT_GE(i, 0);
  EXPECT_NEAR(duct.primitives[static_cast<std::size_t>(i)].wall_thickness_m, 0.003, 1e-12);
  EXPECT_TRUE(duct.primitives[static_cast<std::size_t>(i)].material.ferromagnetic);
  const World plant = loadWorld(std::string(AERONDT_SIM_TEST_WORLDS) + "/plant.xml");
  EXPECT_GE(plant.inspection_points.size(), 20u);
  bool stainless = false;
  for (const auto& p : plant.primitives) stainless = stainless || (!p.material.ferromagnetic && p.hollow);
  EXPECT_TRUE(stainless);
  // Every hint lies on its surface with the surface's normal.
  for (const World* w : {&duct, &plant}) {
    for (const auto& ip : w->inspection_points) {
      Eigen::Vector3d n;
      const auto& pr = w->primitives[static_cast<std::size_t>(w->indexOf(ip.primitive))];
      EXPECT_NEAR(pr.signedDistance(ip.position, &n), 0.0, 1e-5) << ip.id;
      EXPECT_GT(n.dot(ip.normal), 0.9999) << ip.id;
    }
  }
}

TEST(WorldLoader, UnknownBareNameListsSearchPath) {
  try {
    (void)loadWorld("no_such_world");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("looked for"), std::string::npos);
  }
}

struct BadCase {
  const char* body;      ///< inserted after line 2 (the <materials> block)
  int line;
  const char* expect;    ///< substring of the message
};

TEST(WorldLoader, BadFilesGiveLineNumberedErrors) {
  const std::string head =
      "<world name=\"t\">\n"
      "<materials><material name=\"steel\" wall_thickness_mm=\"3\" speed_of_sound_mps=\"5920\" ferromagnetic=\"true\"/></materials>\n";
  const BadCase cases[] = {
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"/>\n<sphere name=\"s\"/>\n", 4, "unknown element"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\" colour=\"red\"/>\n", 3, "unknown attribute 'colour'"},
      {"<plane name=\"a\" point=\"0 0\" normal=\"0 0 1\" material=\"steel\"/>\n", 3, "three numbers"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 0\" material=\"steel\"/>\n", 3, "non-zero direction"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"wood\"/>\n", 3, "expected a declared material (steel)"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\"/>\n", 3, "missing required attribute 'material'"},
      {"<box name=\"b\" center=\"0 0 0\" size=\"1 -1 1\" material=\"steel\"/>\n", 3, "three positive lengths"},
      {"<cylinder name=\"c\" center=\"0 0 0\" axis=\"0 0 1\" radius=\"abc\" length=\"1\" material=\"steel\"/>\n", 3, "'radius' = 'abc'"},
      {"<cylinder name=\"c\" center=\"0 0 0\" axis=\"0 0 1\" radius=\"0.1\" length=\"1\" material=\"steel\" hollow=\"maybe\"/>\n", 3, "true or false"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"/>\n<plane name=\"a\" point=\"0 0 1\" normal=\"0 0 -1\" material=\"steel\"/>\n", 4, "duplicate primitive name 'a' (first at line 3)"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"/>\n<marker dictionary=\"DICT_4X4_50\" id=\"77\" size_m=\"0.1\" position=\"0 0 0\" normal=\"0 0 1\"/>\n", 4, "expected 0..49"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"/>\n<marker dictionary=\"DICT_9X9\" id=\"1\" size_m=\"0.1\" position=\"0 0 0\" normal=\"0 0 1\"/>\n", 4, "predefined dictionary"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"/>\n<vehicle>\n<param name=\"mass\" value=\"2\"/>\n</vehicle>\n", 5, "unknown vehicle parameter 'mass'"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"/>\n<disturbance>\n<gusts speed_std_mps=\"-1\"/>\n</disturbance>\n", 5, "'speed_std_mps' = '-1'"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"/>\n<scan_pose name=\"s\" position=\"0 0 1\" v_fov_deg=\"30 10\"/>\n", 4, "min < max"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"\n", 3, "malformed XML"},
      {"<plane name=\"a\" point=\"0 0 0\" normal=\"0 0 1\" material=\"steel\"/>\n<vehicle file=\"nope.xml\"/>\n", 4, "no such vehicle file"},
  };
  for (const auto& c : cases) {
    const std::string xml = head + c.body + "</world>\n";
    try {
      (void)loadWorldFromString(xml, "bad.xml");
      ADD_FAILURE() << "accepted:\n" << xml;
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), "bad.xml");
      if (std::string(c.expect) != "malformed XML") {
        EXPECT_EQ(e.line(), c.line) << msg;
      }
      EXPECT_GT(e.line(), 0) << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    }
  }
}

TEST(WorldLoader, InlineMaterialAndVehicleOverride) {
  const World w = loadWorldFromString(
      "<world name=\"t\">\n"
      "<vehicle><param name=\"mass_kg\" value=\"2.5\"/></vehicle>\n"
      "<box name=\"b\" center=\"0 0 1\" size=\"1 1 1\"><material wall_thickness_mm=\"7\" "
      "speed_of_sound_mps=\"5000\" ferromagnetic=\"false\"/></box>\n"
      "</world>\n",
      "inline.xml");
  EXPECT_DOUBLE_EQ(w.vehicle.mass_kg, 2.5);
  EXPECT_NEAR(w.primitives[0].wall_thickness_m, 0.007, 1e-12);
  EXPECT_FALSE(w.primitives[0].material.ferromagnetic);
}

TEST(WorldLoader, GeometryQueries) {
  const World w = loadWorld("paper_duct");
  // Ray from the start along +x hits the duct face at x = 2.0.
  const Hit h = w.raycast(Eigen::Vector3d(0.5, 0, 1.4), Eigen::Vector3d::UnitX());
  ASSERT_GE(h.primitive, 0);
  EXPECT_EQ(w.primitives[static_cast<std::size_t>(h.primitive)].name, "duct");
  EXPECT_NEAR(h.point.x(), 2.0, 1e-9);
  EXPECT_NEAR(h.normal.x(), -1.0, 1e-9);
  // Rod between start and duct, hit from the side.
  const Hit r = w.raycast(Eigen::Vector3d(1.75, 0, 1.0), Eigen::Vector3d::UnitY());
  EXPECT_EQ(w.primitives[static_cast<std::size_t>(r.primitive)].name, "rod_left");
  EXPECT_NEAR(r.point.y(), 0.45 - 0.02, 1e-9);
}

}  // namespace
}  // namespace aerondt::sim
