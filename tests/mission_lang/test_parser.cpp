// Parser and validator: every element, and a clear error (no crash) for
// malformed XML, unknown elements/attributes, out-of-range values, missing
// plugins, includes escaping the folder and deeply nested input.
#include "aerondt/map/targets_file.hpp"
#include "aerondt/mission/builtin_steps.hpp"
#include "aerondt/mission/language.hpp"
#include "aerondt/mission/parser.hpp"
#include "fakes.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace aerondt::mission {
namespace {

using testing::World;

const char* kHeader = R"(<Mission name="t">
  <Platform component="fake_platform"/>
  <Controller component="fake_controller"/>
)";

std::string mission(const std::string& body) { return std::string(kHeader) + body + "\n</Mission>\n"; }

class ParserTest : public ::testing::Test {
 protected:
  ParserTest() { testing::addFakes(reg, world); }
  MissionLoadResult parse(const std::string& xml, const std::string& path = "missions/t.xml") {
    return parseMission(xml, path, reg);
  }
  static std::string all(const MissionLoadResult& r) {
    std::string s;
    for (const auto& d : r.diagnostics) s += d.text() + "\n";
    return s;
  }
  static bool has(const MissionLoadResult& r, const std::string& needle) {
    return all(r).find(needle) != std::string::npos;
  }
  World world;
  plugin::Registry reg;
};

TEST_F(ParserTest, FullMissionUsesEveryElement) {
  const std::string dir = testing::freshDir("full");
  testing::writeFile(dir, "map.pcd", "dummy");
  writeTargetsFile(dir + "/targets.xml",
                   {Target{"F1", {1, 2, 1}, {-1, 0, 0}}, Target{"F2", {1, 3, 1}, {-1, 0, 0}}}, "test");
  testing::writeFile(dir, "part.xml", R"(<MissionPart><TestStep duration_s="0.5"/></MissionPart>)");
  const std::string xml = R"(<Mission name="full" step_timeout_s="30" stop_hover_s="1">
  <Platform component="fake_platform" world="worlds/w.xml" mass_kg="2.5"/>
  <Controller component="fake_controller"><param name="gain" value="2"/></Controller>
  <NdtSensor component="fake_ndt" speed_mps="5900"/>
  <Map component="fake_map" file="map.pcd" resolution_m="0.1"/>
  <Planner component="fake_planner"/>
  <Targets max_inclination_deg="20">
    <Target id="A" position="1 0 1" normal="-2 0 0" surface="plane"/>
    <Target id="B" position="1 1 1" normal="-1 0 0" surface="cylinder" radius_m="0.1" axis="0 1 0"/>
    <TargetsFile file="targets.xml"/>
    <Extractor component="fake_extractor" count="3"/>
  </Targets>
  <Guards>
    <Geofence min="-5 -5 0" max="5 5 5"/>
    <MinClearance distance_m="0.2"/>
    <MaxForce force_n="6" action="back_off"/>
    <Battery min_fraction="0.25"/>
    <TimeBudget max_s="900"/>
  </Guards>
  <Procedure name="inspect">
    <Fallback>
      <Retry attempts="2"><FailTimes failures="1"/></Retry>
      <TestStep outcome="fail"/>
    </Fallback>
    <Timeout seconds="10"><TestMeasure/></Timeout>
  </Procedure>
  <Sequence><TestStep/><Include file="part.xml"/></Sequence>
  <ForEachTarget order="nearest" on_failure="retry" attempts="3">
    <Call procedure="inspect"/>
  </ForEachTarget>
  <ReturnHome/>
</Mission>)";
  const auto r = parse(xml, dir + "/full.xml");
  ASSERT_TRUE(r.ok()) << all(r);
  const Mission& m = *r.mission;
  EXPECT_EQ(m.name, "full");
  EXPECT_DOUBLE_EQ(m.step_timeout_s, 30.0);
  ASSERT_TRUE(m.platform && m.controller && m.ndt_sensor && m.map && m.planner);
  EXPECT_EQ(m.platform->params.text("world"), dir + "/worlds/w.xml");  // resolved
  EXPECT_DOUBLE_EQ(m.platform->params.real("mass_kg"), 2.5);
  EXPECT_DOUBLE_EQ(m.controller->params.real("gain"), 2.0);
  EXPECT_EQ(m.map->file, dir + "/map.pcd");
  ASSERT_EQ(m.targets.listed.size(), 4u);
  EXPECT_NEAR(m.targets.listed[0].normal.x(), -1.0, 1e-12);  // normalised
  EXPECT_EQ(m.targets.listed[1].surface, SurfaceType::Cylinder);
  EXPECT_EQ(m.targets.listed[2].id, "F1");
  ASSERT_TRUE(m.targets.extractor.has_value());
  EXPECT_EQ(m.targets.extractor->params.integer("count"), 3);
  ASSERT_EQ(m.guards.size(), 5u);
  EXPECT_EQ(m.guards[2].action, BreachAction::BackOff);
  EXPECT_EQ(m.guards[3].action, BreachAction::ReturnHome);  // the Battery default
  EXPECT_EQ(m.guards[1].exempt_steps.size(), 6u);
  ASSERT_EQ(m.procedures.count("inspect"), 1u);
  const Node& proc = m.procedures.at("inspect");
  ASSERT_EQ(proc.children.size(), 2u);
  EXPECT_EQ(proc.children[0].type, Node::Type::Fallback);
  EXPECT_EQ(proc.children[0].children[0].attempts, 2);
  EXPECT_DOUBLE_EQ(proc.children[1].seconds, 10.0);
  ASSERT_EQ(m.root.children.size(), 3u);
  EXPECT_EQ(m.root.children[0].children.size(), 2u);  // include spliced in
  EXPECT_DOUBLE_EQ(m.root.children[0].children[1].params.real("duration_s"), 0.5);
  const Node& fe = m.root.children[1];
  EXPECT_EQ(fe.order, TargetOrder::Nearest);
  EXPECT_EQ(fe.on_failure, FailurePolicy::Retry);
  EXPECT_EQ(fe.attempts, 3);
}

