// Behaviour-tree execution of a validated mission on a StepRuntime. Steps run
// one at a time to completion (the runtime ticks them); control flow, time
// limits, guards, per-target report rows and resume live here.
#include "aerondt/mission/runner.hpp"

#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/mission/feasibility.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/mission/sorties.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <optional>

namespace aerondt::mission {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct NodeResult {
  bool ok = true;
  std::string reason;
  std::string failed_step;  ///< element of the step that failed, "" if none
  bool guard = false;       ///< ended by a guard breach
  StatusCode code = StatusCode::Ok;  ///< why it failed (RunOutcome::status)
  static NodeResult success() { return {}; }
  static NodeResult failure(std::string why, std::string step = {},
                            StatusCode code = StatusCode::Aborted) {
    return {false, std::move(why), std::move(step), false, code};
  }
};

struct ExecCtx {
  double deadline_s = kInf;    ///< from enclosing Timeouts, mission time
  double deadline_limit_s = 0;  ///< `seconds` of the Timeout that set it
};

/// What guards see and record; shared with the lambdas the runtime stores.
struct GuardState {
  bool enabled = true;
  std::string step;  ///< running step element
  std::uint64_t step_seq = 0;  ///< counts step starts (per-step guard state)
  std::optional<std::string> breach;
  BreachAction action = BreachAction::BackOff;
  double mission_start_s = 0.0;
};

/// The vehicle could not get to the target (as opposed to a failed contact or
/// measurement, or a guard that fired on the way).
bool isUnreachableFailure(const NodeResult& r) {
  if (r.guard) return false;
  if (r.failed_step == "Approach") return true;
  for (const char* w : {"unreachable", "no path", "no_solution", "invalid_goal"})
    if (r.reason.find(w) != std::string::npos) return true;
  return false;
}

}  // namespace

struct MissionRunner::Impl {
  const Mission& m;
  const plugin::Registry& reg;
  StepRuntime& rt;
  std::vector<Target> targets;
  RunOptions opt;

  std::shared_ptr<GuardState> gs = std::make_shared<GuardState>();
  bool stop = false;
  bool abort = false;
  bool return_home = false;
  std::string abort_reason;
  StatusCode abort_code = StatusCode::Aborted;
  std::map<std::string, ReportRow> rows;  ///< by target id
  std::map<std::string, ReportRow> previous;
  bool foreach_complete = false;
  bool saw_foreach = false;
  RunProgress progress;
  std::optional<ContactManeuver> maneuver;
  std::unique_ptr<SortieKeeper> sorties;
  Pose home;  ///< where the mission started

  Impl(const Mission& mission, const plugin::Registry& r, StepRuntime& runtime,
       std::vector<Target> t, RunOptions o)
      : m(mission), reg(r), rt(runtime), targets(std::move(t)), opt(std::move(o)) {
    for (const auto& row : opt.previous_rows) previous[row.target_id] = row;
  }

  double now() { return rt.context().now_s(); }

  void emitProgress() {
    if (opt.progress) {
      progress.t_s = now();
      opt.progress(progress);
    }
  }

  bool pollStop() {
    if (!stop && opt.stop && opt.stop()) {
      stop = true;
      rt.context().event("stop", "stop requested by the user");
    }
    emitProgress();
    return stop || abort;
  }

