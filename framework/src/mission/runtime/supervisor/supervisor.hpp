// The safety supervisor: every detector, fed one Sample per control tick in
// every phase (steps, back-off, Detach, SafeStop, ReturnHome, Land), apart
// from the controllers (as PX4 separates its failsafe state machine). It
// only detects; the runtime acts on the first fault by the table in
// response_table.hpp.
#pragma once

#include "collision_detector.hpp"
#include "contact_loss_detector.hpp"
#include "contact_runaway_detector.hpp"
#include "fault.hpp"
#include "held_probe_detector.hpp"
#include "oscillation_detector.hpp"
#include "overforce_detector.hpp"
#include "sample.hpp"
#include "telemetry_watchdog.hpp"
#include "tracking_detector.hpp"

#include <optional>

namespace aerondt::mission::supervisor {

class Supervisor {
 public:
  explicit Supervisor(const VehicleInfo& v);
  /// Runs every detector on the sample; the first that trips, in the order
  /// of the table (telemetry first: the others read it).
  [[nodiscard]] std::optional<Fault> update(const Sample& s);
  /// Forget history (after the vehicle was moved to a new phase on purpose).
  void reset();
  /// A held-probe alarm is what the release acts on: while it runs, the
  /// detector that called for it stays quiet.
  void setReleasing(bool on) { releasing_ = on; }

 private:
  TelemetryWatchdog telemetry_;
  OscillationDetector oscillation_;
  CollisionDetector collision_;
  TrackingDetector tracking_;
  OverforceDetector overforce_;
  HeldProbeDetector held_;
  ContactLossDetector contact_loss_;
  ContactRunawayDetector runaway_;
  bool releasing_ = false;
};

}  // namespace aerondt::mission::supervisor
