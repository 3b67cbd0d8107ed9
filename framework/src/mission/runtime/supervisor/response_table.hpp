// The one table of responses (README "Safety" has the same table). The
// runtime climbs this ladder, never down, within a flight:
//
//   rung 1 AbortStep   halt the running step (it backs off as it always does)
//   rung 2 BackOff     back off along the surface normal with the release
//                      verified: pry with the twist, never pull above
//                      kPullLimitN for more than kPullLimitS, retry
//                      (release_ladder.hpp)
//   rung 3 Hold        hold the position where it is
//   rung 4 ReturnHome  on a planned path only; without one: hold, then land
//   rung 5 Land        land in place
//
// | fault                          | response (rungs)                                 | the mission          |
// |--------------------------------|--------------------------------------------------|----------------------|
// | Oscillation (growing/unstable) | robust gains on, abort step, back off, hold, land | ends, exit 3 (*)     |
// | Collision (cage strike)        | abort step, back off, hold, return home planned  | ends, exit 3         |
// | Overforce (sustained)          | abort step, back off with the release verified   | target failed, goes on |
// | Telemetry (frozen/stale)       | land in place (no position to hold)              | ends, exit 3         |
// | Tracking (runaway)             | abort step, hold; still there -> land            | ends, exit 3         |
// | HeldProbe                      | release ladder; not freed -> hold, relieved      | target failed; not freed: ends, exit 3 |
// | ContactLoss (measuring)        | abort step, back off with the twist              | target failed, goes on |
// | ContactRunaway (pressing)      | unload at once, abort step, back off, hold, home | ends, exit 3 (*)     |
// | Software (exception)           | abort step, back off, hold, return home planned  | ends, exit 4         |
//
// (*) Seen at the surface (Fault::at_surface) and steady for 2 s after the
// back-off: the target failed, the survey goes on, up to twice a flight
// (VehicleRuntime::surveyGoesOn); the ending is then not flown.
//
// Logging failures (full disk, failed write) are not flight faults: logging
// stops with a warning, the controller never does (exit 4 at the end).
#pragma once

#include "fault.hpp"

namespace aerondt::mission::supervisor {

enum class Rung { AbortStep = 1, BackOff = 2, Hold = 3, ReturnHome = 4, Land = 5 };

struct Response {
  Rung first = Rung::AbortStep;   ///< where the ladder starts
  Rung last = Rung::AbortStep;    ///< where it ends if the fault is still seen
  bool ends_mission = false;      ///< no further targets after it
};

[[nodiscard]] constexpr Response responseFor(Detector d) {
  switch (d) {
    case Detector::Oscillation: return {Rung::BackOff, Rung::Land, true};
    case Detector::Collision: return {Rung::BackOff, Rung::ReturnHome, true};
    case Detector::Overforce: return {Rung::BackOff, Rung::BackOff, false};
    case Detector::Telemetry: return {Rung::Land, Rung::Land, true};
    case Detector::Tracking: return {Rung::Hold, Rung::Land, true};
    case Detector::HeldProbe: return {Rung::BackOff, Rung::Hold, false};
    case Detector::ContactLoss: return {Rung::AbortStep, Rung::AbortStep, false};
    case Detector::ContactRunaway: return {Rung::BackOff, Rung::ReturnHome, true};
    case Detector::Software: return {Rung::BackOff, Rung::ReturnHome, true};
  }
  return {Rung::Land, Rung::Land, true};
}

/// Which of two faults the runtime answers when both are pending (one at a
/// time; a response already flown meets the next): a fault that leaves
/// nothing to fly on (land at once) first, then a held probe (the back-off
/// in progress pulls on it), then the rest as they came.
[[nodiscard]] constexpr int urgency(Detector d) {
  if (responseFor(d).first == Rung::Land) return 2;
  return d == Detector::HeldProbe ? 1 : 0;
}

/// Pull on a held probe the release never exceeds for long (N): the paper's
/// hood lets go at 1-3 N of twisted pull; 5 N straight tears it off the pipe.
inline constexpr double kPullLimitN = 5.0;
inline constexpr double kPullLimitS = 0.5;
/// Release tries (twist one way, the other way, then once more).
inline constexpr int kReleaseTries = 3;

}  // namespace aerondt::mission::supervisor
