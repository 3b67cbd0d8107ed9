// Identify: a short excitation in free flight that identifies the inner
// loop the controller flies through (issue 17). The reference wobbles about
// the hold position, forward and sideways at once, along two exponential
// chirps (forward sweeping up from min_freq to max_freq, sideways sweeping
// down, so the two are uncorrelated) of constant acceleration amplitude up to
// a bound on the tilt rate, tapered in and out, and cut short if the
// vehicle answers with rates beyond abort_rate; the controller records the commanded and measured
// tilt meanwhile, on its robust gains, and at the end fits the inner loop
// and schedules its gains from the model (InteractionController::
// endIdentification). The runtime runs one at mission start unless the
// mission has its own <Identify> or identify="false".
//
// Outcome: success with an `identification` event (model, fit, gains, phase
// margin, pivot compensation) also when the controller does not identify or
// the fit is not trusted (then it says so and the controller keeps safe
// gains); failure `vehicle_outside_envelope` when the controller refuses
// contact on the identified vehicle.
#include "step_base.hpp"
#include "steps.hpp"

#include <fmt/format.h>

#include <cmath>

namespace aerondt::mission::detail {

namespace {

class Identify final : public StepBase {
 public:
  explicit Identify(const ParamSet& p) : StepBase("Identify", p, false) {}

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    InteractionController& c = ctx.controller();
    c.enableAdmittance(false);
    cut_ = false;
    exciting_ = false;
    quiet_since_.reset();
    supported_ = c.beginIdentification();
    if (!supported_) {
      ctx.event("identification", "the controller does not identify its inner loop: skipped");
      return std::nullopt;
    }
    holdHere(ctx);  // first settle: the start's own transient is no response to measure
    return std::nullopt;
  }

  StepResult onTick(MissionContext& ctx) override {
    if (!supported_) return StepResult::success();
    InteractionController& c = ctx.controller();
    if (!exciting_) {
      const bool quiet = tiltRate(ctx) < params().real("quiet_rate_radps");
      if (!quiet) quiet_since_.reset();
      if (quiet && !quiet_since_) quiet_since_ = ctx.now_s();
      const bool settled = quiet_since_ && ctx.now_s() - *quiet_since_ >= 0.5;
      if (!settled && elapsed_s(ctx) < params().real("max_settle_s")) return StepResult::running();
      exciting_ = true;
      (void)c.beginIdentification();  // the recording starts with the excitation
      c.setTrajectory(excitation(c.state().nominal), ctx.now_s());
      return StepResult::running();
    }
    // The vehicle answers more than a healthy inner loop would (a resonance
    // near the chirp, a position loop with little margin): stop exciting at
    // once, well before the supervisor's oscillation detector, and fit what
    // was recorded.
    const double rate = tiltRate(ctx);
    if (!cut_ && !c.state().trajectory_finished && std::isfinite(rate) &&
        rate > params().real("abort_rate_radps")) {
      cut_ = true;
      holdHere(ctx);
      ctx.event("identification", fmt::format("excitation cut short after {:.1f} s: roll/pitch "
                                              "rate {:.2f} rad/s > {:.2f} rad/s",
                                              elapsed_s(ctx), rate,
                                              params().real("abort_rate_radps")));
    }
    if (!c.state().trajectory_finished) {
      finished_at_.reset();
      return StepResult::running();
    }
    if (!finished_at_) finished_at_ = ctx.now_s();
    if (ctx.now_s() - *finished_at_ < params().real("settle_s")) return StepResult::running();
    const InnerLoopIdentification r = c.endIdentification();
    const auto& m = r.fit.model;
    const std::string fit =
        r.fit.ok() ? fmt::format("inner loop {:.1f} rad/s, damping {:.2f}, delay {:.0f} ms (fit r2 "
                                 "{:.2f} over {} samples)",
                                 m.bandwidth_radps, m.damping, 1e3 * m.delay_s, r.fit.r2,
                                 r.fit.samples)
                   : "no model: " + r.fit.status.reason();
    ctx.event("identification",
              fmt::format("{}; gains {}, phase margin {:.1f} deg at {:.2f} rad/s, gain margin "
                          "{:.1f} dB; pivot compensation {}{}",
                          fit, r.gains, r.margins.phase_margin_deg, r.margins.crossover_radps,
                          r.margins.gain_margin_db, r.pivot_compensation ? "on" : "off",
                          r.contact_allowed ? "" : "; contact refused: " + r.refusal));
    if (!r.contact_allowed) return fail(ctx, "vehicle_outside_envelope: " + r.refusal);
    return StepResult::success();
  }

  [[nodiscard]] std::string timeoutReason() const override { return "identify_timeout"; }