  // ---------- guards
  void installGuards() {
    gs->mission_start_s = now();
    MissionContext* ctx = &rt.context();
    for (const auto& g : m.guards) {
      std::shared_ptr<GuardState> st = gs;
      const GuardDecl decl = g;
      // The first breach of a step is the one reported (and acted upon).
      auto record = [st, decl](std::string why, StatusCode code = StatusCode::Aborted) {
        if (!st->breach) {
          st->breach = fmt::format("guard <{}>: {}", decl.element, why);
          st->action = decl.action;
        }
        return Status(code, *st->breach);
      };
      Guard fn;
      switch (g.type) {
        case GuardDecl::Type::Geofence:
          fn = [st, decl, record](const MissionContext& c) -> Status {
            if (!st->enabled) return {};
            const Eigen::Vector3d p = c.telemetry().pose.position;
            if ((p.array() < decl.min.array()).any() || (p.array() > decl.max.array()).any()) {
              return record(fmt::format("vehicle at ({:.2f} {:.2f} {:.2f}) left the geofence",
                                        p.x(), p.y(), p.z()));
            }
            return {};
          };
          break;
        case GuardDecl::Type::MinClearance:
          // A step that starts closer than the limit (after contact work,
          // or a back-off cut short) may move away, never closer: its floor
          // is where it started, less 2 cm of map and odometry noise.
          struct Floor {
            std::uint64_t seq = 0;
            double m = 0.0;
          };
          fn = [st, decl, record, ctx,
                floor = std::make_shared<Floor>()](const MissionContext& c) -> Status {
            if (!st->enabled) return {};
            for (const auto& s : decl.exempt_steps)
              if (s == st->step) return {};
            ApproachPlanner* planner = ctx->planner();
            if (planner == nullptr) return {};
            const double d = planner->clearance(c.telemetry().pose.position, 2.0 * decl.value + 0.1);
            if (floor->seq != st->step_seq) {
              floor->seq = st->step_seq;
              floor->m = std::min(decl.value, d - 0.02);
            }
            if (d < floor->m) {
              if (floor->m < decl.value) {
                return record(fmt::format(
                    "clearance {:.2f} m is below {:.2f} m during <{}> (it started at {:.2f} m, "
                    "inside the limit, and came closer)",
                    d, decl.value, st->step, floor->m + 0.02));
              }
              return record(fmt::format("clearance {:.2f} m is below {:.2f} m during <{}>", d,
                                        decl.value, st->step));
            }
            return {};
          };
          break;
        case GuardDecl::Type::MaxForce:
          rt.setForceLimit(decl.value);
          fn = [st, decl, record, ctx](const MissionContext&) -> Status {
            if (!st->enabled) return {};
            const double f = ctx->controller().state().force_estimate_world.norm();
            if (f > decl.value) {
              return record(fmt::format("contact force {:.2f} N exceeds {:.2f} N during <{}>", f,
                                        decl.value, st->step));
            }
            return {};
          };
          break;
        case GuardDecl::Type::Battery:
          fn = [st, decl, record](const MissionContext& c) -> Status {
            if (!st->enabled) return {};
            const double b = c.telemetry().battery_fraction;
            if (b < decl.value) {
              return record(fmt::format("battery {:.0f}% is below {:.0f}%", 100 * b,
                                        100 * decl.value));
            }
            return {};
          };
          break;
        case GuardDecl::Type::TimeBudget:
          fn = [st, decl, record](const MissionContext& c) -> Status {
            if (!st->enabled) return {};
            const double t = c.now_s() - st->mission_start_s;
            if (t > decl.value) {
              return record(fmt::format("mission time {:.1f} s exceeds the budget of {:.1f} s", t,
                                        decl.value),
                            StatusCode::Timeout);
            }
            return {};
          };
          break;
      }
      rt.addGuard(g.element, std::move(fn));
    }
  }

  // ---------- nodes
  NodeResult exec(const Node& n, const ExecCtx& c) {
    if (stop) return NodeResult::failure("stopped by the user", {}, StatusCode::Cancelled);
    if (abort) return NodeResult::failure(abort_reason, {}, abort_code);
    switch (n.type) {
      case Node::Type::Sequence: return execSequence(n, c);
      case Node::Type::Fallback: {
        std::string reasons;
        for (const auto& child : n.children) {
          NodeResult r = exec(child, c);
          if (r.ok) return r;
          if (stop || abort) return r;
          reasons += (reasons.empty() ? "" : "; ") + r.reason;
        }
        return NodeResult::failure(fmt::format("every alternative of <Fallback> (line {}) "
                                               "failed: {}", n.loc.line, reasons));
      }
      case Node::Type::Retry: {
        NodeResult r;
        for (int a = 1; a <= n.attempts; ++a) {
          r = execSequence(n, c);
          if (r.ok || stop || abort) return r;
          rt.context().event("retry", fmt::format("attempt {} of {} failed: {}", a, n.attempts,
                                                  r.reason));
        }
        r.reason = fmt::format("failed {} attempts; last: {}", n.attempts, r.reason);
        return r;
      }
      case Node::Type::Timeout: {
        ExecCtx inner = c;
        const double d = now() + n.seconds;
        if (d < inner.deadline_s) {
          inner.deadline_s = d;
          inner.deadline_limit_s = n.seconds;
        }
        return execSequence(n, inner);
      }
      case Node::Type::Call: {
        auto p = m.procedures.find(n.procedure);
        if (p == m.procedures.end()) return NodeResult::failure("unknown procedure " + n.procedure);
        return execSequence(p->second, c);
      }
      case Node::Type::ForEachTarget: return execForEach(n, c);
      case Node::Type::Step: return execStep(n, c);
    }
    return NodeResult::failure("unknown node");
  }

