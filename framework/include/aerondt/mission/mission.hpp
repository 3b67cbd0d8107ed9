// The parsed mission: which components fly it (validated parameters), where
// its targets come from, its guards, its named procedures and the behaviour
// tree to execute. Produced by loadMission() (mission/parser.hpp) only after
// every element and attribute was checked, so the runner can rely on it.
#pragma once

#include "aerondt/core/params.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/plugin/registry.hpp"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace aerondt::mission {

/// Where an element was written (file as the user named it, 1-based line).
struct SourceLoc {
  std::string file;
  int line = 0;
};

/// A plugin component the mission names, with its parameters completed with
/// the declared defaults and file paths resolved against the mission folder.
struct ComponentDecl {
  plugin::Kind kind = plugin::Kind::Platform;
  std::string element;    ///< XML element that declared it, e.g. "Platform"
  std::string component;  ///< name in the Registry
  ParamSet params;
  std::string file;       ///< Map only: the map file to load (resolved)
  SourceLoc loc;
};

enum class TargetOrder { AsListed, Nearest, Optimized };
enum class FailurePolicy { Skip, Abort, Retry };
/// What happens after a guard fires: back off and go on with the next
/// target, or back off, return home and end the mission.
enum class BreachAction { BackOff, ReturnHome };

[[nodiscard]] const char* toString(TargetOrder o);
[[nodiscard]] const char* toString(FailurePolicy p);
[[nodiscard]] const char* toString(BreachAction a);

struct GuardDecl {
  enum class Type { Geofence, MinClearance, MaxForce, Battery, TimeBudget };
  Type type = Type::Geofence;
  std::string element;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< Geofence only
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  /// MinClearance: distance_m; MaxForce: force_n; Battery: min_fraction;
  /// TimeBudget: max_s.
  double value = 0.0;
  BreachAction action = BreachAction::BackOff;
  std::vector<std::string> exempt_steps;  ///< steps during which it is not checked
  SourceLoc loc;
};

/// One <Region> (or <Exclude>) of an <Extract>: a box, what structure in it
/// is selected, how many of its candidates are kept and what they are made of.
struct ExtractRegion {
  static constexpr double kInf = 1e9;
  std::string name;      ///< <Region name>: the ids' prefix, metadata "region"
  bool exclude = false;  ///< <Exclude>: candidates in the box are dropped
  Eigen::Vector3d min = Eigen::Vector3d::Constant(-kInf);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(kInf);
  std::string surface = "any";  ///< any | plane | cylinder
  double min_radius_m = 0.0;    ///< cylinders: radius range
  double max_radius_m = kInf;
  Eigen::Vector3d facing = Eigen::Vector3d::Zero();  ///< zero: any normal
  double max_facing_deg = 90.0;
  /// Cylinders: each target moved round its cylinder to where the normal is
  /// nearest `facing` (a pipe's side facing the vehicle).
  bool seat_facing = false;
  int count = 0;           ///< > 0: farthest-point selection of this many
  double spacing_m = 0.0;  ///< > 0: no two kept closer than this
  std::string material;    ///< hints copied into the targets' metadata
  double thickness_mm = 0.0;  ///< nominal wall; 0: unknown
  bool magnetic = true;       ///< false: not flown (the magnetic hood cannot hold)
  SourceLoc loc;
};

/// What <Extract> adds to its extractor component: a fixed seed, and the
/// selection of the extracted candidates (mission/extract.hpp).
struct ExtractSelection {
  unsigned seed = 1;  ///< the extractor's ComponentContext::seed; 0: the run's
  std::string id_prefix;
  /// Regions select among the candidates that pass the pre-flight checks
  /// (checkInspectable, feasibility on the map); false: by geometry only, the
  /// runner reports the infeasible ones unreachable.
  bool feasible_only = true;
  std::vector<ExtractRegion> regions;  ///< <Region>s and <Exclude>s, in the order written
  SourceLoc loc;
};

struct TargetsDecl {
  /// Inline targets and targets files, in the order written.
  std::vector<Target> listed;
  std::vector<SourceLoc> listed_locs;     ///< parallel to `listed`
  /// Run on the map at mission start (<Extractor>, or <Extract> with `extract`).
  std::optional<ComponentDecl> extractor;
  std::optional<ExtractSelection> extract;  ///< <Extract> only
  double max_inclination_deg = 30.0;       ///< probe reach: |normal elevation|
  /// Feasibility against the map before flight (mission/feasibility.hpp).
  bool check_feasibility = true;
  double cage_margin_m = 0.005;
  double probe_compression_m = 0.03;
  SourceLoc loc;
};

/// ForEachTarget's split of the survey into sorties, one battery each
/// (runner.cpp: before each target the battery left after it and the way
/// home must stay above reserve_fraction, else the sortie ends at home).
struct SortiePolicy {
  bool enabled = false;
  double reserve_fraction = 0.25;  ///< battery left on landing at home
  double endurance_min = 9.0;      ///< hover endurance (Elios 3 with the UT payload)
  double target_s = 45.0;          ///< contact work per target beyond its legs
  double cruise_mps = 0.3;         ///< mean speed along a planned leg
  double pause_s = 300.0;          ///< landed, motors off, battery swapped (simulation)
};

/// One node of the behaviour tree.
struct Node {
  enum class Type { Sequence, Fallback, Retry, Timeout, ForEachTarget, Call, Step };
  Type type = Type::Sequence;
  std::string element;  ///< XML element name (for steps: the MissionStep name)
  SourceLoc loc;
  ParamSet params;      ///< Step only: validated attributes (defaults not added)
  std::vector<Node> children;
  int attempts = 1;          ///< Retry; ForEachTarget with on_failure=retry
  double seconds = 0.0;      ///< Timeout
  TargetOrder order = TargetOrder::AsListed;
  FailurePolicy on_failure = FailurePolicy::Skip;
  SortiePolicy sorties;      ///< ForEachTarget
  std::string procedure;     ///< Call
};

struct Mission {
  std::string name;
  std::string file;    ///< as given by the user
  std::string folder;  ///< its folder (includes may not leave it)
  double step_timeout_s = 120.0;
  double stop_hover_s = 2.0;
  /// Run the built-in <Identify/> before the tree (false when identify="false"
  /// or the tree has an <Identify> of its own).
  bool identify = true;
  std::optional<ComponentDecl> platform, controller, ndt_sensor, map, planner;
  TargetsDecl targets;
  std::vector<GuardDecl> guards;
  std::map<std::string, Node> procedures;  ///< name -> body (a Sequence)
  Node root;                               ///< Sequence of the top-level tree
};

}  // namespace aerondt::mission
