// Inner-loop identification: the commercial flight controller's roll/pitch
// response to the thrust direction it is commanded, as a second-order system
// behind a dead time,
//   tilt(s) / tilt_cmd(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2) * exp(-s tau),
// fitted to a recording (the <Identify/> step's excitation, or ordinary
// flight) by output error: every candidate model is simulated on the
// recorded command and scored by the squared difference to the recorded
// tilt, a coarse grid first, then a local refinement. Output error, unlike
// an equation-error (ARX) least squares, is not biased by the attitude
// noise. `tau` lumps everything between the command and the measured tilt:
// transport, the motors' lag, the attitude estimate's age; `positionLoopMargins`
// then gives the phase margin a PD position loop has on that model.
#pragma once

#include "aerondt/core/status.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <span>

namespace aerondt::calibration {

/// What the identification found (or what a datasheet says).
struct InnerLoopModel {
  double bandwidth_radps = 14.0;  ///< natural frequency wn
  double damping = 0.8;           ///< damping ratio zeta
  double delay_s = 0.0;           ///< dead time tau, command to measured tilt
};

/// One control tick: the tilt commanded and the tilt measured, both as the
/// horizontal components of the thrust axis in the heading frame (x forward,
/// y left; small angles: pitch-forward and roll-left tilt in rad).
struct TiltSample {
  double t_s = 0.0;
  Eigen::Vector2d command = Eigen::Vector2d::Zero();
  Eigen::Vector2d measured = Eigen::Vector2d::Zero();
};

struct InnerLoopFitOptions {
  double min_bandwidth_radps = 3.0;  ///< search range
  double max_bandwidth_radps = 60.0;
  double min_damping = 0.3;
  double max_damping = 1.5;
  double max_delay_s = 0.2;
  double min_duration_s = 2.0;       ///< shorter recordings are refused
  /// The command must move: its rms (after the mean is removed) below this
  /// is no excitation (rad).
  double min_command_rms = 0.005;
};

struct InnerLoopFit {
  /// InvalidInput: too short, no excitation, non-finite or uneven samples.
  Status status = Status::internal("not identified");
  [[nodiscard]] bool ok() const { return status.ok(); }
  InnerLoopModel model;
  /// Share of the measured tilt's variance the model explains (both axes).
  double r2 = 0.0;
  double residual_rms_rad = 0.0;
  std::size_t samples = 0;
};

/// Fit the model to `samples` (time-ordered, about evenly spaced; a constant
/// offset per axis, the trim, is fitted too). Deterministic; no throw.
/// Cost: about 2000 simulations of the recording (~20 ms for 8 s at 200 Hz).
[[nodiscard]] InnerLoopFit fitInnerLoop(std::span<const TiltSample> samples,
                                        const InnerLoopFitOptions& options = {});

/// Simulate the model's tilt response to `command` sampled every dt_s
/// (first-order hold, the delay interpolated), starting at rest on the first
/// command. `out` must have command's size.
void simulateInnerLoop(const InnerLoopModel& model, double dt_s, std::span<const double> command,
                       std::span<double> out);

/// Phase lag (deg, positive) of `model` at w_radps: the second order's lag
/// plus w times the dead time.
[[nodiscard]] double innerLoopLagDeg(const InnerLoopModel& model, double w_radps);

/// Stability margins of the loop a PD position controller (a = kp e + kv de/dt,
/// per horizontal axis) closes through the inner loop: acceleration = g tilt,
/// so L(s) = (kp + kv s) / s^2 * inner(s) * exp(-s extra_delay_s).
struct LoopMargins {
  double phase_margin_deg = 0.0;    ///< at the gain crossover
  double crossover_radps = 0.0;
  double gain_margin_db = 0.0;      ///< at the first phase crossover (+inf if none)
  double phase_crossover_radps = 0.0;
  [[nodiscard]] bool stable() const { return phase_margin_deg > 0.0 && gain_margin_db > 0.0; }
};
/// `lead_s` > 0: the PD led by that much (the contact controller's
/// free_flight_lead, tiltLead), kp (1 + T s + T^2 s^2 / 2) + kv s (1 + T s)
/// in place of kp + kv s.
[[nodiscard]] LoopMargins positionLoopMargins(double kp, double kv, const InnerLoopModel& inner,
                                              double extra_delay_s = 0.0, double lead_s = 0.0);

}  // namespace aerondt::calibration
