// Rungs 3-5 of the ladder, flown by the runtime after a fault that ends the
// mission: Hold where it is; ReturnHome on a planned path only (the
// mission's ApproachPlanner, from where the vehicle is to the home pose; no
// planner or no plan: hold kHoldBeforeLandS, then land in place, since a
// straight line home is what struck the plant); Land in place (descend at
// kDescentMps, below kFlareM above the floor at kTouchdownDescentMps, until the
// descent stops: on the ground or on whatever is below).
#pragma once

#include "response_table.hpp"

#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/mission_step.hpp"

#include <functional>
#include <string>

namespace aerondt::mission::supervisor {

inline constexpr double kHoldBeforeLandS = 2.0;
inline constexpr double kDescentMps = 0.3;
/// From kFlareM above the cage resting on a floor at z = 0: this slower.
inline constexpr double kFlareM = 0.3;
inline constexpr double kTouchdownDescentMps = 0.15;
/// Time flown (logged) after disarming, while the rotors spin down.
inline constexpr double kDisarmedWatchS = 2.0;
/// Landed: the vehicle stopped descending (|vz| < kTouchdownMps, staying
/// within kTouchdownStillM) while its reference went on down by
/// kTouchdownGapM (at 0.3 m/s: ~0.27 s; tilt is no sign: an oscillating
/// vehicle tilts in the air too). The descent's goal is kBelowFloorM below the cage
/// resting on the floor, so the reference always passes a landed vehicle.
inline constexpr double kTouchdownGapM = 0.08;
inline constexpr double kTouchdownMps = 0.1;
inline constexpr double kTouchdownStillM = 0.02;
/// ... or stopped descending this long, its reference that far below it.
inline constexpr double kTouchdownHoldS = 0.3;
/// Time constant of the low-pass on the odometry's z and vz the touchdown test reads.
inline constexpr double kTouchdownFilterS = 0.1;
inline constexpr double kBelowFloorM = 0.5;
inline constexpr double kReturnHomeS = 300.0;  ///< bound on the planned flight home
inline constexpr double kLandS = 60.0;

/// Flies `rung` (Hold, ReturnHome or Land) to its end; `advance` lets one
/// base tick pass, `give_up` stops a rung early (a worse fault: then the
/// caller lands). Returns what was flown, for the event log.
/// `disarmed`, if given, is set once the vehicle landed and its motors are off.
std::string flySafeEnding(MissionContext& ctx, Rung rung, const Pose& home,
                          const std::function<void()>& advance,
                          const std::function<bool()>& give_up, bool* disarmed = nullptr);

/// Land in place: descend from the odometry position to the ground (z = 0
/// plus the cage radius), or until the descent stops on something; then
/// disarm (if the platform can).
std::string landInPlace(MissionContext& ctx, const std::function<void()>& advance,
                        const std::function<bool()>& give_up, bool* disarmed = nullptr);

}  // namespace aerondt::mission::supervisor