  NodeResult execSequence(const Node& n, const ExecCtx& c) {
    for (const auto& child : n.children) {
      NodeResult r = exec(child, c);
      if (!r.ok) return r;
    }
    return NodeResult::success();
  }

  NodeResult execStep(const Node& n, const ExecCtx& c) {
    const plugin::ComponentInfo* info = reg.find<MissionStep>(n.element);
    std::unique_ptr<MissionStep> step;
    try {
      step = reg.create<MissionStep>(n.element, n.params);
    } catch (const std::exception& ex) {
      return NodeResult::failure(fmt::format("<{}> could not be created: {}", n.element, ex.what()),
                                 n.element);
    }
    if (!step) return NodeResult::failure(fmt::format("<{}> factory returned nothing", n.element), n.element);
    double timeout_s = m.step_timeout_s;
    if (info != nullptr) {
      for (const auto& d : info->params) {
        if (d.name != "timeout_s" || (d.type != ParamType::Double && d.type != ParamType::Int)) continue;
        ParamSet p = ParamSet::defaults({d});
        if (n.params.has("timeout_s")) p.set("timeout_s", n.params.values().at("timeout_s"));
        if (p.has("timeout_s")) timeout_s = p.real("timeout_s") + 0.5;  // the step's own reason first
      }
    }
    bool clipped = false;
    if (std::isfinite(c.deadline_s)) {
      const double remaining = c.deadline_s - now();
      if (remaining <= 0.0) {
        return NodeResult::failure(fmt::format("<Timeout seconds=\"{:g}\"> expired before <{}>",
                                               c.deadline_limit_s, n.element),
                                   n.element, StatusCode::Timeout);
      }
      if (remaining < timeout_s) {
        timeout_s = remaining;
        clipped = true;
      }
    }
    gs->step = n.element;
    ++gs->step_seq;
    gs->breach.reset();
    progress.step = n.element;
    emitProgress();
    const StepResult r = rt.run(*step, timeout_s, [this] { return pollStop(); });
    gs->step.clear();
    if (const Status why = rt.missionStop(); !why.ok() && !abort) {
      // The supervisor ended the mission and flew its response already.
      abort = true;
      abort_code = why.code();
      abort_reason = why.reason();
    }
    if (r.state == StepState::Success) return NodeResult::success();
    std::string reason;
    StatusCode code = r.status.ok() ? StatusCode::Aborted : r.status.code();
    if (gs->breach) {
      reason = *gs->breach;
      rt.context().event("guard", reason);
      rt.safeStop();
      if (gs->action == BreachAction::ReturnHome) {
        abort = true;
        return_home = true;
        abort_reason = reason + " (returning home)";
      }
    } else if (stop) {
      reason = fmt::format("stopped by the user during <{}>", n.element);
      code = StatusCode::Cancelled;
    } else if (clipped && now() >= c.deadline_s - 1e-6) {
      reason = fmt::format("<Timeout seconds=\"{:g}\"> expired during <{}>", c.deadline_limit_s,
                           n.element);
      code = StatusCode::Timeout;
    } else {
      const std::string& why = r.status.reason();
      reason = fmt::format("<{}>: {}", n.element, why.empty() ? "failed" : why);
    }
    NodeResult out = NodeResult::failure(reason, n.element, code);
    out.guard = gs->breach.has_value();
    return out;
  }

