// A survey in sorties, one battery each (<ForEachTarget sorties="true">):
// before each target the runner asks whether the battery left after flying
// to it, working it and flying home keeps the reserve; if not, the sortie
// ends at home (ReturnHome, Land, the battery swap) and the next begins.
//
// Cost of a target, in battery fraction: drain x (legs / cruise_mps +
// target_s), the legs being the path from where the vehicle is to the
// target's standoff and from there home, each planned by the mission's
// ApproachPlanner (its path length; 1 s compute limit) or, without one or
// when it finds none, 1.3 x the straight line (the planner's detours round
// the plant's pipe rack are 1.0-1.3x); the leg in and the work together take
// at least as long as the longest target flown so far (retries included).
// The drain is the nominal one of a
// hover (1 / endurance_min) or, once the sortie has flown a minute, the one
// measured since it began, whichever is larger.
#pragma once

#include "aerondt/interfaces/mission_step.hpp"
#include "aerondt/mission/feasibility.hpp"
#include "aerondt/mission/mission.hpp"

#include <algorithm>
#include <string>

namespace aerondt::mission {

class SortieKeeper {
 public:
  struct Need {
    bool fits = true;
    double battery = 1.0;   ///< fraction now
    double cost = 0.0;      ///< fraction the target and the way home take
    std::string why;        ///< when it does not fit
  };

  SortieKeeper(const SortiePolicy& policy, MissionContext& ctx, const ContactManeuver& maneuver,
               const Pose& home, int first_sortie);

  [[nodiscard]] Need need(const Target& t);
  /// The same from home on a full battery: not fits, it is beyond one sortie.
  [[nodiscard]] Need needFresh(const Target& t);
  /// A target was flown, taking `duration_s` (its leg in, retries included).
  void flown(double duration_s) {
    ++flown_;
    longest_s_ = std::max(longest_s_, duration_s);
  }
  [[nodiscard]] int flownInSortie() const { return flown_; }
  [[nodiscard]] int sortie() const { return sortie_; }
  /// A fresh battery: the next sortie begins here.
  void next();
  /// On the ground at home (body within a cage radius + 0.15 m of z = 0).
  [[nodiscard]] bool landed() const;
  [[nodiscard]] const SortiePolicy& policy() const { return p_; }
  /// Planned path length a -> b, else 1.3 x the straight line.
  [[nodiscard]] double legLength(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  /// Battery fraction per second.
  [[nodiscard]] double drainPerS() const;

 private:
  SortiePolicy p_;
  MissionContext& ctx_;
  ContactManeuver mv_;
  Pose home_;
  [[nodiscard]] Need cost(const Target& t, const Eigen::Vector3d& from, double battery,
                          const char* beyond) const;
  int sortie_ = 1;
  int flown_ = 0;
  double t0_s_ = 0.0;
  double b0_ = 1.0;
  double longest_s_ = 0.0;  ///< longest target flown in the survey
};

}  // namespace aerondt::mission
