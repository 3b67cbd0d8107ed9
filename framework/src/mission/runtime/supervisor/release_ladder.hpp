// Rung 2 of the ladder for a probe that did not let go: pry it off with the
// detach twist (the yaw swings the body about the held tip and levers the
// magnetic hood off its edge), alternating the sense (toward the target once
// the hood has slid off it), from the seat (the body straight out from the
// held tip, where it also ends when not freed), never pulling more
// than kPullLimitN for longer than kPullLimitS (then the reference comes
// back to the vehicle, which relieves the pull), up to kReleaseTries times.
// Freed means the odometry tip moved kFreedM off where it was held, away from
// the surface. Not freed: the vehicle holds at the seat, relieved.
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/mission_step.hpp"

#include <functional>
#include <string>

namespace aerondt::mission::supervisor {

struct ReleaseOutcome {
  bool freed = false;
  int tries = 0;
  std::string reason;  ///< what happened, for the event log
};

/// Free tip distance from where it was held: beyond the mount's travel and
/// the odometry noise (~1 cm).
inline constexpr double kFreedM = 0.08;
/// Bound on one try (relieve 0.5 s, twist ~8 s, pull and standoff ~4 s).
inline constexpr double kReleaseTryS = 20.0;
/// Bound on the move to the seat (the body straight out from the held tip).
inline constexpr double kSeatS = 4.0;
/// The held tip this far from the target across the surface has slid off
/// it: the next twist swings the body back toward it.
inline constexpr double kSlidM = 0.05;

/// `advance` lets one base tick of the executor pass (the controller and
/// the supervisor keep running); `give_up` ends the ladder early (a worse
/// fault). Target: the surface the probe is held on.
[[nodiscard]] ReleaseOutcome releaseProbe(MissionContext& ctx, const Target& target,
                                          const std::function<void()>& advance,
                                          const std::function<bool()>& give_up);

}  // namespace aerondt::mission::supervisor
