// <Targets><Extract>: parsing (every attribute, and errors naming file, line,
// attribute and value), and the selection of extracted candidates by region,
// structure, count, spacing, with material hints (mission/extract.hpp).
#include "aerondt/mission/extract.hpp"
#include "aerondt/mission/parser.hpp"
#include "fakes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace aerondt::mission {
namespace {

class ExtractParse : public ::testing::Test {
 protected:
  ExtractParse() {
    testing::addFakes(reg, world);
    dir = testing::freshDir("extract");
    testing::writeFile(dir, "m.pcd", "x");
    testing::writeFile(dir, "cml.csv", "id,x,y,z\nA,1,2,3\n");
  }
  /// `targets` is the inside of <Targets>; it starts on line 5 of the file.
  MissionLoadResult parse(const std::string& targets) {
    const std::string xml = "<Mission name=\"t\">\n"
                            "  <Platform component=\"fake_platform\"/>\n"
                            "  <Controller component=\"fake_controller\"/>\n"
                            "  <Map component=\"fake_map\" file=\"m.pcd\"/>\n"
                            "  <Targets>" + targets + "</Targets>\n"
                            "  <ForEachTarget><TestStep/></ForEachTarget>\n"
                            "</Mission>\n";
    return parseMission(xml, dir + "/m.xml", reg);
  }
  static std::string all(const MissionLoadResult& r) {
    std::string s;
    for (const auto& d : r.diagnostics) s += d.text() + "\n";
    return s;
  }
  bool has(const MissionLoadResult& r, const std::string& needle) const {
    return all(r).find(needle) != std::string::npos;
  }
  testing::World world;
  plugin::Registry reg;
  std::string dir;
};

TEST_F(ExtractParse, EveryAttributeIsRead) {
  const auto r = parse(R"(<Extract component="fake_extractor" count="3" seed="7" id_prefix="s_" feasible_only="false">
    <Exclude min="0 0 5" max="9 9 7"/>
    <Region name="pipe" min="3 -5 1" max="4 5 2" surface="cylinder" min_radius_m="0.1" max_radius_m="0.2"
            facing="-1 0 0" max_facing_deg="15" seat_facing="true" count="4" spacing_m="0.3" material="carbon_steel" thickness_mm="6"/>
    <Region name="ss" magnetic="false"/>
  </Extract>)");
  ASSERT_TRUE(r.ok()) << all(r);
  const TargetsDecl& t = r.mission->targets;
  ASSERT_TRUE(t.extractor);
  EXPECT_EQ(t.extractor->component, "fake_extractor");
  EXPECT_EQ(t.extractor->element, "Extract");
  EXPECT_EQ(t.extractor->params.integer("count"), 3);  // the component's own parameter
  ASSERT_TRUE(t.extract);
  EXPECT_EQ(t.extract->seed, 7u);
  EXPECT_EQ(t.extract->id_prefix, "s_");
  EXPECT_FALSE(t.extract->feasible_only);
  ASSERT_EQ(t.extract->regions.size(), 3u);
  EXPECT_TRUE(t.extract->regions[0].exclude);
  const ExtractRegion& p = t.extract->regions[1];
  EXPECT_EQ(p.name, "pipe");
  EXPECT_EQ(p.min, Eigen::Vector3d(3, -5, 1));
  EXPECT_EQ(p.surface, "cylinder");
  EXPECT_DOUBLE_EQ(p.max_radius_m, 0.2);
  EXPECT_DOUBLE_EQ(p.max_facing_deg, 15.0);
  EXPECT_TRUE(p.seat_facing);
  EXPECT_EQ(p.count, 4);
  EXPECT_DOUBLE_EQ(p.spacing_m, 0.3);
  EXPECT_EQ(p.material, "carbon_steel");
  EXPECT_DOUBLE_EQ(p.thickness_mm, 6.0);
  EXPECT_TRUE(p.magnetic);
  EXPECT_FALSE(t.extract->regions[2].magnetic);
  EXPECT_EQ(t.extract->regions[2].surface, "any");
}

TEST_F(ExtractParse, DefaultsWithoutRegions) {
  // component defaults to surface_targets, which the fakes do not have.
  const auto r0 = parse(R"(<Extract/>)");
  EXPECT_TRUE(has(r0, "m.xml:5: <Extract> component 'surface_targets' is not loaded")) << all(r0);
  const auto r = parse(R"(<Extract component="fake_extractor"/>)");
  ASSERT_TRUE(r.ok()) << all(r);
  EXPECT_EQ(r.mission->targets.extract->seed, 1u);  // fixed: the same scan, the same targets
  EXPECT_TRUE(r.mission->targets.extract->feasible_only);
  EXPECT_TRUE(r.mission->targets.extract->regions.empty());
}

TEST_F(ExtractParse, BadInputNamesFileLineAttributeAndValue) {
  struct Case {
    std::string xml, expect;
  };
  const std::vector<Case> cases = {
      {"<Extract component=\"fake_extractor\">\n<Region name=\"a\" count=\"many\"/></Extract>",
       "m.xml:6: <Region> attribute 'count' = 'many'"},
            {"<Extract component=\"fake_extractor\">\n<Region name=\"a\" min=\"1 2\"/></Extract>",
       "m.xml:6: <Region> attribute 'min' = '1 2'"},
      {"<Extract component=\"fake_extractor\">\n<Region name=\"a\" min=\"0 0 2\" max=\"1 1 1\"/></Extract>",
       "m.xml:6: <Region name=\"a\"> min=\"0 0 2\" must be smaller than max=\"1 1 1\" on every axis"},
      {"<Extract component=\"fake_extractor\">\n<Region name=\"a\"/>\n<Region name=\"a\"/></Extract>",
       "m.xml:7: <Region name=\"a\"> attribute name=\"a\" is used by another <Region>"},
      {"<Extract component=\"fake_extractor\"><Region name=\"a b\"/></Extract>",
       "m.xml:5: <Region name=\"a b\"> attribute name=\"a b\" is not a valid region name"},
      {"<Extract component=\"fake_extractor\"><Region/></Extract>",
       "m.xml:5: <Region> needs attribute 'name'"},
      {"<Extract component=\"fake_extractor\"><Region name=\"a\" min_radius_m=\"0.2\"/></Extract>",
       "min_radius_m/max_radius_m select cylinders only (expected surface=\"cylinder\", got surface=\"any\")"},
      {"<Extract component=\"fake_extractor\"><Region name=\"a\" surface=\"cylinder\" min_radius_m=\"0.3\" max_radius_m=\"0.2\"/></Extract>",
       "min_radius_m=\"0.3\" is larger than max_radius_m=\"0.2\""},
      {"<Extract component=\"fake_extractor\"><Region name=\"a\" surface=\"pipe\"/></Extract>",
       "<Region> attribute 'surface' = 'pipe' is not one of any|plane|cylinder"},
      {"<Extract component=\"fake_extractor\"><Region name=\"a\" max_facing_deg=\"10\"/></Extract>",
       "max_facing_deg=\"10\" needs a facing direction"},
      {"<Extract component=\"fake_extractor\"><Region name=\"a\" seat_facing=\"true\"/></Extract>",
       "seat_facing=\"true\" needs surface=\"cylinder\" and a facing direction"},
      {"<Extract component=\"fake_extractor\"><Region name=\"a\" thickness_mm=\"-1\"/></Extract>",
       "<Region> attribute 'thickness_mm' = '-1'"},
      {"<Extract component=\"fake_extractor\"><Area name=\"a\"/></Extract>",
       "<Area> is not allowed in <Extract> (expected one of: Region, Exclude, param)"},
      {"<Extract component=\"fake_extractor\" seed=\"-1\"/>", "m.xml:5: <Extract> attribute 'seed' = '-1'"},
      {"<Extract component=\"fake_extractor\" spacing=\"1\"/>",
       "<Extract component=\"fake_extractor\"> attribute 'spacing' is unknown"},
      {"<Extract component=\"fake_extractor\" count=\"0\"/>", "<Extract component=\"fake_extractor\"> attribute"},
      {"<Extract component=\"fake_extractor\" cml_file=\"cml.csv\"/>",
       "cml_file=\"cml.csv\": the component takes no CML list"},
      {"<Extract component=\"no_such\"/>", "<Extract> component 'no_such' is not loaded"},
      {"<Extract component=\"fake_extractor\"/>\n<Extractor component=\"fake_extractor\"/>",
       "m.xml:6: <Extractor> is declared twice (an extractor is already declared at line 5"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.xml);
    const auto r = parse(c.xml);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(has(r, c.expect)) << all(r);
  }
}

TEST_F(ExtractParse, NeedsAMap) {
  const std::string xml = "<Mission name=\"t\"><Platform component=\"fake_platform\"/>"
                          "<Controller component=\"fake_controller\"/>"
                          "<Targets><Extract component=\"fake_extractor\"/></Targets>"
                          "<ForEachTarget><TestStep/></ForEachTarget></Mission>";
  const auto r = parseMission(xml, dir + "/m.xml", reg);
  EXPECT_TRUE(has(r, "<Extract> needs a <Map>")) << all(r);
}

Target cyl(const std::string& id, Eigen::Vector3d p, Eigen::Vector3d n, double r) {
  Target t;
  t.id = id;
  t.position = p;
  t.normal = n.normalized();
  t.surface = SurfaceType::Cylinder;
  t.radius_m = r;
  t.axis = {0, 1, 0};
  t.source = "extractor";
  return t;
}

/// A pipe of radius r along y at x = 4, z = z0: 21 points on its -x side
/// (y = -5..5), and one 20 deg below, one on its back.
std::vector<Target> pipe(const std::string& tag, double z0, double r) {
  std::vector<Target> ts;
  for (int i = 0; i <= 20; ++i)
    ts.push_back(cyl(tag + std::to_string(i), {4 - r, -5 + 0.5 * i, z0}, {-1, 0, 0}, r));
  const double a = 20 * M_PI / 180;
  ts.push_back(cyl(tag + "low", {4 - r * std::cos(a), 0.25, z0 - r * std::sin(a)},
                   {-std::cos(a), 0, -std::sin(a)}, r));
  ts.push_back(cyl(tag + "back", {4 + r, 0.25, z0}, {1, 0, 0}, r));
  return ts;
}

ExtractRegion region(const std::string& name, Eigen::Vector3d lo, Eigen::Vector3d hi) {
  ExtractRegion r;
  r.name = name;
  r.min = lo;
  r.max = hi;
  return r;
}

TEST(ExtractSelect, RegionsSelectByBoxStructureAndFacingWithHints) {
  std::vector<Target> c = pipe("a", 1.2, 0.1);
  for (auto& t : pipe("b", 2.2, 0.2)) c.push_back(t);
  Target wall;
  wall.id = "w";
  wall.position = {2, 0, 1.5};
  wall.normal = {1, 0, 0};
  wall.surface = SurfaceType::Plane;
  c.push_back(wall);
  ExtractSelection sel;
  ExtractRegion small = region("p200", {3, -6, 0.5}, {5, 6, 3});
  small.surface = "cylinder";
  small.max_radius_m = 0.15;
  small.facing = {-1, 0, 0};
  small.max_facing_deg = 12;
  small.count = 3;
  small.material = "carbon_steel";
  small.thickness_mm = 4;
  ExtractRegion big = region("p400", {3, -6, 0.5}, {5, 6, 3});  // the same box: the rest
  big.surface = "cylinder";
  big.min_radius_m = 0.15;
  big.spacing_m = 2.0;
  big.magnetic = false;
  sel.regions = {small, big};
  const ExtractOutcome out = selectExtracted(sel, c);
  EXPECT_EQ(out.candidates, static_cast<int>(c.size()));
  ASSERT_EQ(out.regions.size(), 2u);
  EXPECT_EQ(out.regions[0].matched, 21);  // not the low one, not the back, not the wall
  EXPECT_EQ(out.regions[0].kept, 3);
  EXPECT_EQ(out.regions[1].matched, 23);  // every facing
  ASSERT_EQ(out.targets.size(), 3u + static_cast<std::size_t>(out.regions[1].kept));
  // Farthest-point selection from the middle: the middle and both ends, named along y.
  EXPECT_EQ(out.targets[0].id, "p200_01");
  EXPECT_DOUBLE_EQ(out.targets[0].position.y(), -5.0);
  EXPECT_DOUBLE_EQ(out.targets[1].position.y(), 0.0);
  EXPECT_DOUBLE_EQ(out.targets[2].position.y(), 5.0);
  EXPECT_EQ(out.targets[2].id, "p200_03");
  EXPECT_EQ(out.targets[0].metadata.at("material"), "carbon_steel");
  EXPECT_EQ(out.targets[0].metadata.at("nominal_thickness_mm"), "4");
  EXPECT_EQ(out.targets[0].metadata.at("region"), "p200");
  EXPECT_EQ(out.targets[0].metadata.at("extracted_id"), "a0");
  EXPECT_EQ(out.targets[0].source, "extractor");
  EXPECT_EQ(out.targets[0].metadata.count("ferromagnetic"), 0u);
  // Spacing: no two of the big pipe's closer than 2 m.
  for (std::size_t i = 3; i < out.targets.size(); ++i) {
    EXPECT_EQ(out.targets[i].id.rfind("p400_", 0), 0u);
    EXPECT_EQ(out.targets[i].metadata.at("ferromagnetic"), "false");
    for (std::size_t j = 3; j < i; ++j)
      EXPECT_GE((out.targets[i].position - out.targets[j].position).norm(), 2.0);
  }
  EXPECT_GE(out.regions[1].kept, 6);
  EXPECT_NE(out.summary().find("p200: 3 of 21"), std::string::npos) << out.summary();
}

TEST(ExtractSelect, SeatFacingMovesPipeTargetsToTheSideFacingTheVehicle) {
  ExtractSelection sel;
  ExtractRegion r = region("p", {3, -6, 0}, {5, 6, 3});
  r.surface = "cylinder";
  r.facing = {-1, 0, 0};
  r.max_facing_deg = 45;
  r.seat_facing = true;
  sel.regions = {r};
  const ExtractOutcome out = selectExtracted(sel, pipe("a", 1.2, 0.1));
  ASSERT_EQ(out.targets.size(), 22u);  // not the back one
  for (const auto& t : out.targets) {
    EXPECT_NEAR(t.position.x(), 3.9, 1e-9) << t.id;
    EXPECT_NEAR(t.position.z(), 1.2, 1e-9) << t.id;  // at the axis' height
    EXPECT_NEAR(t.normal.x(), -1.0, 1e-9) << t.id;
  }
  bool moved = false;
  for (const auto& t : out.targets) moved = moved || std::stod(t.metadata.at("seat_moved_m")) > 0.03;
  EXPECT_TRUE(moved);  // the one 20 deg below
}

TEST(ExtractSelect, CmlLocationsKeepTheirIds) {
  ExtractSelection sel;
  ExtractRegion r = region("rack", {3, -6, 0}, {5, 6, 3});
  r.material = "carbon_steel";
  sel.regions = {r};
  std::vector<Target> c = {cyl("CML-7", {3.9, 0, 1.2}, {-1, 0, 0}, 0.1),
                           cyl("S001", {3.9, 2, 1.2}, {-1, 0, 0}, 0.1)};
  c[0].source = "cml";
  const ExtractOutcome out = selectExtracted(sel, c);
  ASSERT_EQ(out.targets.size(), 2u);
  EXPECT_EQ(out.targets[0].id, "CML-7");
  EXPECT_EQ(out.targets[0].metadata.at("material"), "carbon_steel");
  EXPECT_EQ(out.targets[1].id, "rack_01");  // a surface target: named after its region
}

TEST(ExtractSelect, ExcludeAndNoRegionKeepsTheRestWithThePrefix) {
  ExtractSelection sel;
  sel.id_prefix = "x_";
  ExtractRegion ex = region("", {3, -6, 2}, {5, 6, 3});
  ex.exclude = true;
  sel.regions = {ex};
  std::vector<Target> c = pipe("a", 1.2, 0.1);
  for (auto& t : pipe("b", 2.2, 0.2)) c.push_back(t);
  const ExtractOutcome out = selectExtracted(sel, c);
  EXPECT_EQ(out.excluded, 23);
  ASSERT_EQ(out.targets.size(), 23u);
  EXPECT_EQ(out.targets[0].id, "x_a0");
}

TEST(ExtractSelect, FeasibleOnlyDropsRefusedCandidatesBeforeTheCount) {
  ExtractSelection sel;
  ExtractRegion r = region("p", {3, -6, 0}, {5, 6, 3});
  r.count = 4;
  sel.regions = {r};
  const auto refuse_ends = [](const Target& t) {
    return std::abs(t.position.y()) > 4.9 ? Status::invalidGoal("infeasible: cage ...") : Status::success();
  };
  const ExtractOutcome out = selectExtracted(sel, pipe("a", 1.2, 0.1), refuse_ends);
  ASSERT_EQ(out.targets.size(), 4u);
  for (const auto& t : out.targets) EXPECT_LT(std::abs(t.position.y()), 4.9) << t.id;
  EXPECT_EQ(out.regions[0].infeasible, 2);
  EXPECT_NE(out.summary().find("(2 refused before flight)"), std::string::npos) << out.summary();
  sel.feasible_only = false;  // geometry only: the ends are chosen, the runner refuses them
  const ExtractOutcome geo = selectExtracted(sel, pipe("a", 1.2, 0.1), refuse_ends);
  ASSERT_EQ(geo.targets.size(), 4u);
  EXPECT_DOUBLE_EQ(geo.targets.front().position.y(), -5.0);
}

TEST(ExtractSelect, NotFerromagneticIsRefusedBeforeFlight) {
  Mission m;
  Target t = cyl("ss_01", {3.9, 0, 6}, {-1, 0, 0}, 0.125);
  EXPECT_TRUE(checkInspectable(m, t).ok());
  t.metadata["ferromagnetic"] = "false";
  t.metadata["material"] = "stainless_316";
  const Status why = checkInspectable(m, t);
  EXPECT_FALSE(why.ok());
  EXPECT_NE(why.reason().find("not ferromagnetic (material 'stainless_316')"), std::string::npos)
      << why.reason();
}

}  // namespace
}  // namespace aerondt::mission
