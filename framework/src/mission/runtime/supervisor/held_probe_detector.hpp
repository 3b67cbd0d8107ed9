// The probe still held when it should be free: the reference has left the
// surface (the nominal probe tip more than kLagM farther off it than the
// odometry's), the vehicle does not move off (slower than kStillMps along the
// normal) and the force estimate is a pull toward the surface, for
// kSustainS. The believed surface is not used: with the map 10 cm wrong the
// held tip is 10 cm behind it. That is a magnetic hood that did not let
// go: pulling on it for long tears the probe off or yanks the vehicle when it
// snaps. Not judged while contact is wanted (PrepareContact, MoveForward,
// Measure), but judged in those steps' own back-offs (campaign plant seed 17:
// MoveForward's no-contact back-off pulled 9 N on a hood for 20 s, unseen).
#pragma once

#include "fault.hpp"
#include "sample.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

namespace aerondt::mission::supervisor {

class HeldProbeDetector {
 public:
  /// Detach holds its reference 5 cm off while it twists; beyond twice that
  /// the reference is pulling away.
  static constexpr double kLagM = 0.10;
  /// A free vehicle backing off at Table I speeds moves off at 0.1-0.5 m/s.
  static constexpr double kStillMps = 0.05;
  /// A pull the free vehicle never feels (gusts are < 0.5 N along the normal).
  static constexpr double kPullN = 1.0;
  /// The twist pries a hood off within ~1 s; 2 s is no release.
  static constexpr double kSustainS = 2.0;

  /// The speed off the surface is low-passed over this: raw odometry
  /// velocity noise (x3 on a poorer estimator) crosses kStillMps on many
  /// samples of a vehicle held still, and the 2 s never held (campaign seed
  /// 4121: 9 N of pull on a held hood for 20 s, unseen).
  static constexpr double kSpeedFilterS = 0.25;

  HeldProbeDetector(const VehicleInfo& v) : tip_body_(v.probe_tip_body) {}
  void reset() {
    since_ = -1.0;
    t_prev_ = -1.0;
  }

  [[nodiscard]] std::optional<Fault> update(const Sample& s) {
    if (!s.has_target || contactWanted(s)) {
      since_ = -1.0;
      return std::nullopt;
    }
    const Eigen::Vector3d& n = s.target_normal;
    const Eigen::Vector3d tip = s.tel->pose.transform(tip_body_);
    const Eigen::Vector3d tip_nom = Pose::fromYaw(s.p_nominal, s.nominal_yaw_rad).transform(tip_body_);
    const double d = n.dot(tip - s.target_position);
    const double d_nom = n.dot(tip_nom - s.target_position);
    const double pull = -n.dot(s.force_est_world);
    const double v_raw = n.dot(s.tel->twist.linear_world);
    if (t_prev_ < 0.0 || !std::isfinite(v_off_)) {
      v_off_ = v_raw;
    } else if (std::isfinite(v_raw)) {
      const double dt = std::clamp(s.t_s - t_prev_, 0.0, 0.1);
      v_off_ += dt / (kSpeedFilterS + dt) * (v_raw - v_off_);
    }
    t_prev_ = s.t_s;
    const double v_off = v_off_;
    if (!(d_nom - d > kLagM && v_off < kStillMps && pull > kPullN)) {
      since_ = -1.0;
      return std::nullopt;
    }
    if (since_ < 0.0) since_ = s.t_s;
    if (s.t_s - since_ < kSustainS) return std::nullopt;
    return Fault{Detector::HeldProbe,
                 fmt::format("probe held: tip {:.3f} m off the surface while the reference is "
                             "{:.2f} m off, pulling {:.1f} N, for {:.1f} s",
                             d, d_nom, pull, s.t_s - since_),
                 s.t_s};
  }

  /// Pull along the target normal toward the surface (N), for the release.
  [[nodiscard]] static double pullN(const Sample& s) { return -s.target_normal.dot(s.force_est_world); }

 private:
  Eigen::Vector3d tip_body_;
  double since_ = -1.0;
  double t_prev_ = -1.0;
  double v_off_ = 0.0;  ///< low-passed speed off the surface
};

}  // namespace aerondt::mission::supervisor
