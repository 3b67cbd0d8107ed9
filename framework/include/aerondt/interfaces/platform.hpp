// Platform: the vehicle. Telemetry out, setpoints in, payload commands such as
// couplant, raw NDT readings from its payload. A simulated and a real vehicle
// look the same through it; info().simulated and groundTruth() are the only way
// to tell.
#pragma once

#include "aerondt/core/status.hpp"
#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/component.hpp"

#include <optional>
#include <string>
#include <vector>

namespace aerondt {

/// A raw reading of an NDT payload, e.g. one ultrasonic A-scan.
struct RawNdtReading {
  double t_s = 0.0;
  std::string kind = "a-scan";
  double sample_rate_hz = 100e6;
  std::vector<float> samples;  ///< amplitude, arbitrary units, t=0 at excitation
};

class Platform : public Component {
 public:
  [[nodiscard]] virtual VehicleInfo info() const = 0;
  /// Rate at which update() must be called (a simulator: its physics rate).
  [[nodiscard]] virtual double update_rate_hz() const = 0;
  /// Advance to time t_s: poll drivers, or integrate physics. <= 200 us, no alloc.
  virtual void update(double t_s) = 0;
  /// Newest telemetry. Cheap, never throws.
  [[nodiscard]] virtual const Telemetry& telemetry() const = 0;
  /// New setpoint; takes effect subject to the vehicle's own latency.
  virtual void command(const Setpoint& sp) = 0;
  /// Payload: dispense couplant. InvalidInput for a volume that is not
  /// positive and finite, Unavailable when the payload has none (left).
  virtual Status dispenseCouplant(double volume_ml) = 0;
  /// Newest raw NDT reading since the last call, if any. May allocate.
  [[nodiscard]] virtual std::optional<RawNdtReading> takeNdtReading() = 0;
  /// Motors on (true) or off (false). The safe endings disarm once landed,
  /// as an autopilot's land detector does: a vehicle that keeps thrusting
  /// on the ground tips over. Default: Unavailable (the vehicle's own
  /// autopilot decides; the runtime then holds the landed position).
  virtual Status setArmed(bool /*armed*/) {
    return Status::unavailable("this platform cannot be armed or disarmed by aerondt");
  }
  /// Simulators only: truth for evaluation. Never passed to controllers.
  [[nodiscard]] virtual std::optional<GroundTruth> groundTruth() const { return std::nullopt; }
};

}  // namespace aerondt
