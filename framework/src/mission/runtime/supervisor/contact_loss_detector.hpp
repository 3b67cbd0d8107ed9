// Loss of contact while measuring: the force estimate along the normal below
// kLostN for kSustainS in Measure, after the contact had been established
// (pressed above kPressedN), with the probe tip (odometry) more than kAwayM
// out from where it last pressed. A probe that bounced off and is re-touching
// within Measure's own slip watch is not lost; one that stays off is: the
// reading it would give is not of the target. A pull with the tip where it
// pressed is the magnetic hood holding the probe on the wall, not a loss
// (paper campaign seeds 1001-1200: 4 of the 7 contact losses were pulls of
// 0.3-2.7 N with the probe on the wall and reading good-and-stable echoes).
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
  /// Measure's own lost_travel_m: the tip that far out from its seat is off.
  static constexpr double kAwayM = 0.02;

  explicit ContactLossDetector(const VehicleInfo& v) : tip_body_(v.probe_tip_body) {}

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
    const Eigen::Vector3d tip = s.tel->pose.transform(tip_body_);
    if (f > kPressedN) {
      pressed_ = true;
      seat_ = tip;
    }
    const bool away = pressed_ && s.target_normal.dot(tip - seat_) > kAwayM;
    if (!pressed_ || f > kLostN || !away) {
      since_ = -1.0;
      return std::nullopt;
    }
    if (since_ < 0.0) since_ = s.t_s;
    if (s.t_s - since_ < kSustainS) return std::nullopt;
    return Fault{Detector::ContactLoss,
                 fmt::format("contact lost while measuring: {:.2f} N along the normal (< {:.2f} N) "
                             "for {:.1f} s, the probe {:.3f} m out from where it pressed",
                             f, kLostN, s.t_s - since_, s.target_normal.dot(tip - seat_)),
                 s.t_s};
  }

 private:
  Eigen::Vector3d tip_body_;
  Eigen::Vector3d seat_ = Eigen::Vector3d::Zero();  ///< probe tip when it last pressed
  bool pressed_ = false;
  double since_ = -1.0;
};

}  // namespace aerondt::mission::supervisor