  /// Measured roll/pitch rate magnitude (gyro), rad/s.
  [[nodiscard]] static double tiltRate(const MissionContext& ctx) {
    const Eigen::Vector3d& w = ctx.telemetry().twist.angular_body;
    return std::hypot(w.x(), w.y());
  }

  /// The excitation about `centre` (position and heading kept), sampled at
  /// 200 Hz; velocity and acceleration by central differences of the position.
  [[nodiscard]] SampledTrajectory excitation(const ReferenceState& centre) const {
    const double T = params().real("duration_s");
    const double a = params().real("accel_mps2");
    const double w0 = params().real("min_freq_radps");
    const double w1 = std::max(params().real("max_freq_radps"), w0 * 1.01);
    const double rate = params().real("max_rate_radps");
    const double taper = 0.15 * T;
    const double k = std::log(w1 / w0);
    auto chirp = [&](double t, bool up) {  // position of one axis
      const double u = up ? t : T - t;
      const double w = w0 * std::exp(k * u / T);
      double phase = w0 * T / k * (std::exp(k * u / T) - 1.0);
      if (!up) phase = -phase;
      double win = 1.0;
      if (t < taper) win = 0.5 - 0.5 * std::cos(M_PI * t / taper);
      if (t > T - taper) win = 0.5 - 0.5 * std::cos(M_PI * (T - t) / taper);
      // Acceleration amplitude a, but no more tilt rate than max_rate (the
      // supervisor's oscillation detector watches the rates).
      const double acc = std::min(a, kGravity * rate / w);
      return win * acc / (w * w) * std::sin(phase);
    };
    SampledTrajectory tr;
    tr.dt_s = 0.005;
    const auto n = static_cast<std::size_t>(std::ceil(T / tr.dt_s)) + 1;
    const double c = std::cos(centre.yaw_rad), s = std::sin(centre.yaw_rad);
    auto pos = [&](double t) {
      t = std::clamp(t, 0.0, T);
      const double f = chirp(t, true), l = chirp(t, false);
      return Eigen::Vector3d(c * f - s * l, s * f + c * l, 0.0);
    };
    tr.samples.resize(n);
    const double h = tr.dt_s;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) * h;
      ReferenceState& r = tr.samples[i];
      r.position = centre.position + pos(t);
      r.velocity = (pos(t + h) - pos(t - h)) / (2.0 * h);
      r.acceleration = (pos(t + h) - 2.0 * pos(t) + pos(t - h)) / (h * h);
      r.yaw_rad = centre.yaw_rad;
    }
    tr.samples.back().velocity.setZero();
    tr.samples.back().acceleration.setZero();
    return tr;
  }

  bool supported_ = false;
  bool exciting_ = false;
  bool cut_ = false;
  std::optional<double> quiet_since_;
  std::optional<double> finished_at_;
};

}  // namespace

std::vector<ParamDecl> identifyParams() {
  return {
      ParamDecl::real("duration_s", 6.0, "s", "length of the excitation", 2.0, 10.0),
      ParamDecl::real("accel_mps2", 0.6, "m/s^2",
                      "acceleration amplitude of the excitation (1 m/s^2: ~6 deg of tilt, at most "
                      "a / min_freq^2 of travel)",
                      0.1, 3.0),
      ParamDecl::real("max_rate_radps", 0.15, "rad/s",
                      "bound on the excitation's tilt rate (above min_freq the acceleration "
                      "amplitude falls as 1/frequency; the supervisor's oscillation detector trips "
                      "at 0.6 rad/s)",
                      0.05, 2.0),
      ParamDecl::real("quiet_rate_radps", 0.1, "rad/s",
                      "the excitation starts once the roll/pitch rate has stayed below this for "
                      "0.5 s (the start's own transient is not measured) ...",
                      0.01, 5.0),
      ParamDecl::real("max_settle_s", 4.0, "s", "... or after this at the latest", 0.0, 30.0),
      ParamDecl::real("abort_rate_radps", 0.4, "rad/s",
                      "a measured roll/pitch rate above this ends the excitation at once (hold); "
                      "the fit uses what was recorded, and a recording too short for it leaves "
                      "the controller on its robust gains",
                      0.05, 5.0),
      ParamDecl::real("min_freq_radps", 6.0, "rad/s", "lowest frequency of the chirps", 0.5, 50.0),
      ParamDecl::real("max_freq_radps", 25.0, "rad/s", "highest frequency of the chirps", 1.0, 100.0),
      ParamDecl::real("settle_s", 0.5, "s", "recorded after the excitation, holding", 0.0, 5.0),
      ParamDecl::real("timeout_s", 20.0, "s", "fails with identify_timeout after this", 1.0, 600.0),
  };
}

std::unique_ptr<MissionStep> makeIdentify(const ParamSet& p) {
  return std::make_unique<Identify>(p);
}

}  // namespace aerondt::mission::detail
