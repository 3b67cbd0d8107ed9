// A fault the safety supervisor detected: which detector, why (with the
// measured value and the threshold), when, and the response the table
// (response_table.hpp) assigns to it.
#pragma once

#include <string>

namespace aerondt::mission::supervisor {

enum class Detector {
  Oscillation,     ///< growing oscillation or instability of the attitude
  Collision,       ///< accelerations the command does not explain, jumps of the force estimate
  Overforce,       ///< the force estimate above MaxForce for long
  Telemetry,       ///< frozen, stale or non-finite telemetry
  Tracking,        ///< runaway tracking error
  HeldProbe,       ///< the probe still held where it should be free
  ContactLoss,     ///< contact lost while measuring
  ContactRunaway,  ///< the vehicle turning about the pinned probe while pressing
  Software,        ///< an exception from a step, a plugin or the runtime
};
[[nodiscard]] const char* toString(Detector d);

struct Fault {
  Detector detector = Detector::Software;
  std::string reason;  ///< "roll/pitch rate envelope 1.9 rad/s > 1.5 rad/s"
  double t_s = 0.0;
  bool at_surface = false;  ///< seen in a contact step (or Detach) with the probe tip at the surface
  [[nodiscard]] std::string text() const { return std::string(toString(detector)) + ": " + reason; }
};

}  // namespace aerondt::mission::supervisor
