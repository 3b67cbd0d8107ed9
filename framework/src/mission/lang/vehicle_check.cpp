// checkVehicle: what a validated mission asks of the vehicle that will fly
// it, judged against that vehicle's geometry (VehicleInfo). Run by
// `aerondt validate` (which creates the mission's Platform to ask it) and at
// the start of every flight.
#include "aerondt/mission/feasibility.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/plugin/registry.hpp"

#include "../runtime/maneuvers.hpp"

#include <fmt/format.h>

#include <cmath>

namespace aerondt::mission {

namespace {

double stepParam(const Node& n, const plugin::Registry& reg, const std::string& name,
                 double fallback) {
  if (n.params.has(name)) return n.params.real(name);
  if (const auto* info = reg.find(plugin::Kind::MissionStep, n.element)) {
    for (const auto& d : info->params)
      if (d.name == name && std::holds_alternative<double>(d.default_value))
        return std::get<double>(d.default_value);
  }
  return fallback;
}

void visit(const Node& n, const plugin::Registry& reg, const VehicleInfo& v,
           std::vector<Diagnostic>& out) {
  if (n.type == Node::Type::Step && n.element == "Detach") {
    const double yaw_deg = stepParam(n, reg, "yaw_deg", 60.0);
    const double clearance = stepParam(n, reg, "cage_clearance_m", 0.03);
    const double limit_deg = detail::detachTwistLimitRad(v, clearance) * 180.0 / 3.14159265358979323846;
    if (std::abs(yaw_deg) > limit_deg + 1e-9) {
      Diagnostic d;
      d.severity = Diagnostic::Severity::Warning;
      d.loc = n.loc;
      d.message = fmt::format(
          "<Detach> yaw_deg=\"{:g}\" is more than this vehicle can twist about the probe tip: "
          "it flies {:.1f} deg (the cage, radius {:.2f} m, keeps cage_clearance_m={:g} m off "
          "the surface with the tip {:.2f} m from the body centre: acos(({:.2f} + {:g}) / "
          "{:.2f}))",
          yaw_deg, std::copysign(limit_deg, yaw_deg), v.cage_radius_m, clearance,
          v.probe_tip_body.head<2>().norm(), v.cage_radius_m, clearance,
          v.probe_tip_body.head<2>().norm());
      out.push_back(std::move(d));
    }
  }
  for (const auto& c : n.children) visit(c, reg, v, out);
}

/// First <Approach> and <Detach> below `n`, through Calls, into `out`.
void findManeuver(const Node& n, const Mission& m, const plugin::Registry& reg, int depth,
                  bool& approach, bool& detach, ContactManeuver& out) {
  if (depth > 64) return;
  if (n.type == Node::Type::Step && n.element == "Approach" && !approach) {
    approach = true;
    out.standoff_m = stepParam(n, reg, "standoff_m", out.standoff_m);
  }
  if (n.type == Node::Type::Step && n.element == "Detach" && !detach) {
    detach = true;
    out.detach_yaw_deg = stepParam(n, reg, "yaw_deg", out.detach_yaw_deg);
    out.detach_cage_clearance_m = stepParam(n, reg, "cage_clearance_m", out.detach_cage_clearance_m);
    out.detach_pull_m = stepParam(n, reg, "pull_m", out.detach_pull_m);
    out.detach_back_m = stepParam(n, reg, "back_m", out.detach_back_m);
    out.detach_side_m = stepParam(n, reg, "side_m", out.detach_side_m);
    out.detach_standoff_m = stepParam(n, reg, "standoff_m", out.detach_standoff_m);
  }
  if (n.type == Node::Type::Call) {
    if (auto p = m.procedures.find(n.procedure); p != m.procedures.end())
      findManeuver(p->second, m, reg, depth + 1, approach, detach, out);
  }
  for (const auto& c : n.children) findManeuver(c, m, reg, depth + 1, approach, detach, out);
}

const Node* findForEach(const Node& n) {
  if (n.type == Node::Type::ForEachTarget) return &n;
  for (const auto& c : n.children)
    if (const Node* f = findForEach(c)) return f;
  return nullptr;
}

}  // namespace

ContactManeuver contactManeuver(const Mission& m, const plugin::Registry& registry) {
  ContactManeuver out;
  bool approach = false, detach = false;
  if (const Node* f = findForEach(m.root)) findManeuver(*f, m, registry, 0, approach, detach, out);
  out.detach = detach;
  return out;
}

std::vector<Diagnostic> checkVehicle(const Mission& m, const plugin::Registry& registry,
                                     const VehicleInfo& vehicle) {
  std::vector<Diagnostic> out;
  visit(m.root, registry, vehicle, out);
  for (const auto& [name, body] : m.procedures) visit(body, registry, vehicle, out);
  return out;
}

}  // namespace aerondt::mission
