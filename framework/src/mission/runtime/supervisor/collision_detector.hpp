// Collisions (cage strikes), from accelerations the command does not explain
// and from jumps of the force estimate. The accelerometer measures
// (thrust + external force) / m; the thrust follows from the measured rotor
// speeds and the nominal thrust coefficient. What is left is the external
// force as the IMU sees it, at the IMU's bandwidth: a strike shows there as a
// spike long before the 0.13 s force observer has moved. The slow part (a
// thrust coefficient 10 % off, the probe's compliant push, the magnet, wind)
// is removed by a high-pass (kHighPassS), so only what changes faster than
// anything the vehicle is commanded to do remains. Landing, the upward part
// (the ground meeting the cage) is left to the landing's own touchdown test.
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class CollisionDetector {
 public:
  /// Low-pass whose output is subtracted: slower than a strike (a few ms to
  /// tens of ms), faster than a Table I manoeuvre (0.25 m/s^2 over seconds).
  static constexpr double kHighPassS = 0.3;
  /// Unexplained specific force. The nominal paper experiment reaches
  /// 4.4 m/s^2 when the magnet snaps the hood onto the duct (measured with
  /// the runtime integrated, seed 1), so the threshold sits at twice that:
  /// 20 N of unexplained force. The strikes of issue 13 were 75-470 N
  /// (30-200 m/s^2); a gentle touch below 20 N is left to the overforce and
  /// tracking detectors.
  static constexpr double kResidualMps2 = 9.0;
  /// Over consecutive samples (200 Hz): one noisy sample is no strike.
  static constexpr int kSamples = 2;
  /// Jump of the force estimate within kJumpWindowS: the probe's 250 N/m
  /// mount loads at most ~2 N in that time at Table I speeds.
  static constexpr double kJumpN = 6.0;
  static constexpr double kJumpWindowS = 0.1;

  CollisionDetector(const VehicleInfo& v) : info_(v) {}
  void reset() {
    init_ = false;
    count_ = 0;
  }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    const Telemetry& tel = *s.tel;
    double thrust_n = 0.0;
    Eigen::Vector3d thrust_body = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const double w = tel.rotor_speed_radps[static_cast<std::size_t>(i)];
      thrust_body += info_.thrust_coefficient * w * w * info_.rotor_axis_body[static_cast<std::size_t>(i)];
    }
    thrust_n = thrust_body.norm();
    // External specific force, body frame; rotated to the world so attitude
    // changes do not look like force changes.
    const Eigen::Vector3d ext = tel.pose.orientation *
                                (tel.imu_specific_force_body - thrust_body / info_.mass_kg);
    const bool have_thrust = info_.thrust_coefficient > 0.0 && thrust_n > 0.0 && ext.allFinite();
    if (!init_) {
      init_ = true;
      lp_ = have_thrust ? ext : Eigen::Vector3d::Zero();
      last_t_ = s.t_s;
      f_ref_ = s.force_est_world;
      f_ref_t_ = s.t_s;
      return std::nullopt;
    }
    const double dt = std::clamp(s.t_s - last_t_, 0.0, 0.1);
    last_t_ = s.t_s;
    std::optional<Fault> out;
    if (have_thrust) {
      Eigen::Vector3d hp = ext - lp_;
      lp_ += (dt / (kHighPassS + dt)) * (ext - lp_);
      // Landing, the ground pushing up is the touchdown, not a strike: a
      // sortie landing at 0.15 m/s read 9.9 m/s^2 upward (plant scan survey,
      // seed 3, no cage contact but the floor) and ended the survey.
      if (s.state == InspectionState::Land) hp.z() = std::min(hp.z(), 0.0);
      const double r = hp.norm();
      count_ = r > kResidualMps2 ? count_ + 1 : 0;
      if (count_ >= kSamples) {
        out = Fault{Detector::Collision,
                    fmt::format("acceleration the command does not explain: {:.1f} m/s^2 "
                                "(~{:.0f} N) > {:.1f} m/s^2",
                                r, r * info_.mass_kg, kResidualMps2),
                    s.t_s};
      }
    }
    if (s.t_s - f_ref_t_ >= kJumpWindowS) {
      Eigen::Vector3d d = s.force_est_world - f_ref_;
      if (s.state == InspectionState::Land) d.z() = std::min(d.z(), 0.0);
      const double jump = d.norm();
      f_ref_ = s.force_est_world;
      f_ref_t_ = s.t_s;
      if (!out && jump > kJumpN) {
        out = Fault{Detector::Collision,
                    fmt::format("force estimate jumped {:.1f} N in {:.2f} s (> {:.1f} N)", jump,
                                kJumpWindowS, kJumpN),
                    s.t_s};
      }
    }
    return out;
  }

 private:
  VehicleInfo info_;
  bool init_ = false;
  Eigen::Vector3d lp_ = Eigen::Vector3d::Zero();
  double last_t_ = 0.0;
  int count_ = 0;
  Eigen::Vector3d f_ref_ = Eigen::Vector3d::Zero();
  double f_ref_t_ = 0.0;
};

}  // namespace aerondt::mission::supervisor
