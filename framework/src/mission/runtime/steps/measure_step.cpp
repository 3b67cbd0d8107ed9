// Perform Measurement (paper state 5): dispense couplant, feed every raw
// reading of the payload to the NdtSensor, and succeed once the readings have
// been "good and stable" for hold_s, with no break longer than max_gap_s (a
// turbulent contact drops single readings while the wall reads the same on
// both sides of the gap; the readings of the run must agree within
// max_spread_mm); the recorded thickness is the median of that stable run. While measuring, the contact is watched: a
// force along the normal below lost_threshold_n for lost_debounce_s is
// contact_lost, above max_force_n is force_limit.
#include "../slip_watch.hpp"
#include "step_base.hpp"
#include "steps.hpp"

#include "aerondt/interfaces/ndt_sensor.hpp"
#include "aerondt/interfaces/platform.hpp"
#include "aerondt/mission/builtin_steps.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace aerondt::mission::detail {

namespace {

class Measure final : public StepBase {
 public:
  explicit Measure(const ParamSet& p) : StepBase("Measure", p, true) { run_.reserve(512); }

 private:
  std::optional<std::string> onStart(MissionContext& ctx) override {
    if (!target()) return "no_target: Measure needs a current target";
    if (!ctx.ndtSensor()) return "no_ndt_sensor: the mission declares no NDT sensor";
    ctx.ndtSensor()->reset();
    (void)ctx.platform().takeNdtReading();  // drop a reading taken before this contact
    stable_since_.reset();
    low_since_.reset();
    gap_since_.reset();
    gaps_ = 0;
    gap_s_ = 0.0;
    contact_dist_ = 0.0;
    if (auto cp = blackboardValue<Eigen::Vector3d>(ctx, bb::kContactPoint)) {
      contact_dist_ = tipDistance(*target(), *cp);
      slip_.start(*cp, target()->normal, ctx.now_s());
    } else {
      slip_.start(tipFromPose(ctx.telemetry().pose, ctx.vehicle()), target()->normal, ctx.now_s());
    }
    slip_.seatAt(target()->position);
    surface_.start();
    run_.clear();
    // Keep regulating the contact force (explicit force_n, else the one
    // MoveForward regulated).
    double fd = params().real("force_n");
    if (!(fd > 0.0)) fd = regulatedContactForceN(ctx).value_or(0.0);
    trim_ = ForceTrim{};
    if (fd > 0.0) {
      trim_.start(ctx, fd, params().real("force_trim_mpns"), params().real("max_trim_m"));
    }
    last_reason_ = "no reading";
    readings_ = 0;
    recouples_ = 0;
    poor_since_.reset();
    if (const double ml = params().real("couplant_ml"); ml > 0.0) {
      if (const Status s = ctx.platform().dispenseCouplant(ml); s.ok()) {
        ctx.event("couplant", "dispensed " + std::to_string(ml) + " ml");
      } else {
        ctx.event("warning", "couplant_failed: " + s.toString());
      }
    }
    return std::nullopt;
  }

  /// Couplant again when the probe is pressed but reads no good echo train
  /// for recouple_after_s: every lift-off leaves part of the film on the
  /// wall, so a contact that bounces in turbulence runs the probe dry.
  void recouple(MissionContext& ctx, double force_n, const NdtMeasurement& m) {
    const double ml = params().real("recouple_ml");
    const int most = static_cast<int>(params().integer("max_recouples"));
    if (m.good_and_stable || !(ml > 0.0) || recouples_ >= most) {
      poor_since_.reset();
      return;
    }
    if (force_n < params().real("lost_threshold_n")) return;  // not pressed: no start, no restart
    if (!poor_since_) poor_since_ = ctx.now_s();
    const double poor_s = ctx.now_s() - *poor_since_;
    if (poor_s < params().real("recouple_after_s")) return;
    poor_since_.reset();
    ++recouples_;
    const std::string why =
        fmt::format("{:.1f} s pressed without a good reading ({})", poor_s, m.reason.empty() ? "not stable" : m.reason);
    if (const Status s = ctx.platform().dispenseCouplant(ml); s.ok()) {
      ctx.event("couplant", fmt::format("dispensed {:g} ml again ({} of {}): {}", ml, recouples_, most, why));
    } else {
      ctx.event("warning", "couplant_failed: " + s.toString() + " (again after " + why + ")");
      recouples_ = most;  // an empty tank stays empty
    }
  }

