// Frozen or stale telemetry: a controller fed an old pose flies blind. Stale:
// the telemetry's time stamp has not advanced for kStaleS. Frozen: the time
// stamp advances but the odometry pose repeats bit for bit for kFrozenS
// (odometry noise makes that impossible for a live estimator; a hung VIO
// thread republishing its last pose does exactly that). Non-finite values trip
// at once.
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <optional>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class TelemetryWatchdog {
 public:
  /// 10 odometry periods at 100 Hz; the flight controller's own estimator
  /// coasts that long without drifting more than a few millimetres.
  static constexpr double kStaleS = 0.1;
  /// Odometry at 30-100 Hz holds a pose for at most ~35 ms between updates.
  static constexpr double kFrozenS = 0.25;
  /// The reference moved this far while the pose stood still: no vehicle
  /// follows its reference that badly without the odometry showing it.
  static constexpr double kFrozenMoveM = 0.02;

  void reset() { init_ = false; }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    const Telemetry& tel = *s.tel;
    if (!tel.pose.position.allFinite() || !tel.pose.orientation.coeffs().allFinite() ||
        !tel.twist.linear_world.allFinite() || !tel.twist.angular_body.allFinite() ||
        !tel.imu_specific_force_body.allFinite() || !std::isfinite(tel.t_s)) {
      return Fault{Detector::Telemetry, "non-finite telemetry", s.t_s};
    }
    if (!init_) {
      init_ = true;
      stamp_ = tel.t_s;
      stamp_seen_s_ = s.t_s;
      pose_ = tel.pose;
      pose_seen_s_ = s.t_s;
      ref_at_freeze_ = s.p_reference;
      return std::nullopt;
    }
    if (tel.t_s != stamp_) {
      stamp_ = tel.t_s;
      stamp_seen_s_ = s.t_s;
    } else if (s.t_s - stamp_seen_s_ > kStaleS) {
      return Fault{Detector::Telemetry,
                   fmt::format("stale telemetry: no new sample for {:.2f} s (> {:.2f} s)",
                               s.t_s - stamp_seen_s_, kStaleS),
                   s.t_s};
    }
    if (tel.pose.position != pose_.position ||
        tel.pose.orientation.coeffs() != pose_.orientation.coeffs()) {
      pose_ = tel.pose;
      pose_seen_s_ = s.t_s;
      ref_at_freeze_ = s.p_reference;
    } else if (s.t_s - pose_seen_s_ > kFrozenS &&
               (s.p_reference - ref_at_freeze_).norm() > kFrozenMoveM) {
      return Fault{Detector::Telemetry,
                   fmt::format("frozen odometry: the same pose for {:.2f} s (> {:.2f} s) while "
                               "the reference moved {:.2f} m",
                               s.t_s - pose_seen_s_, kFrozenS,
                               (s.p_reference - ref_at_freeze_).norm()),
                   s.t_s};
    }
    return std::nullopt;
  }

 private:
  bool init_ = false;
  double stamp_ = 0.0;
  double stamp_seen_s_ = 0.0;
  Pose pose_;
  double pose_seen_s_ = 0.0;
  Eigen::Vector3d ref_at_freeze_ = Eigen::Vector3d::Zero();
};

}  // namespace aerondt::mission::supervisor
