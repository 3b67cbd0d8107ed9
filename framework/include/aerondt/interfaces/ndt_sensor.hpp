// NdtSensor: turns raw payload readings (A-scans) into measurements with a
// quality, and decides when a reading is "good and stable".
#pragma once

#include "aerondt/interfaces/component.hpp"
#include "aerondt/interfaces/platform.hpp"

#include <string>

namespace aerondt {

/// A measurement and its quality. `valid` / `good_and_stable` describe the
/// reading (data, like `quality`), not the call: process() always succeeds,
/// and a reading without a thickness is a normal sample, so they are no Status.
struct NdtMeasurement {
  double t_s = 0.0;
  bool valid = false;            ///< this reading produced a thickness
  bool good_and_stable = false;  ///< valid and consistent over the window
  double thickness_mm = 0.0;
  double quality = 0.0;          ///< 0..1
  int echo_count = 0;
  std::string reason;            ///< why not valid / not stable
};

class NdtSensor : public Component {
 public:
  /// Forget the stability window (new contact).
  virtual void reset() = 0;
  /// One raw reading -> measurement. <= 1 ms per A-scan, never throws.
  [[nodiscard]] virtual NdtMeasurement process(const RawNdtReading& raw) = 0;
};

}  // namespace aerondt