  // ---------- targets
  ReportRow rowFor(const Target& t) {
    ReportRow w;
    w.target_id = t.id;
    w.position = t.position;
    w.normal = t.normal;
    w.source = t.source;
    if (auto it = t.metadata.find("material"); it != t.metadata.end()) w.material = it->second;
    if (auto it = t.metadata.find("nominal_thickness_mm"); it != t.metadata.end()) {
      char* end = nullptr;
      const double v = std::strtod(it->second.c_str(), &end);
      if (end != it->second.c_str() && std::isfinite(v)) w.nominal_thickness_mm = v;
    }
    return w;
  }

  /// Why `t` is not flown: checkInspectable, then feasibility on the map.
  Status refusal(const Target& t) {
    if (Status why = checkInspectable(m, t); !why.ok()) return why;
    const std::shared_ptr<const WorldMap> map = rt.context().map();
    if (!m.targets.check_feasibility || !map) return {};
    FeasibilityOptions o;
    o.cage_margin_m = m.targets.cage_margin_m;
    o.probe_compression_m = m.targets.probe_compression_m;
    if (!maneuver) maneuver = contactManeuver(m, reg);
    return checkFeasible(*map, t, rt.context().vehicle(), *maneuver, o);
  }

  NodeResult execForEach(const Node& n, const ExecCtx& c) {
    saw_foreach = true;
    // Resume: targets measured already keep their row and are not flown again;
    // the order is planned over the others only.
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      auto prev = previous.find(targets[i].id);
      if (prev != previous.end() && prev->second.status == TargetStatus::Measured) {
        rows[targets[i].id] = prev->second;
      } else {
        todo.push_back(i);
      }
    }
    // Targets that cannot be inspected or are infeasible on the map are
    // reported before the tour is planned, and not flown.
    std::vector<std::size_t> flyable;
    for (std::size_t i : todo) {
      if (const Status why = refusal(targets[i]); !why.ok()) {
        ReportRow w = rowFor(targets[i]);
        w.status = TargetStatus::Unreachable;
        w.reason = why.reason();
        rt.context().event("target_done", fmt::format("{}: unreachable ({})", w.target_id, w.reason));
        finishRow(std::move(w));
      } else {
        flyable.push_back(i);
      }
    }
    todo = std::move(flyable);
    if (n.sorties.enabled) {
      if (!maneuver) maneuver = contactManeuver(m, reg);
      int last = 0;
      for (const auto& [id, row] : previous) last = std::max(last, row.sortie);
      sorties = std::make_unique<SortieKeeper>(n.sorties, rt.context(), *maneuver, home, last + 1);
    }
    std::vector<Target> todo_targets;
    for (std::size_t i : todo) todo_targets.push_back(targets[i]);
    const auto order = orderTargets(todo_targets, n.order, rt.context().telemetry().pose.position);
    progress.target_count = static_cast<int>(targets.size());
    int k = static_cast<int>(targets.size() - todo.size());
    for (std::size_t oi : order) {
      const Target& t = targets[todo[oi]];
      progress.target_index = ++k;
      progress.target_id = t.id;
      ReportRow w = rowFor(t);
      if (stop || abort) continue;  // rows for the rest are added at the end
      if (sorties) {
        if (const Status why = sortieFor(t); !why.ok()) {
          if (!abort) {
            w.status = TargetStatus::Unreachable;
            w.reason = why.reason();
            finishRow(std::move(w));
          }
          continue;
        }
        w.sortie = sorties->sortie();
      }
      rt.setCurrentTarget(&t);
      rt.context().blackboard().clear();
      rt.context().event("survey", fmt::format("target {} of {}: {}", k, targets.size(), t.id));
      emitProgress();
      w.start_s = now();
      NodeResult r;
      for (int a = 1; a <= n.attempts; ++a) {
        w.attempts = a;
        r = execSequence(n, c);
        if (r.ok || stop || abort || rt.targetFaulted()) break;
        if (a < n.attempts) {
          rt.context().event("retry", fmt::format("target {} attempt {} failed: {}", t.id, a, r.reason));
        }
      }
      const TargetSummary s = rt.takeTargetSummary();
      rt.setCurrentTarget(nullptr);
      w.end_s = now();
      w.thickness_truth_mm = rt.simulated() ? s.thickness_truth_mm : ReportRow::kNaN;
      w.max_force_n = s.max_force_n;
      if (s.measured) {
        w.thickness_mm = s.thickness_mm;
        w.quality = s.quality;
        w.force_mean_n = s.force_mean_n;
        w.force_std_n = s.force_std_n;
        w.contact_yz_error_m = s.contact_yz_error_m;
        w.good_stable_fraction = s.good_stable_fraction;
      }
      if (r.ok && s.measured) {
        w.status = TargetStatus::Measured;
      } else if (r.ok) {
        w.status = TargetStatus::Failed;
        w.reason = "the procedure succeeded without a measurement";
      } else {
        // A thickness taken before a later step failed (a fault in Detach)
        // is a measurement: the row keeps it as such, with what went wrong.
        w.status = s.measured ? TargetStatus::Measured
                   : !stop && isUnreachableFailure(r) ? TargetStatus::Unreachable
                                                      : TargetStatus::Failed;
        w.reason = s.measured ? "measured; then " + r.reason : r.reason;
        if (n.on_failure == FailurePolicy::Abort && !stop && !abort) {
          abort = true;
          abort_reason = fmt::format("survey aborted after target {} failed "
                                     "(on_failure=\"abort\"): {}", t.id, r.reason);
        }
      }
      if (sorties) sorties->flown(w.end_s - w.start_s);
      rt.context().event("target_done", fmt::format("{}: {}{}", t.id, toString(w.status),
                                                    w.reason.empty() ? "" : " (" + w.reason + ")"));
      finishRow(std::move(w));
    }
    progress.target_index = 0;
    progress.target_id.clear();
    if (stop) return NodeResult::failure("stopped by the user", {}, StatusCode::Cancelled);
    if (abort) return NodeResult::failure(abort_reason, {}, abort_code);
    foreach_complete = true;
    return NodeResult::success();
  }

  /// Before a target of a survey in sorties: ends the sortie at home when
  /// the battery would not bring the vehicle back with the reserve after
  /// it, and starts the next (simulation) or ends the run for the operator's
  /// swap (a real vehicle: abort, resumable). Not ok: the target is not
  /// flown (beyond one battery), or the survey stops here (abort set).
  Status sortieFor(const Target& t) {
    const SortieKeeper::Need need = sorties->need(t);
    if (need.fits) return {};
    if (sorties->flownInSortie() == 0) return Status::invalidGoal(need.why);
    if (const SortieKeeper::Need fresh = sorties->needFresh(t); !fresh.fits)
      return Status::invalidGoal(fresh.why);  // no sortie would fit it: do not end this one
    rt.context().event("sortie", fmt::format("sortie {} ends: {}", sorties->sortie(), need.why));
    gs->enabled = false;  // the way home, the landing and the swap are not the target's
    progress.step = "ReturnHome";
    runSafetyStep("ReturnHome");
    progress.step = "Land";
    runSafetyStep("Land");
    Status swapped = sorties->landed()
                         ? rt.serviceBreak(sorties->policy().pause_s)
                         : Status::aborted(fmt::format(
                               "not landed (z = {:.2f} m)", rt.context().telemetry().pose.position.z()));
    if (!swapped.ok()) {
      gs->enabled = true;
      abort = true;
      abort_code = StatusCode::Aborted;
      abort_reason = fmt::format(
          "sortie {} ended at home, battery {:.0f}%: swap the battery and resume the survey "
          "(aerondt run --resume) ({})",
          sorties->sortie(), 100.0 * rt.context().telemetry().battery_fraction, swapped.reason());
      return Status::aborted(abort_reason);
    }
    sorties->next();
    progress.step = "ReturnHome";
    runSafetyStep("ReturnHome");  // take off, back to the home hover
    gs->enabled = true;
    rt.context().event("sortie", fmt::format("sortie {} starts", sorties->sortie()));
    const SortieKeeper::Need again = sorties->need(t);
    return again.fits ? Status{} : Status::invalidGoal(again.why);
  }

  void finishRow(ReportRow w) {
    const std::string id = w.target_id;
    rows[id] = std::move(w);
    rt.flushLogs();
    publish(false);
  }

  SurveyReport buildReport(bool final_report) {
    SurveyReport r;
    r.mission = m.name;
    r.simulated = rt.simulated();
    for (const auto& t : targets) {
      auto it = rows.find(t.id);
      if (it != rows.end()) {
        r.rows.push_back(it->second);
      } else if (final_report) {
        ReportRow w = rowFor(t);
        w.status = TargetStatus::Skipped;
        w.reason = stop ? "not flown: stopped by the user"
                   : abort ? "not flown: " + abort_reason
                   : saw_foreach ? "not flown" : "not flown: the mission has no <ForEachTarget>";
        r.rows.push_back(std::move(w));
      }
    }
    r.complete = final_report && foreach_complete;
    return r;
  }

  void publish(bool final_report) {
    if (opt.on_report) opt.on_report(buildReport(final_report));
  }

  void runSafetyStep(const char* name) {
    if (reg.find<MissionStep>(name) == nullptr) return;
    try {
      auto step = reg.create<MissionStep>(name, ParamSet());
      if (!step) return;
      gs->step = name;
      ++gs->step_seq;
      // Not stoppable: this is what makes the vehicle safe after an abort.
      const StepResult r = rt.run(*step, m.step_timeout_s, [this] {
        emitProgress();
        return false;
      });
      if (r.state != StepState::Success) {
        rt.context().event("warning",
                           fmt::format("<{}> after abort failed: {}", name, r.status.reason()));
      }
    } catch (const std::exception& ex) {
      rt.context().event("warning", fmt::format("<{}> after abort: {}", name, ex.what()));
    }
  }

  /// The built-in <Identify/> before the tree (Mission::identify): a
  /// vehicle the controller refuses contact on flies no target.
  NodeResult identifyFirst() {
    if (!m.identify || reg.find<MissionStep>("Identify") == nullptr) return NodeResult::success();
    Node n;
    n.type = Node::Type::Step;
    n.element = "Identify";
    n.loc = m.root.loc;
    NodeResult r = execStep(n, ExecCtx{});
    if (!r.ok && !stop && !abort) {
      abort = true;
      abort_code = r.code == StatusCode::Ok ? StatusCode::Aborted : r.code;
      abort_reason = r.reason;
    }
    return r;
  }

  RunOutcome run() {
    home = rt.context().telemetry().pose;
    installGuards();
    rt.context().event("mission", fmt::format("mission '{}' starts: {} targets", m.name, targets.size()));
    NodeResult r = identifyFirst();
    if (r.ok) r = exec(m.root, ExecCtx{});
    RunOutcome out;
    out.stopped_by_user = stop;
    out.aborted = abort;
    out.completed = !stop && !abort;
    if (!r.ok) {
      const StatusCode code = stop ? StatusCode::Cancelled : r.code;
      out.status = Status(code == StatusCode::Ok ? StatusCode::Aborted : code, r.reason);
    } else {
      out.status = Status::success();
    }
    if (stop) {
      rt.safeStop();
      rt.idle(m.stop_hover_s);
    } else if (return_home) {
      gs->enabled = false;  // a breached budget must not stop the way home
      progress.step = "ReturnHome";
      runSafetyStep("ReturnHome");
      runSafetyStep("Land");
    }
    rt.context().event("mission", fmt::format("mission '{}' ends: {}", m.name,
                                              r.ok ? "success" : r.reason));
    rt.flushLogs();
    out.report = buildReport(true);
    publish(true);
    return out;
  }
};

MissionRunner::MissionRunner(const Mission& mission, const plugin::Registry& registry,
                             StepRuntime& runtime, std::vector<Target> targets, RunOptions options)
    : impl_(std::make_unique<Impl>(mission, registry, runtime, std::move(targets),
                                   std::move(options))) {}
MissionRunner::~MissionRunner() = default;

RunOutcome MissionRunner::run() { return impl_->run(); }

}  // namespace aerondt::mission