  StepResult onTick(MissionContext& ctx) override {
    const Target& t = *target();
    const double f = forceAlongNormal(ctx, t);
    if (f > params().real("max_force_n")) {
      return fail(ctx, "force_limit: " + std::to_string(f) + " N along the normal", true);
    }
    const double slip = slip_.press(tipFromPose(ctx.telemetry().pose, ctx.vehicle()), ctx.now_s(),
                                    f, params().real("lost_threshold_n"),
                                    2.0 * params().real("lost_threshold_n"));
    if (slip > params().real("max_slip_m")) {
      return fail(ctx, slippedReason(slip), false);  // a sliding tip is not held: straight back
    }
    if (auto why = probeSlidOff(ctx, t, surface_, params().real("range_lost_m"))) {
      return fail(ctx, *why, false);
    }
    // Lost: no force and the probe further in than where it touched (a magnet
    // holding the probe at zero push is still contact).
    const double beyond =
        contact_dist_ - tipDistance(t, tipFromPose(ctx.telemetry().pose, ctx.vehicle()));
    if (f < params().real("lost_threshold_n") && beyond > params().real("lost_travel_m")) {
      if (!low_since_) low_since_ = ctx.now_s();
      if (ctx.now_s() - *low_since_ >= params().real("lost_debounce_s")) {
        return fail(ctx, "contact_lost: force " + std::to_string(f) + " N along the normal", false);
      }
    } else {
      low_since_.reset();
    }
    trim_.update(ctx, t);
    if (auto raw = ctx.platform().takeNdtReading()) {
      const NdtMeasurement m = ctx.ndtSensor()->process(*raw);
      publish(ctx, m);
      recouple(ctx, f, m);
      if (m.good_and_stable) {
        if (!stable_since_ || !agreesWithRun(m)) {
          stable_since_ = ctx.now_s();
          run_.clear();
          gaps_ = 0;
          gap_s_ = 0.0;
        } else if (gap_since_) {
          ++gaps_;
          gap_s_ += ctx.now_s() - *gap_since_;
        }
        gap_since_.reset();
        run_.push_back(m);
      } else {
        if (!gap_since_) gap_since_ = ctx.now_s();
        if (ctx.now_s() - *gap_since_ > params().real("max_gap_s")) {
          stable_since_.reset();
          run_.clear();
        }
        last_reason_ = m.reason.empty() ? "not stable" : m.reason;
      }
    }
    if (stable_since_ && !gap_since_ && ctx.now_s() - *stable_since_ >= params().real("hold_s") &&
        !run_.empty()) {
      if (gaps_ > 0) {
        ctx.event("ndt_gaps", fmt::format("stable run of {:.2f} s with {} dropout(s), {:.2f} s in all (each at most max_gap_s {:.2f} s)",
                                          ctx.now_s() - *stable_since_, gaps_, gap_s_,
                                          params().real("max_gap_s")));
      }
      ctx.reportMeasurement(summarize());
      return StepResult::success();
    }
    return StepResult::running();
  }

  [[nodiscard]] std::string timeoutReason() const override {
    return "unstable_measurement: no good and stable run of the required length (" +
           last_reason_ + ", " + std::to_string(readings_) + " readings)";
  }

  void publish(MissionContext& ctx, const NdtMeasurement& m) {
    ++readings_;
    auto& b = ctx.blackboard();
    b[bb::kNdtSeq] = static_cast<std::int64_t>(readings_);
    b[bb::kNdtValid] = m.valid;
    b[bb::kNdtGoodStable] = m.good_and_stable;
    b[bb::kNdtThicknessMm] = m.thickness_mm;
  }

  /// Whether a stable reading reads the same wall as the run so far.
  [[nodiscard]] bool agreesWithRun(const NdtMeasurement& m) const {
    if (run_.empty()) return true;
    const auto [lo, hi] = std::minmax_element(
        run_.begin(), run_.end(),
        [](const NdtMeasurement& a, const NdtMeasurement& b) { return a.thickness_mm < b.thickness_mm; });
    const double spread = std::max(hi->thickness_mm, m.thickness_mm) - std::min(lo->thickness_mm, m.thickness_mm);
    return spread <= params().real("max_spread_mm");
  }

