#include "supervisor.hpp"

#include "response_table.hpp"

namespace aerondt::mission::supervisor {

const char* toString(Detector d) {
  switch (d) {
    case Detector::Oscillation: return "oscillation";
    case Detector::Collision: return "collision";
    case Detector::Overforce: return "overforce";
    case Detector::Telemetry: return "telemetry";
    case Detector::Tracking: return "tracking";
    case Detector::HeldProbe: return "held_probe";
    case Detector::ContactLoss: return "contact_loss";
    case Detector::ContactRunaway: return "contact_runaway";
    case Detector::Software: return "software";
  }
  return "?";
}

Supervisor::Supervisor(const VehicleInfo& v)
    : oscillation_(v.max_tilt_rad), collision_(v), held_(v), contact_loss_(v) {}

void Supervisor::reset() {
  telemetry_.reset();
  oscillation_.reset();
  collision_.reset();
  tracking_.reset();
  overforce_.reset();
  held_.reset();
  contact_loss_.reset();
  runaway_.reset();
}

std::optional<Fault> Supervisor::update(const Sample& s) {
  if (s.tel == nullptr) return Fault{Detector::Software, "supervisor fed no telemetry", s.t_s};
  if (auto f = telemetry_.update(s)) return f;
  std::optional<Fault> out;
  // Every detector sees every sample (their windows stay current); the most
  // urgent fault (urgency, response_table.hpp) is reported, the first in
  // table order among equals: a tracking error that persists while the
  // vehicle pulls on a held hood must not hide the hood.
  for (auto f : {oscillation_.update(s), collision_.update(s), tracking_.update(s),
                 overforce_.update(s), releasing_ ? std::optional<Fault>() : held_.update(s),
                 contact_loss_.update(s), runaway_.update(s)}) {
    if (f && (!out || urgency(f->detector) > urgency(out->detector))) out = std::move(f);
  }
  return out;
}

}  // namespace aerondt::mission::supervisor
