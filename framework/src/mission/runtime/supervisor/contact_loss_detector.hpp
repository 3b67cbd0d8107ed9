// Loss of contact while measuring: the force estimate along the normal below
// kLostN for kSustainS in Measure, after the contact had been established
// (pressed above kPressedN). A probe that bounced off and is re-touching
// within Measure's own slip watch is not lost; one that stays off is: the
// reading it would give is not of the target.
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <optional>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class ContactLossDetector {
 public:
  static constexpr double kPressedN = 1.0;
  /// A quarter of the paper's 2 N: the hood is off the surface.
  static constexpr double kLostN = 0.3;
  /// Longer than Measure's lift/re-touch (SlipWatch) takes.
  static constexpr double kSustainS = 2.0;

  void reset() {
    pressed_ = false;
    since_ = -1.0;
  }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    // Not in Measure's own back-off: the step has already failed (slipped,
    // lost) and leaves the surface; the force falls because it should (paper
    // campaign seeds 1-200: five slipped targets were reported as lost).
    if (s.state != InspectionState::Measure || !s.has_target || s.backing_off) {
      reset();
      return std::nullopt;
    }
    const double f = s.target_normal.dot(s.force_est_world);
    if (f > kPressedN) pressed_ = true;
    if (!pressed_ || f > kLostN) {
      since_ = -1.0;
      return std::nullopt;
    }
    if (since_ < 0.0) since_ = s.t_s;
    if (s.t_s - since_ < kSustainS) return std::nullopt;
    return Fault{Detector::ContactLoss,
                 fmt::format("contact lost while measuring: {:.2f} N along the normal (< {:.2f} N) "
                             "for {:.1f} s",
                             f, kLostN, s.t_s - since_),
                 s.t_s};
  }

 private:
  bool pressed_ = false;
  double since_ = -1.0;
};

}  // namespace aerondt::mission::supervisor
