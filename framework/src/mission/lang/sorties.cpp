// SortieKeeper: the battery cost of the next target and the way home
// (sorties.hpp).
#include "aerondt/mission/sorties.hpp"

#include "aerondt/interfaces/approach_planner.hpp"

#include "../runtime/maneuvers.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace aerondt::mission {

namespace {
constexpr double kDetour = 1.3;      ///< straight line -> path, without a plan
constexpr double kPlanS = 1.0;       ///< compute limit of a leg's plan
constexpr double kMeasureAfterS = 60.0;
}  // namespace

SortieKeeper::SortieKeeper(const SortiePolicy& policy, MissionContext& ctx,
                           const ContactManeuver& maneuver, const Pose& home, int first_sortie)
    : p_(policy), ctx_(ctx), mv_(maneuver), home_(home), sortie_(std::max(1, first_sortie)) {
  t0_s_ = ctx_.now_s();
  b0_ = ctx_.telemetry().battery_fraction;
}

void SortieKeeper::next() {
  ++sortie_;
  flown_ = 0;
  t0_s_ = ctx_.now_s();
  b0_ = ctx_.telemetry().battery_fraction;
}

bool SortieKeeper::landed() const {
  return ctx_.telemetry().pose.position.z() < ctx_.vehicle().cage_radius_m + 0.15;
}

double SortieKeeper::legLength(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const double straight = (b - a).norm();
  if (ApproachPlanner* planner = ctx_.planner(); planner != nullptr && straight > 0.05) {
    const PlanResult r = planner->plan(Pose::fromYaw(a, 0.0), Pose::fromYaw(b, 0.0), Deadline::in(kPlanS));
    if (r.ok()) return std::max(r.length_m, straight);
  }
  return kDetour * straight;
}

double SortieKeeper::drainPerS() const {
  const double nominal = 1.0 / (p_.endurance_min * 60.0);
  const double dt = ctx_.now_s() - t0_s_;
  if (dt < kMeasureAfterS) return nominal;
  return std::max(nominal, (b0_ - ctx_.telemetry().battery_fraction) / dt);
}

SortieKeeper::Need SortieKeeper::need(const Target& t) {
  return cost(t, ctx_.telemetry().pose.position, ctx_.telemetry().battery_fraction, "");
}

SortieKeeper::Need SortieKeeper::needFresh(const Target& t) {
  return cost(t, home_.position, 1.0, "beyond one sortie: from home on a full battery, ");
}

SortieKeeper::Need SortieKeeper::cost(const Target& t, const Eigen::Vector3d& here, double battery,
                                      const char* beyond) const {
  Need n;
  n.battery = battery;
  const Eigen::Vector3d at = detail::standoffPose(t, mv_.standoff_m, ctx_.vehicle(), 0.0).position;
  const double in = legLength(here, at);
  const double out = legLength(at, home_.position);
  const double s = std::max(in / p_.cruise_mps + p_.target_s, longest_s_) + out / p_.cruise_mps;
  n.cost = drainPerS() * s;
  n.fits = n.battery - n.cost >= p_.reserve_fraction;
  if (!n.fits) {
    n.why = beyond + fmt::format(
        "target {} and the way home ({:.1f} + {:.1f} m planned, {:.0f} s of work, the longest "
        "target so far {:.0f} s: {:.0f} s) take "
        "{:.0f}% of a battery; {:.0f}% left would land with {:.0f}%, below the reserve of {:.0f}%",
        t.id, in, out, p_.target_s, longest_s_, s, 100.0 * n.cost, 100.0 * n.battery,
        100.0 * (n.battery - n.cost), 100.0 * p_.reserve_fraction);
  }
  return n;
}

}  // namespace aerondt::mission