TEST_F(ParserTest, MalformedXmlNamesTheLine) {
  const auto r = parse("<Mission>\n  <Platform component=\"fake_platform\"\n</Mission>");
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errorCount(), 1);
  EXPECT_TRUE(has(r, "missions/t.xml:")) << all(r);
  EXPECT_TRUE(has(r, "malformed XML")) << all(r);
}

TEST_F(ParserTest, EmptyAndWrongRoot) {
  EXPECT_FALSE(parse("").ok());
  const auto r = parse("<Mision/>");
  EXPECT_TRUE(has(r, "root element is <Mision> (expected <Mission>)")) << all(r);
}

TEST_F(ParserTest, UnknownAttributeIsAnErrorWithSuggestion) {
  const auto r = parse(mission(R"(  <TestStep duraton_s="2"/>)"));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has(r, "missions/t.xml:4: <TestStep> attribute 'duraton_s' is unknown (did you mean "
                     "'duration_s'? expected one of: duration_s, outcome, timeout_s)"))
      << all(r);
}

TEST_F(ParserTest, UnknownElementIsAnError) {
  const auto r = parse(mission("  <TestStpe/>"));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has(r, ":4: <TestStpe> is not a known element (did you mean <TestStep>?")) << all(r);
}

TEST_F(ParserTest, OutOfRangeAndBadValues) {
  const auto r = parse(mission(R"(  <TestStep duration_s="-1"/>
  <Retry attempts="0"><TestStep/></Retry>
  <ForEachTarget order="random"><TestStep/></ForEachTarget>
  <TestMove velocity="1 2"/>)"));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has(r, ":4: <TestStep> attribute 'duration_s' = '-1' is out of range")) << all(r);
  EXPECT_TRUE(has(r, ":5: <Retry> attribute 'attempts' = '0' is out of range")) << all(r);
  EXPECT_TRUE(has(r, ":6: <ForEachTarget> attribute 'order' = 'random' is not one of as_listed|nearest|optimized")) << all(r);
  EXPECT_TRUE(has(r, ":7: <TestMove> attribute 'velocity' = '1 2' is not three numbers")) << all(r);
  EXPECT_GE(r.errorCount(), 4);  // several errors at once
}

TEST_F(ParserTest, MissingPluginIsAnError) {
  const auto r = parse(R"(<Mission>
  <Platform component="simm"/>
  <Controller component="fake_controller"/>
  <TestStep/>
</Mission>)");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has(r, ":2: <Platform> component 'simm' is not loaded (available Platforms: fake_platform;")) << all(r);
}

TEST_F(ParserTest, MissingPlatformAndControllerAreErrors) {
  const auto r = parse("<Mission><TestStep/></Mission>");
  EXPECT_TRUE(has(r, "declares no <Platform>")) << all(r);
  EXPECT_TRUE(has(r, "declares no <Controller>")) << all(r);
}

TEST_F(ParserTest, ComponentParametersAreValidated) {
  const auto r = parse(R"(<Mission>
  <Platform component="fake_platform" mass="3"/>
  <Controller component="fake_controller"><param name="gain" value="20"/><param name="gian" value="1"/></Controller>
  <TestStep/>
</Mission>)");
  EXPECT_TRUE(has(r, ":2: <Platform component=\"fake_platform\"> attribute 'mass' is unknown (did you mean 'mass_kg'?")) << all(r);
  EXPECT_TRUE(has(r, ":3: <Controller component=\"fake_controller\"> parameter 'gain' = '20' is out of range")) << all(r);
  EXPECT_TRUE(has(r, "parameter 'gian' is unknown")) << all(r);
}

TEST_F(ParserTest, RequiredAttributeMissing) {
  const auto r = parse(mission(R"(  <Timeout><TestStep/></Timeout>
  <Call/>
  <Targets><Target id="x" normal="1 0 0"/></Targets>)"));
  EXPECT_TRUE(has(r, "<Timeout> needs attribute 'seconds'")) << all(r);
  EXPECT_TRUE(has(r, "<Call> needs attribute 'procedure'")) << all(r);
  EXPECT_TRUE(has(r, "<Target> needs attribute 'position'")) << all(r);
}

TEST_F(ParserTest, IncludeInsideTheFolderWorks) {
  const std::string dir = testing::freshDir("inc");
  testing::writeFile(dir + "/parts", "steps.xml",
                     R"(<MissionPart><Include file="more.xml"/><TestStep/></MissionPart>)");
  testing::writeFile(dir + "/parts", "more.xml", R"(<MissionPart><TestMeasure/></MissionPart>)");
  const auto r = parse(mission(R"(  <Include file="parts/steps.xml"/>)"), dir + "/m.xml");
  ASSERT_TRUE(r.ok()) << all(r);
  ASSERT_EQ(r.mission->root.children.size(), 2u);
  EXPECT_EQ(r.mission->root.children[0].element, "TestMeasure");
}

TEST_F(ParserTest, IncludeMayNotEscapeTheFolder) {
  const std::string base = testing::freshDir("esc");
  const std::string dir = base + "/missions";
  testing::writeFile(base, "outside.xml", R"(<MissionPart><TestStep/></MissionPart>)");
  testing::writeFile(dir, "inside.xml", R"(<MissionPart><TestStep/></MissionPart>)");
  std::filesystem::create_directories(dir + "/sub");
  std::filesystem::create_symlink(base + "/outside.xml", dir + "/sub/link.xml");
  for (const std::string& f : std::vector<std::string>{"../outside.xml", "sub/../../outside.xml", "sub/link.xml",
                              base + "/outside.xml"}) {
    const auto r = parse(mission("  <Include file=\"" + f + "\"/>\n  <TestStep/>"), dir + "/m.xml");
    EXPECT_FALSE(r.ok()) << f;
    EXPECT_TRUE(has(r, "m.xml:4: <Include> file '" + f + "' is outside the mission's folder")) << all(r);
  }
  // '..' that stays inside is fine.
  const auto ok = parse(mission("  <Include file=\"sub/../inside.xml\"/>"), dir + "/m.xml");
  EXPECT_TRUE(ok.ok()) << all(ok);
}

TEST_F(ParserTest, IncludeCycleAndMissingFile) {
  const std::string dir = testing::freshDir("cyc");
  testing::writeFile(dir, "a.xml", R"(<MissionPart><Include file="b.xml"/></MissionPart>)");
  testing::writeFile(dir, "b.xml", R"(<MissionPart><Include file="a.xml"/></MissionPart>)");
  testing::writeFile(dir, "bad.xml", R"(<Mission/>)");
  auto r = parse(mission(R"(  <Include file="a.xml"/><TestStep/>)"), dir + "/m.xml");
  EXPECT_TRUE(has(r, "includes itself (cycle)")) << all(r);
  r = parse(mission(R"(  <Include file="nope.xml"/><TestStep/>)"), dir + "/m.xml");
  EXPECT_TRUE(has(r, "<Include> cannot open")) << all(r);
  r = parse(mission(R"(  <Include file="bad.xml"/><TestStep/>)"), dir + "/m.xml");
  EXPECT_TRUE(has(r, "bad.xml:1: included file's root is <Mission> (expected <MissionPart>)")) << all(r);
}

TEST_F(ParserTest, DeeplyNestedInputIsRejectedWithoutCrash) {
  for (int depth : {40, 150, 100000}) {
    std::string open, close;
    for (int i = 0; i < depth; ++i) {
      open += "<Sequence>";
      close += "</Sequence>";
    }
    const auto r = parse(mission(open + "<TestStep/>" + close));
    EXPECT_FALSE(r.ok()) << depth;
    EXPECT_TRUE(has(r, "nested deeper than")) << depth << ": " << all(r).substr(0, 300);
  }
}

TEST_F(ParserTest, ProceduresCallsAndNesting) {
  auto r = parse(mission(R"(  <Procedure name="p"><Call procedure="q"/></Procedure>
  <Procedure name="q"><Call procedure="p"/></Procedure>
  <Call procedure="p"/>
  <Call procedure="zz"/>)"));
  EXPECT_TRUE(has(r, "calls itself (recursion is not allowed)")) << all(r);
  EXPECT_TRUE(has(r, "<Call> procedure 'zz' is not defined (defined: p, q)")) << all(r);
  r = parse(mission(R"(  <Targets><Target id="a" position="0 0 1" normal="-1 0 0"/></Targets>
  <ForEachTarget><ForEachTarget><TestStep/></ForEachTarget></ForEachTarget>)"));
  EXPECT_TRUE(has(r, "<ForEachTarget> inside another <ForEachTarget> is not allowed")) << all(r);
  r = parse(mission(R"(  <Procedure name="p"><TestStep/></Procedure>
  <Procedure name="p"><TestStep/></Procedure><Call procedure="p"/>)"));
  EXPECT_TRUE(has(r, "<Procedure> 'p' is defined twice")) << all(r);
  r = parse(mission("  <Sequence/>"));
  EXPECT_TRUE(has(r, "<Sequence> is empty")) << all(r);
}

TEST_F(ParserTest, MisplacedElements) {
  const auto r = parse(mission(R"(  <Sequence><Platform component="fake_platform"/></Sequence>
  <Targets><Goal/></Targets>
  <Guards><Geofence min="1 1 1" max="0 2 2"/><Fence/></Guards>
  <TestStep><Sequence/></TestStep>)"));
  EXPECT_TRUE(has(r, ":4: <Platform> is not allowed here")) << all(r);
  EXPECT_TRUE(has(r, ":5: <Goal> is not allowed in <Targets>")) << all(r);
  EXPECT_TRUE(has(r, "<Geofence> min must be smaller than max")) << all(r);
  EXPECT_TRUE(has(r, "<Fence> is not allowed in <Guards>")) << all(r);
  EXPECT_TRUE(has(r, "<TestStep> may not contain <Sequence>")) << all(r);
}

TEST_F(ParserTest, UninspectableTargetsAreWarningsBeforeFlight) {
  const auto r = parse(mission(R"(  <Targets max_inclination_deg="30">
    <Target id="ok" position="1 0 1" normal="-1 0 0"/>
    <Target id="far" position="9 0 1" normal="-1 0 0"/>
    <Target id="floor" position="1 0 0" normal="0 0 1"/>
  </Targets>
  <Guards><Geofence min="-2 -2 0" max="5 5 5"/></Guards>
  <ForEachTarget><TestStep/></ForEachTarget>)"));
  ASSERT_TRUE(r.ok()) << all(r);
  EXPECT_TRUE(has(r, ":6: warning: target 'far' cannot be inspected: outside the geofence")) << all(r);
  EXPECT_TRUE(has(r, ":7: warning: target 'floor' cannot be inspected: normal inclination 90.0 deg")) << all(r);
  EXPECT_FALSE(has(r, "'ok' cannot"));
}

TEST_F(ParserTest, TargetErrors) {
  const std::string dir = testing::freshDir("tgt");
  testing::writeFile(dir, "bad_targets.xml", "<targets>\n<target id=\"x\" position=\"a b c\"/></targets>");
  const auto r = parse(mission(R"(  <Targets>
    <Target id="a" position="0 0 1" normal="0 0 0"/>
    <Target id="b" position="0 0 1" normal="1 0 0"/>
    <Target id="b" position="0 0 2" normal="1 0 0"/>
    <TargetsFile file="bad_targets.xml"/>
    <TargetsFile file="missing.xml"/>
  </Targets>
  <ForEachTarget><TestStep/></ForEachTarget>)"), dir + "/m.xml");
  EXPECT_TRUE(has(r, "normal is zero")) << all(r);
  EXPECT_TRUE(has(r, "target id 'b' is used twice")) << all(r);
  EXPECT_TRUE(has(r, ":9: <TargetsFile> cannot be read: ")) << all(r);
  EXPECT_TRUE(has(r, "bad_targets.xml:2")) << all(r);
  EXPECT_TRUE(has(r, "missing.xml")) << all(r);
}

TEST_F(ParserTest, PathsResolveAgainstTheMissionFolder) {
  const auto r = parse(mission(R"(  <TestStep/>)").replace(
                           std::string(kHeader).find("fake_platform") + 14, 0,
                           R"( world="paper_duct" vehicle_file="../vehicles/v.xml")"),
                       "missions/sub/m.xml");
  ASSERT_TRUE(r.ok()) << all(r);
  EXPECT_EQ(r.mission->platform->params.text("world"), "paper_duct");  // bare name kept
  EXPECT_EQ(r.mission->platform->params.text("vehicle_file"), "missions/vehicles/v.xml");
}

TEST_F(ParserTest, GuardsNeedTheirComponents) {
  const auto r = parse(mission(R"(  <Guards><MinClearance/></Guards>
  <Targets><Extractor component="fake_extractor"/></Targets>
  <ForEachTarget><TestStep/></ForEachTarget>)"));
  EXPECT_TRUE(has(r, "<MinClearance> needs a <Planner>")) << all(r);
  EXPECT_TRUE(has(r, "<Extractor> needs a <Map>")) << all(r);
}

// Every language element rejects an unknown attribute, naming itself.
TEST_F(ParserTest, EveryElementRejectsUnknownAttributes) {
  const std::map<std::string, std::string> snippet = {
      {"Mission", ""},  // the root itself
      {"MissionPart", "@include"},
      {"Include", R"(<Include file="p.xml" X/>)"},
      {"param", R"(<TestStep><param name="duration_s" value="1" X/></TestStep>)"},
      {"Platform", ""}, {"Controller", ""},
      {"NdtSensor", R"(<NdtSensor component="fake_ndt" X/><TestStep/>)"},
      {"Map", R"(<Map component="fake_map" file="m.pcd" X/><TestStep/>)"},
      {"Planner", R"(<Planner component="fake_planner" X/><TestStep/>)"},
      {"Targets", R"(<Targets X><Target id="a" position="0 0 1" normal="-1 0 0"/></Targets><TestStep/>)"},
      {"Target", R"(<Targets><Target id="a" position="0 0 1" normal="-1 0 0" X/></Targets><TestStep/>)"},
      {"TargetsFile", R"(<Targets><TargetsFile file="t.xml" X/></Targets><TestStep/>)"},
      {"Extractor", R"(<Map component="fake_map" file="m.pcd"/><Targets><Extractor component="fake_extractor" X/></Targets><TestStep/>)"},
      {"Extract", R"(<Map component="fake_map" file="m.pcd"/><Targets><Extract component="fake_extractor" X/></Targets><TestStep/>)"},
      {"Region", R"(<Map component="fake_map" file="m.pcd"/><Targets><Extract component="fake_extractor"><Region name="r" X/></Extract></Targets><TestStep/>)"},
      {"Exclude", R"(<Map component="fake_map" file="m.pcd"/><Targets><Extract component="fake_extractor"><Exclude X/></Extract></Targets><TestStep/>)"},
      {"Guards", R"(<Guards X/><TestStep/>)"},
      {"Geofence", R"(<Guards><Geofence min="0 0 0" max="1 1 1" X/></Guards><TestStep/>)"},
      {"MinClearance", R"(<Planner component="fake_planner"/><Guards><MinClearance X/></Guards><TestStep/>)"},
      {"MaxForce", R"(<Guards><MaxForce X/></Guards><TestStep/>)"},
      {"Battery", R"(<Guards><Battery X/></Guards><TestStep/>)"},
      {"TimeBudget", R"(<Guards><TimeBudget max_s="10" X/></Guards><TestStep/>)"},
      {"Sequence", R"(<Sequence X><TestStep/></Sequence>)"},
      {"Fallback", R"(<Fallback X><TestStep/></Fallback>)"},
      {"Retry", R"(<Retry X><TestStep/></Retry>)"},
      {"Timeout", R"(<Timeout seconds="1" X><TestStep/></Timeout>)"},
      {"ForEachTarget", R"(<Targets><Target id="a" position="0 0 1" normal="-1 0 0"/></Targets><ForEachTarget X><TestStep/></ForEachTarget>)"},
      {"Procedure", R"(<Procedure name="p" X><TestStep/></Procedure><Call procedure="p"/>)"},
      {"Call", R"(<Procedure name="p"><TestStep/></Procedure><Call procedure="p" X/>)"},
  };
  const std::string dir = testing::freshDir("every");
  testing::writeFile(dir, "m.pcd", "x");
  testing::writeFile(dir, "p.xml", "<MissionPart><TestStep/></MissionPart>");
  testing::writeFile(dir, "xp.xml", "<MissionPart bogus_attr=\"1\"><TestStep/></MissionPart>");
  writeTargetsFile(dir + "/t.xml", {Target{"F1", {1, 2, 1}, {-1, 0, 0}}}, "test");
  for (const auto& e : languageElements()) {
    SCOPED_TRACE(e.name);
    auto it = snippet.find(e.name);
    ASSERT_NE(it, snippet.end()) << "add a snippet for <" << e.name << ">";
    std::string xml;
    if (e.name == "Mission") {
      xml = R"(<Mission bogus_attr="1"><Platform component="fake_platform"/><Controller component="fake_controller"/><TestStep/></Mission>)";
    } else if (e.name == "Platform" || e.name == "Controller") {
      xml = std::string(R"(<Mission><Platform component="fake_platform")") +
            (e.name == "Platform" ? " bogus_attr=\"1\"" : "") +
            R"(/><Controller component="fake_controller")" +
            (e.name == "Controller" ? " bogus_attr=\"1\"" : "") + "/><TestStep/></Mission>";
    } else if (it->second == "@include") {
      xml = mission(R"(<Include file="xp.xml"/>)");
    } else {
      std::string s = it->second;
      s.replace(s.find(" X"), 2, " bogus_attr=\"1\"");
      xml = mission(s);
    }
    const auto r = parse(xml, dir + "/m.xml");
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(has(r, "'bogus_attr' is unknown")) << all(r);
    EXPECT_TRUE(has(r, "<" + e.name)) << all(r);
    // ... and the same element without it is valid.
    std::string good = xml;
    if (it->second == "@include") {
      good = mission(R"(<Include file="p.xml"/>)");
    } else {
      good.erase(good.find(" bogus_attr=\"1\""), 15);
    }
    const auto g = parse(good, dir + "/m.xml");
    EXPECT_TRUE(g.ok()) << good << "\n" << all(g);
  }
}


TEST(CheckVehicle, DetachTwistBeyondTheGeometryIsAWarningNamingTheReachableMaximum) {
  // The real Detach step (its declared defaults matter), fakes for the rest:
  // parsing never creates them.
  plugin::Registry reg;
  registerBuiltinSteps(reg);
  reg.add<Platform>("fake_platform", "", {}, [](const ParamSet&) { return std::unique_ptr<Platform>(); });
  reg.add<InteractionController>("fake_controller", "", {}, [](const ParamSet&) {
    return std::unique_ptr<InteractionController>();
  });
  const std::string xml = std::string(kHeader) + R"(
  <Targets><Target id="A" position="1 0 1" normal="-1 0 0"/></Targets>
  <Procedure name="p"><Detach yaw_deg="60"/></Procedure>
  <ForEachTarget><Call procedure="p"/><Detach yaw_deg="-20"/></ForEachTarget>
</Mission>
)";
  const auto r = parseMission(xml, "missions/t.xml", reg);
  ASSERT_TRUE(r.ok());
  VehicleInfo v;
  v.probe_tip_body = Eigen::Vector3d(0.27, 0, 0);
  v.cage_radius_m = 0.20;
  const auto d = checkVehicle(*r.mission, reg, v);
  // acos((0.20 + 0.03) / 0.27) = 31.6 deg: the 60 deg one is capped, the 20 deg one is not.
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].severity, Diagnostic::Severity::Warning);
  EXPECT_NE(d[0].text().find("flies 31.6 deg"), std::string::npos) << d[0].text();
  EXPECT_NE(d[0].text().find("t.xml:"), std::string::npos) << d[0].text();
  // A longer probe reaches the full 60 deg: acos(0.23 / 0.5) = 62.6 deg.
  v.probe_tip_body = Eigen::Vector3d(0.5, 0, 0);
  EXPECT_TRUE(checkVehicle(*r.mission, reg, v).empty());
}

}  // namespace
}  // namespace aerondt::mission
