// Test doubles for the runtime unit tests: a kinematic vehicle that tracks
// the controller's reference perfectly (telemetry = p_r), and a controller
// that follows trajectories and reports the force of a virtual wall spring at
// x = wall_x_m (normal -x) as its estimate. Every call is recorded so tick
// order and rates can be checked.
#pragma once

#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/interfaces/ndt_sensor.hpp"
#include "aerondt/interfaces/platform.hpp"

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace aerondt::test {

struct CallLog {
  std::vector<std::pair<char, double>> calls;  ///< (module letter, time)
  void add(char c, double t) { calls.emplace_back(c, t); }
  [[nodiscard]] int count(char c) const {
    int n = 0;
    for (const auto& [k, t] : calls) n += k == c;
    return n;
  }
};

class FakeController final : public InteractionController {
 public:
  explicit FakeController(CallLog* log) : log_(log) {}
  double wall_x_m = 1e9;        ///< virtual wall (normal -x), spring below
  double wall_k_npm = 30.0;
  double probe_x_m = 0.25;      ///< VehicleInfo default probe tip
  Eigen::Vector3d extra_force = Eigen::Vector3d::Zero();

  [[nodiscard]] ControllerRates rates() const override { return {}; }
  void setVehicle(const VehicleInfo& v) override { probe_x_m = v.probe_tip_body.x(); }
  void setTrajectory(const SampledTrajectory& traj, double t0_s) override {
    traj_ = traj;
    t0_ = t0_s;
    has_traj_ = true;
    s_.trajectory_finished = false;
  }
  void hold(const ReferenceState& st) override {
    has_traj_ = false;
    s_.nominal = st;
    s_.nominal.velocity.setZero();
    s_.reference = s_.nominal;
    s_.trajectory_finished = true;
  }
  void enableAdmittance(bool on) override { s_.admittance_enabled = on; }
  void beginBiasEstimation() override { ++bias_begin; }
  void endBiasEstimation() override { ++bias_end; }
  void updateEstimator(const Telemetry& tel) override {
    log_->add('E', tel.t_s);
    const double tip_x = s_.reference.position.x() + probe_x_m;
    const double pen = tip_x - wall_x_m;
    s_.force_estimate_world = extra_force;
    if (pen > 0) s_.force_estimate_world.x() -= wall_k_npm * pen;
  }
  void updateReference(double t_s) override {
    log_->add('R', t_s);
    if (has_traj_) {
      s_.nominal = traj_.at(t_s - t0_);
      s_.trajectory_finished = t_s - t0_ >= traj_.duration_s();
    }
    s_.reference = s_.nominal;
  }
  [[nodiscard]] Setpoint computeSetpoint(const Telemetry& tel) override {
    log_->add('S', tel.t_s);
    return {};
  }
  [[nodiscard]] const ControllerState& state() const override { return s_; }
  [[nodiscard]] double stiffnessAlong(const Eigen::Vector3d&) const override { return 30.0; }

  int bias_begin = 0, bias_end = 0;

 private:
  CallLog* log_;
  ControllerState s_;
  SampledTrajectory traj_;
  double t0_ = 0.0;
  bool has_traj_ = false;
};

class FakePlatform final : public Platform {
 public:
  FakePlatform(CallLog* log, const FakeController* ctrl, bool truth)
      : log_(log), ctrl_(ctrl), truth_(truth) {
    tel_.pose.position = {0.5, 0.0, 1.4};
  }
  bool ndt_contact_needed = true;  ///< readings only while pressing > 0.5 N
  double thickness_mm = 3.0;
  /// When set, the body stays here instead of following the reference (a
  /// vehicle lagging its reference).
  std::optional<Eigen::Vector3d> pinned_at;
  /// When set, the body rests on a floor at this height instead of
  /// following the reference below it; `z_noise_m` jitters its odometry.
  std::optional<double> floor_z;
  double z_noise_m = 0.0;
  /// The body this long behind its reference's vertical motion (a vehicle
  /// lagging a descent: the reference's vertical speed times this) ...
  double lag_s = 0.0;
  /// ... and, between these times, stopped where it was (a pause mid-air).
  std::optional<std::pair<double, double>> pause_s;
  bool armed = true;
  /// When set, a one-zone range sensor along the probe (body x, from 0.1 m
  /// ahead of the body) sees a wall at this x (yaw 0 assumed).
  std::optional<double> range_wall_x;
  /// When set, the reading at a time (nullopt: a lost A-scan) in place of thickness_mm.
  std::function<std::optional<double>(double t_s)> reading_at;

  [[nodiscard]] VehicleInfo info() const override {
    VehicleInfo v;
    v.name = "fake";
    v.simulated = true;
    if (range_wall_x) {
      v.range_zones = 1;
      v.range_max_m = 4.0;
    }
    return v;
  }
  [[nodiscard]] double update_rate_hz() const override { return 1000.0; }
  void update(double t_s) override {
    log_->add('P', t_s);
    tel_.t_s = t_s;
    if (started_) {
      const ReferenceState& r = ctrl_->state().reference;
      Eigen::Vector3d p = pinned_at.value_or(r.position - Eigen::Vector3d(0, 0, lag_s * r.velocity.z()));
      Eigen::Vector3d v = pinned_at ? Eigen::Vector3d::Zero() : r.velocity;
      if (pause_s && t_s >= pause_s->first && t_s < pause_s->second) {
        p = tel_.pose.position;
        v.setZero();
      }
      if (floor_z && p.z() < *floor_z) {
        p.z() = *floor_z;
        v.z() = 0.0;
      }
      // A sawtooth of +-z_noise_m over 0.4 s (odometry wandering on the floor).
      if (z_noise_m > 0.0) p.z() += z_noise_m * (2.0 * (t_s / 0.4 - std::floor(t_s / 0.4)) - 1.0);
      tel_.pose = Pose::fromYaw(p, r.yaw_rad);
      tel_.twist.linear_world = v;
      if (range_wall_x) {
        RangeFrame& f = tel_.range;
        f.t_s = t_s;
        f.zones = 1;
        f.origin_body = {0.1, 0.0, 0.0};
        f.direction_body[0] = Eigen::Vector3d::UnitX();
        const double d = *range_wall_x - (p.x() + 0.1);
        f.range_m[0] = d >= 0.02 && d <= 4.0 ? d : std::nan("");
      }
    }
    started_ = true;
  }
  [[nodiscard]] const Telemetry& telemetry() const override { return tel_; }
  void command(const Setpoint& sp) override {
    log_->add('C', sp.t_s);
    ++commands;
  }
  Status setArmed(bool on) override {
    armed = on;
    return {};
  }
  Status dispenseCouplant(double) override {
    ++couplant;
    return {};
  }
  [[nodiscard]] std::optional<RawNdtReading> takeNdtReading() override {
    RawNdtReading r;
    r.t_s = tel_.t_s;
    const double push = -ctrl_->state().force_estimate_world.x();
    const std::optional<double> th = reading_at ? reading_at(tel_.t_s) : thickness_mm;
    if (th && (!ndt_contact_needed || push > 0.5)) r.samples = {static_cast<float>(*th)};
    return r;
  }
  [[nodiscard]] std::optional<GroundTruth> groundTruth() const override {
    if (!truth_) return std::nullopt;
    GroundTruth g;
    g.t_s = tel_.t_s;
    g.pose = tel_.pose;
    g.thickness_truth_mm = thickness_mm;
    g.probe_in_contact = -ctrl_->state().force_estimate_world.x() > 0.0;
    return g;
  }
  int commands = 0, couplant = 0;

 private:
  CallLog* log_;
  const FakeController* ctrl_;
  bool truth_;
  bool started_ = false;
  Telemetry tel_;
};

/// Valid when the reading has a sample; good and stable after 3 in a row.
class FakeNdt final : public NdtSensor {
 public:
  void reset() override { run_ = 0; }
  NdtMeasurement process(const RawNdtReading& raw) override {
    NdtMeasurement m;
    m.t_s = raw.t_s;
    m.valid = !raw.samples.empty();
    run_ = m.valid ? run_ + 1 : 0;
    m.good_and_stable = run_ >= 3;
    m.thickness_mm = m.valid ? raw.samples[0] : 0.0;
    m.quality = m.valid ? 0.9 : 0.0;
    return m;
  }

 private:
  int run_ = 0;
};

}  // namespace aerondt::test