  /// Median thickness and mean quality of the stable run.
  [[nodiscard]] NdtMeasurement summarize() {
    NdtMeasurement out = run_.back();
    std::vector<double> th;
    th.reserve(run_.size());
    double q = 0.0;
    for (const auto& m : run_) {
      th.push_back(m.thickness_mm);
      q += m.quality;
    }
    std::nth_element(th.begin(), th.begin() + static_cast<std::ptrdiff_t>(th.size() / 2), th.end());
    out.thickness_mm = th[th.size() / 2];
    out.quality = q / static_cast<double>(run_.size());
    out.good_and_stable = true;
    out.valid = true;
    return out;
  }

  std::optional<double> stable_since_;
  std::optional<double> low_since_;
  std::optional<double> gap_since_;  ///< first not-good reading of the current gap
  std::optional<double> poor_since_;  ///< pressed without a good reading since
  int recouples_ = 0;
  int gaps_ = 0;                     ///< dropouts bridged in the current run
  double gap_s_ = 0.0;
  ForceTrim trim_;
  double contact_dist_ = 0.0;  ///< probe tip from the surface plane at contact
  SlipWatch slip_;
  SurfaceWatch surface_;
  std::vector<NdtMeasurement> run_;
  std::string last_reason_;
  long readings_ = 0;
};

}  // namespace

std::vector<ParamDecl> measureParams() {
  return {
      ParamDecl::real("hold_s", 4.0, "s", "good and stable for this long, with no break longer than max_gap_s", 0.1, 60.0),
      ParamDecl::real("max_gap_s", 0.4, "s", "a stable run goes on across a dropout of good-and-stable readings this short (a single lost A-scan costs the sensor's window to refill: 0.3 s at 20 Hz; 0: no dropout at all)", 0.0, 5.0),
      ParamDecl::real("max_spread_mm", 0.04, "mm", "the readings of one stable run agree within this (else the run restarts at the reading that disagrees)", 0.0, 10.0),
      ParamDecl::real("couplant_ml", 0.5, "ml", "couplant dispensed at the start (0: none)", 0.0, 10.0),
      ParamDecl::real("recouple_ml", 0.35, "ml", "couplant dispensed again when the probe has been pressed for recouple_after_s without a good-and-stable reading (each lift-off leaves part of the film on the wall; 0: never again)", 0.0, 10.0),
      ParamDecl::real("recouple_after_s", 1.0, "s", "... that long since the first reading taken pressed without a good one (a good reading restarts it; a reading off the surface neither starts nor restarts it)", 0.1, 60.0),
      ParamDecl::integer("max_recouples", 5, "at most this many extra doses per contact", 0, 100),
      ParamDecl::real("force_n", 0.0, "N", "contact force regulated while measuring (0: the one MoveForward regulated)", 0.0, 20.0),
      ParamDecl::real("force_trim_mpns", 0.03, "m/(N s)", "outer force loop: nominal depth trim rate per N of force error (0: off)", 0.0, 1.0),
      ParamDecl::real("max_trim_m", 0.04, "m", "bound of that depth trim", 0.0, 0.2),
      ParamDecl::real("max_force_n", 8.0, "N", "force_limit above this force along the normal", 0.5, 50.0),
      ParamDecl::real("lost_threshold_n", 0.3, "N", "contact_lost below this force along the normal", 0.0, 20.0),
      ParamDecl::real("lost_debounce_s", 0.3, "s", "... for this long", 0.0, 5.0),
      ParamDecl::real("lost_travel_m", 0.02, "m", "... with the probe this far beyond the contact point", 0.0, 0.5),
      ParamDecl::real("max_slip_m", 0.04, "m", "slipped when the probe tip (odometry, 0.5 s low-pass) has slid this far along the surface from where it touched", 0.005, 1.0),
      rangeLostParam(),
      ParamDecl::real("standoff_m", 0.5, "m", "back-off distance on failure", 0.1, 5.0),
      ParamDecl::real("timeout_s", 20.0, "s", "fails with unstable_measurement after this", 1.0, 600.0),
  };
}

std::unique_ptr<MissionStep> makeMeasure(const ParamSet& p) { return std::make_unique<Measure>(p); }

}  // namespace aerondt::mission::detail
