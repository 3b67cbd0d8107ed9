// Runaway about the pinned probe: pressing on a surface, the vehicle turns
// nose-down (and yaws) about the probe tip until the cage meets the surface.
// The contact force at the tip, below the body centre once the vehicle
// pitches, turns it further, and the force feedback (Eq. 5) pushes harder as
// the force grows; an inner loop too soft or too late for that moment cannot
// hold the attitude (robustness envelope: 9.5-12 rad/s or 31-48 ms more
// latency; pitch 11 -> 30 deg in about 1.5 s, the force 6 -> 12 N, the cage
// on the wall 0.1-0.3 s after the force limit trips: too late for a back-off
// to start from there).
//
// Threshold: the tilt (odometry attitude) while pressing (force estimate
// along the normal above kPressedN in PrepareContact, MoveForward, Measure
// or Detach, which should pull but on a slow loop was seen pressing 2 -> 9 N
// while pitching to 21 deg for 10 s until the tracking detector tripped and
// the cage met the wall: campaign seed 7089) above kTiltRad for kSustainS. Over the 200 paper runs of
// missions/campaigns/robustness.xml (seed 1) the measured runs never tilted
// more than 12.0 deg while pressing (those that failed safe: 13.6 deg); the
// three that struck the wall crossed 15 deg 0.19-0.65 s before the cage
// touched, too late for the unload (VehicleRuntime::unloadProbe) to save
// two of them; at 12.5 deg it saves all but one (README "Robustness"). A
// brisk move into a wall much nearer than the target also tilts past it
// (ScenarioExcessiveForce): unloaded, as it should be.
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <cmath>
#include <optional>
#include <string>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class ContactRunawayDetector {
 public:
  static constexpr double kPressedN = 1.0;
  static constexpr double kTiltRad = 12.5 * M_PI / 180.0;
  /// The same runaway in yaw: pressed on a tip friction pins, the push along
  /// the normal through a body yawed off it is a couple that yaws it further
  /// (0.27 m x F per rad against the lateral loop's ~1 N m/rad, so above
  /// ~4 N), and a quadrotor's yaw authority is too weak to stop it: 1 -> 45
  /// deg in 0.8 s at 3-6 N, the cage on the duct face at 44 deg (paper
  /// campaign seed 7151). The measured runs of seeds 7001-7200 never yawed
  /// more than 11.7 deg off their reference while pressing (p95 8.9 deg).
  static constexpr double kYawRad = 15.0 * M_PI / 180.0;
  /// A few control ticks: one noisy attitude sample is not a runaway.
  static constexpr double kSustainS = 0.02;

  void reset() { since_ = -1.0; }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    const bool watched = contactWanted(s.state) || s.state == InspectionState::Detach;
    if (!watched || !s.has_target) {
      reset();
      return std::nullopt;
    }
    const double f = s.target_normal.dot(s.force_est_world);
    const double tilt = tiltRad(*s.tel);
    const double yaw_off =
        std::abs(std::remainder(s.tel->pose.yaw_rad() - s.nominal_yaw_rad, 2.0 * M_PI));
    if (!(f > kPressedN) || !(tilt > kTiltRad || yaw_off > kYawRad)) {
      since_ = -1.0;
      return std::nullopt;
    }
    if (since_ < 0.0) since_ = s.t_s;
    if (s.t_s - since_ < kSustainS) return std::nullopt;
    const std::string what =
        tilt > kTiltRad ? fmt::format("tilt {:.1f} deg (> {:.1f} deg)", tilt * 180.0 / M_PI,
                                      kTiltRad * 180.0 / M_PI)
                        : fmt::format("yaw {:.1f} deg off its reference (> {:.1f} deg)",
                                      yaw_off * 180.0 / M_PI, kYawRad * 180.0 / M_PI);
    return Fault{Detector::ContactRunaway,
                 fmt::format("{} while pressing with {:.1f} N: the vehicle turns about the pinned probe",
                             what, f),
                 s.t_s};
  }

 private:
  double since_ = -1.0;
};

}  // namespace aerondt::mission::supervisor
