// Declarations of the mission language's own elements. The validator checks
// attributes against these, and the reference is generated from them.
#include "aerondt/mission/language.hpp"

#include "aerondt/mission/mission.hpp"

namespace aerondt::mission {
namespace {

ParamDecl required(ParamDecl d) {
  d.required = true;
  return d;
}

ParamDecl actionDecl(const char* def) {
  return ParamDecl::text("action", def,
                         "on breach: back_off (safe stop, the target fails, the survey goes "
                         "on) or return_home (safe stop, return home, end the mission)",
                         {"back_off", "return_home"});
}

std::vector<ElementDecl> makeElements() {
  std::vector<ElementDecl> e;
  // --- Mission structure
  e.push_back({"Mission", "Mission",
               "Root element of a mission file. Children: component declarations, <Targets>, "
               "<Guards>, <Procedure>s, <Include>s and the tree (executed in order as a Sequence).",
               "Platform, Controller, NdtSensor, Map, Planner, Targets, Guards, Procedure, "
               "Include, and tree elements",
               {ParamDecl::text("name", "", "mission name, shown in the report"),
                ParamDecl::text("version", "1", "mission language version", {"1"}),
                ParamDecl::real("step_timeout_s", 120.0, "s",
                                "timeout of every step that declares none of its own", 0.1,
                                86400.0),
                ParamDecl::real("stop_hover_s", 2.0, "s",
                                "hover time after a safe stop (Ctrl-C) before the run ends", 0.0,
                                600.0),
                ParamDecl::flag("identify", true,
                                "run <Identify/> (inner-loop identification and gain schedule, "
                                "at most 10 s) before the tree, unless the tree has its own")}});
  e.push_back({"MissionPart", "Mission",
               "Root element of a file included with <Include>; its children replace the "
               "<Include> element.",
               "whatever is allowed where the <Include> stands", {}});
  e.push_back({"Include", "Mission",
               "Inserts the children of another file's <MissionPart> here. The path is relative "
               "to the including file and may not leave the mission's folder (checked after "
               "resolving '..' and symbolic links).",
               "none",
               {required(ParamDecl::text("file", "", "file to include, relative path"))}});
  e.push_back({"param", "Mission",
               "A parameter of the enclosing component or step, as an alternative to an "
               "attribute (for names that clash with reserved attributes).",
               "none",
               {required(ParamDecl::text("name", "", "declared parameter name")),
                required(ParamDecl::text("value", "", "value, parsed per the declaration"))}});
  // --- Components
  const char* comp_help = "component name in the Registry (see `aerondt plugins`)";
  e.push_back({"Platform", "Components",
               "The vehicle (Platform component). Other attributes: the component's parameters.",
               "param", {required(ParamDecl::text(kComponentAttribute, "", comp_help))}});
  e.push_back({"Controller", "Components",
               "The interaction controller (InteractionController component). Other attributes: "
               "the component's parameters.",
               "param", {required(ParamDecl::text(kComponentAttribute, "", comp_help))}});
  e.push_back({"NdtSensor", "Components",
               "The NDT measurement processing (NdtSensor component). Other attributes: the "
               "component's parameters.",
               "param", {required(ParamDecl::text(kComponentAttribute, "", comp_help))}});
  e.push_back({"Map", "Components",
               "The map source (MapSource component) and the file it loads at mission start. "
               "Other attributes: the component's parameters.",
               "param",
               {required(ParamDecl::text(kComponentAttribute, "", comp_help)),
                required(ParamDecl::text("file", "", "map file, relative to the mission file"))}});
  e.push_back({"Planner", "Components",
               "The approach planner (ApproachPlanner component) used between targets and by "
               "the clearance guard. Other attributes: the component's parameters.",
               "param", {required(ParamDecl::text(kComponentAttribute, "", comp_help))}});
  // --- Targets
  e.push_back({"Targets", "Targets",
               "Where the targets come from: inline <Target>s, <TargetsFile>s (written by "
               "`aerondt targets`) and/or targets extracted from the <Map> at mission start "
               "(<Extract>, or the plain component <Extractor>); the sources combine, in the "
               "order written. The report's `source` says where each target came from "
               "(inline, file, extractor, cml, aruco).",
               "Target, TargetsFile, Extract, Extractor",
               {ParamDecl::real("max_inclination_deg", 30.0, "deg",
                                "probe reach: largest elevation of a target's normal above or "
                                "below the horizontal plane (the probe points along body x)",
                                0.0, 90.0),
                ParamDecl::flag("feasibility", true,
                                "before flight, check every target against the <Map>: the cage "
                                "sphere clears the map by cage_margin_m at the contact pose "
                                "(probe compressed), along the approach corridor and through "
                                "the detach swing; a target that fails is not flown (reported "
                                "unreachable, reason 'infeasible: cage ...')"),
                ParamDecl::real("cage_margin_m", 0.005, "m",
                                "clearance the cage must keep off the map's blocked voxels "
                                "(each taken as its whole cube, which already puts the structure "
                                "in it up to a voxel nearer) and off the target's own surface "
                                "in that check", 0.0, 1.0),
                ParamDecl::real("probe_compression_m", 0.03, "m",
                                "probe stroke taken up at the contact pose in that check "
                                "(Elios-3 UT payload: 0.03 m)", 0.0, 0.5)}});
  e.push_back({"Target", "Targets", "One inline inspection target.", "none",
               {required(ParamDecl::text("id", "", "unique target id")),
                required(ParamDecl::vec3("position", Eigen::Vector3d::Zero(), "m",
                                         "point on the surface, world frame")),
                required(ParamDecl::vec3("normal", Eigen::Vector3d::UnitX(), "",
                                         "outward surface normal (normalised on load)")),
                ParamDecl::text("surface", "unknown", "surface type",
                                {"unknown", "plane", "cylinder"}),
                ParamDecl::real("radius_m", 0.0, "m", "cylinder radius", 0.0, 100.0),
                ParamDecl::vec3("axis", Eigen::Vector3d::Zero(), "", "cylinder axis")}});
  e.push_back({"TargetsFile", "Targets", "Targets read from a targets file.", "none",
               {required(ParamDecl::text("file", "", "targets file, relative to the mission"))}});
  e.push_back({"Extractor", "Targets",
               "A TargetExtractor component run on the <Map> at mission start, every target it "
               "finds kept (seeded with the run's seed). Other attributes: the component's "
               "parameters. <Extract> does the same with a fixed seed and a selection.",
               "param", {required(ParamDecl::text(kComponentAttribute, "", comp_help))}});
  e.push_back({"Extract", "Targets",
               "Perception-driven targets: a TargetExtractor component run on the <Map> at "
               "mission start (`aerondt run --map` replaces the scan), its candidates selected "
               "by the <Region>s inside (by box, structure, count or spacing, with material "
               "hints) and dropped in the <Exclude>s; without a <Region> every candidate is "
               "kept. The component's spacing_m/count set how dense its candidates are; a "
               "region's count/spacing_m thin them. Other attributes: the component's "
               "parameters (surface_targets: `aerondt plugins`, or the end of this file). The "
               "targets are then checked like any other (geofence, inclination, feasibility), "
               "their `source` is the extractor's (extractor; cml for a CML list).",
               "Region, Exclude, param",
               {ParamDecl::text(kComponentAttribute, "surface_targets", comp_help),
                ParamDecl::integer("seed", 1,
                                   "seed of the extraction (its candidate order), so the same "
                                   "scan gives the same targets on every run and on --resume; "
                                   "0: the run's --seed", 0, 4294967295.0),
                ParamDecl::text("id_prefix", "", "prefix of every extracted target's id"),
                ParamDecl::flag("feasible_only", true,
                                "regions select among the candidates that pass the pre-flight "
                                "checks (geofence, inclination, and with <Targets "
                                "feasibility=\"true\"> the cage's clearance on the map), so a "
                                "count is met with flyable targets; the candidates dropped are "
                                "counted in the extraction's message. false: selection by "
                                "geometry only, infeasible targets are reported unreachable"),
                ParamDecl::text("cml_file", "",
                                "CSV of condition-monitoring locations id,x,y,z[,nx,ny,nz] "
                                "(relative to the mission): these become the targets, snapped "
                                "to the scan, with their CSV ids (the component's cml_csv; its "
                                "surface_targets is set false unless given)")}});
  const auto boxDecls = [](const char* what) {
    return std::vector<ParamDecl>{
        ParamDecl::vec3("min", Eigen::Vector3d::Constant(-ExtractRegion::kInf), "m",
                        std::string("box minimum corner of the ") + what + " (default: unbounded)"),
        ParamDecl::vec3("max", Eigen::Vector3d::Constant(ExtractRegion::kInf), "m",
                        std::string("box maximum corner of the ") + what + " (default: unbounded)")};
  };
  {
    std::vector<ParamDecl> r = {
        required(ParamDecl::text("name", "",
                                 "region name (letters, digits, _ and -; unique): the targets "
                                 "are named NAME_01, NAME_02, ... along the region's longest "
                                 "extent (CML locations and markers keep their own ids)")),
    };
    for (auto& d : boxDecls("region")) r.push_back(std::move(d));
    for (auto& d : std::vector<ParamDecl>{
             ParamDecl::text("surface", "any", "structure selected: any surface, planes or "
                             "cylinders (pipes, tanks)", {"any", "plane", "cylinder"}),
             ParamDecl::real("min_radius_m", 0.0, "m",
                             "cylinders: smallest radius selected (a pipe size)", 0.0, 1e9),
             ParamDecl::real("max_radius_m", ExtractRegion::kInf, "m",
                             "cylinders: largest radius selected", 0.0, 1e9),
             ParamDecl::vec3("facing", Eigen::Vector3d::Zero(), "",
                             "keep targets whose outward normal is within max_facing_deg of "
                             "this direction (0 0 0: any)"),
             ParamDecl::real("max_facing_deg", 90.0, "deg", "see facing", 0.0, 180.0),
             ParamDecl::flag("seat_facing", false,
                             "cylinders: move each selected target round its fitted cylinder "
                             "(axis and radius from the scan) to the line where its normal is "
                             "nearest `facing`, e.g. a horizontal pipe's side at the height of "
                             "its axis, where the probe (along body x) meets it square; then "
                             "checked and thinned (metadata 'seat_moved_m')"),
             ParamDecl::integer("count", 0,
                                "keep this many, spread by farthest-point selection (0: all, or "
                                "spacing_m)", 0, 100000),
             ParamDecl::real("spacing_m", 0.0, "m",
                             "keep no two closer than this (0: no thinning); with count, "
                             "applied first", 0.0, 1000.0),
             ParamDecl::text("material", "",
                             "material hint copied to the targets (metadata 'material', the "
                             "report's `material`), e.g. carbon_steel"),
             ParamDecl::real("thickness_mm", 0.0, "mm",
                             "nominal wall thickness hint (metadata 'nominal_thickness_mm', "
                             "the report's `nominal_thickness_mm`); 0: unknown", 0.0, 1000.0),
             ParamDecl::flag("magnetic", true,
                             "false: the material is not ferromagnetic, the magnetic hood cannot "
                             "hold on it: the region's targets are reported unreachable and "
                             "not flown")})
      r.push_back(std::move(d));
    e.push_back({"Region", "Targets",
                 "Inside <Extract>: selects the extracted candidates in a box of a structure, "
                 "thins them to a count or a spacing and gives them material hints. A "
                 "candidate belongs to the first region it matches.",
                 "none", std::move(r)});
  }
  e.push_back({"Exclude", "Targets",
               "Inside <Extract>: extracted candidates in this box are dropped (before any "
               "<Region> selects).",
               "none", boxDecls("excluded box")});
  // --- Guards
  e.push_back({"Guards", "Guards",
               "Limits checked while every step runs; a breach ends the step with a reason and "
               "the vehicle backs off (or returns home, per `action`).",
               "Geofence, MinClearance, MaxForce, Battery, TimeBudget", {}});
  e.push_back({"Geofence", "Guards",
               "The vehicle must stay inside an axis-aligned box; targets outside it are "
               "reported before flight and not flown.",
               "none",
               {required(ParamDecl::vec3("min", Eigen::Vector3d::Zero(), "m", "box minimum corner")),
                required(ParamDecl::vec3("max", Eigen::Vector3d::Zero(), "m", "box maximum corner")),
                actionDecl("return_home")}});
  e.push_back({"MinClearance", "Guards",
               "Distance from the vehicle to the nearest occupied or unknown voxel (the "
               "planner's clearance()); needs a <Planner>.",
               "none",
               {ParamDecl::real("distance_m", 0.3, "m", "minimum clearance", 0.0, 10.0),
                ParamDecl::text("exempt_steps", "PrepareContact,MoveForward,Contact,Measure,Detach,Land",
                                "comma separated steps during which the guard is off (contact "
                                "steps touch the wall by design, Land the ground)"),
                actionDecl("back_off")}});
  e.push_back({"MaxForce", "Guards",
               "Magnitude of the controller's external force estimate.", "none",
               {ParamDecl::real("force_n", 8.0, "N", "maximum contact force", 0.01, 1000.0),
                actionDecl("back_off")}});
  e.push_back({"Battery", "Guards", "Battery budget.", "none",
               {ParamDecl::real("min_fraction", 0.2, "", "minimum battery fraction", 0.0, 1.0),
                actionDecl("return_home")}});
  e.push_back({"TimeBudget", "Guards", "Mission time budget (from mission start).", "none",
               {required(ParamDecl::real("max_s", 600.0, "s", "maximum mission time", 0.01, 1e7)),
                actionDecl("return_home")}});
  // --- Control flow
  e.push_back({"Sequence", "Control flow",
               "Runs its children in order; fails at the first that fails.",
               "tree elements (at least one)", {}});
  e.push_back({"Fallback", "Control flow",
               "Runs its children in order until one succeeds; fails if all fail.",
               "tree elements (at least one)", {}});
  e.push_back({"Retry", "Control flow",
               "Runs its children (as a Sequence) until they succeed, at most `attempts` times.",
               "tree elements (at least one)",
               {ParamDecl::integer("attempts", 3, "maximum number of attempts", 1, 100)}});
  e.push_back({"Timeout", "Control flow",
               "Fails its children (as a Sequence) when they take longer than `seconds` of "
               "mission time; the running step is halted and the vehicle left safe.",
               "tree elements (at least one)",
               {required(ParamDecl::real("seconds", 60.0, "s", "time limit", 0.001, 1e6))}});
  e.push_back({"ForEachTarget", "Control flow",
               "Runs its children (as a Sequence) once per target, with the target current; "
               "writes one report row per target.",
               "tree elements (at least one); no nested ForEachTarget",
               {ParamDecl::text("order", "as_listed",
                                "visiting order: as listed, greedy nearest neighbour from the "
                                "vehicle, or an optimized tour",
                                {"as_listed", "nearest", "optimized"}),
                ParamDecl::text("on_failure", "skip",
                                "when a target fails: record it and go on, end the survey, or "
                                "retry it (up to `attempts`) and then go on",
                                {"skip", "abort", "retry"}),
                ParamDecl::integer("attempts", 2, "attempts per target with on_failure=retry", 1,
                                   20),
                ParamDecl::flag("sorties", false,
                                "split the survey into sorties, one battery each: before each "
                                "target, the battery left after its leg (planned path), its "
                                "work (target_s) and the planned way home must stay above "
                                "reserve_fraction, else the vehicle returns home and lands; in "
                                "simulation it gets a fresh battery after battery_swap_s and "
                                "flies the next sortie, on a real vehicle the run ends (exit 3) "
                                "and `aerondt run --resume` flies the next one after the swap. "
                                "The Battery guard stays the net below it"),
                ParamDecl::real("reserve_fraction", 0.25, "",
                                "battery fraction a sortie lands at home with (at least)", 0.0, 0.9),
                ParamDecl::real("endurance_min", 9.0, "min",
                                "hover endurance of a full battery (Elios 3 with the UT payload: "
                                "9); the drain measured in the sortie is used once larger",
                                0.5, 600.0),
                ParamDecl::real("target_s", 45.0, "s",
                                "time per target beyond its legs (approach settle, contact, "
                                "measurement, detach); the leg in and the work together take at "
                                "least as long as the longest target flown so far", 0.0, 3600.0),
                ParamDecl::real("cruise_mps", 0.3, "m/s",
                                "mean speed along a planned leg (Table I: 0.5 m/s peak, 0.25 "
                                "m/s^2)", 0.05, 5.0),
                ParamDecl::real("battery_swap_s", 300.0, "s",
                                "simulation: landed with the motors off this long between sorties "
                                "(the battery is swapped)", 0.0, 36000.0)}});
  e.push_back({"Procedure", "Control flow",
               "A named subtree (as a Sequence), defined once at top level and run by <Call>.",
               "tree elements (at least one)",
               {required(ParamDecl::text("name", "", "procedure name, unique"))}});
  e.push_back({"Call", "Control flow", "Runs a <Procedure>; recursion is an error.", "none",
               {required(ParamDecl::text("procedure", "", "name of a <Procedure>"))}});
  return e;
}

}  // namespace

const std::vector<ElementDecl>& languageElements() {
  static const std::vector<ElementDecl> all = makeElements();
  return all;
}

const ElementDecl* findLanguageElement(const std::string& name) {
  for (const auto& e : languageElements())
    if (e.name == name) return &e;
  return nullptr;
}

bool isPathParam(const std::string& name) {
  static const char* kNames[] = {"file", "world", "vehicle", "path"};
  for (const char* n : kNames)
    if (name == n) return true;
  const std::string suffix = "_file";
  return name.size() > suffix.size() &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace aerondt::mission
