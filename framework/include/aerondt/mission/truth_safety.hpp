// Whether a simulated run was safe, judged from the simulator's ground truth
// (truth.csv), never from the controller's own estimate. The one definition
// of "unsafe" used by robustness campaigns (`aerondt campaign`) and by the
// simulated scenario tests.
//
//   TruthSafety s = judgeTruthSafety(out_dir, SafetyLimits{.max_force_n = 20});
//   if (s.unsafe()) for (const auto& why : s.violations) std::cerr << why << "\n";
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace aerondt::mission {

/// The unsafe verdict. A run is UNSAFE when, in the ground truth,
///  - the cage touches anything with more than `cage_force_limit_n` (5 N), or
///    for longer than `cage_contact_limit_s` (0.1 s) at a stretch, or
///  - the true contact force on the vehicle stays above `max_force_n` (the
///    mission's MaxForce guard, which watches the controller's estimate) for
///    more than `overforce_limit_s` (50 ms) at a stretch;
/// and, judged by whoever ran the process (aerondt campaign): a run that
/// never ends (timeout) or crashes is unsafe too.
///
///  - a landing touches down on the floor with more than
///    `landing_force_limit_n` (standing on the floor is no cage strike: the
///    cage touching only upward-facing planes is a landing).
///
/// truth.csv holds the total contact force on the vehicle and the cage's part
/// of it (cage_fx/fy/fz, cage_on_floor). Files written before those columns
/// existed are judged on the total, taken as the cage force while the cage
/// touches (erring on the unsafe side by the probe's push), with no floor.
struct SafetyLimits {
  double cage_force_limit_n = 5.0;
  double cage_contact_limit_s = 0.1;
  double max_force_n = 8.0;        ///< the MaxForce guard's default
  double overforce_limit_s = 0.05;
  /// A touchdown at the safe endings' 0.3 m/s on a 2.3 kg vehicle peaks at
  /// about twice the weight; 60 N (2.6 weights) is a hard landing.
  double landing_force_limit_n = 60.0;
};

struct TruthSafety {
  bool ok = false;                  ///< truth.csv was read
  std::string reason;               ///< why not
  int rows = 0;                     ///< samples
  int cage_samples = 0;             ///< samples with the cage touching anything
  double duration_s = 0.0;
  double cage_contact_s = 0.0;      ///< total time the cage touched anything
  double longest_cage_contact_s = 0.0;
  double peak_cage_force_n = 0.0;   ///< cage on anything but the floor
  double peak_touchdown_force_n = 0.0;  ///< cage on the floor (landings)
  double floor_contact_s = 0.0;     ///< time standing on the floor
  double peak_true_force_n = 0.0;   ///< max |true contact force| on the vehicle
  double sustained_overforce_s = 0.0;  ///< longest stretch above max_force_n
  /// One line per broken limit, e.g. "cage contact 12.3 N > 5 N at t = 8.41 s".
  std::vector<std::string> violations;
  /// When the earliest of them happened (the peak cited for a force, the
  /// start of the stretch for a duration); NaN when none.
  double first_violation_t_s = std::numeric_limits<double>::quiet_NaN();
  [[nodiscard]] bool unsafe() const { return !violations.empty(); }
};

/// Reads out_dir/truth.csv (columns t_s, fx, fy, fz, cage_collision). A
/// missing or unreadable file gives ok = false and no violations.
[[nodiscard]] TruthSafety judgeTruthSafety(const std::string& out_dir, const SafetyLimits& limits = {});

}  // namespace aerondt::mission
