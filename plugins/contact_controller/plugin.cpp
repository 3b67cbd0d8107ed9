// Plugin entry: the paper's admittance controller and the PD-only baseline.
#include "contact_controller.hpp"

#include "aerondt/plugin/abi.hpp"
#include "aerondt/plugin/registry.hpp"

#include <memory>

namespace {

using aerondt::contact_controller::ContactController;
using aerondt::contact_controller::Mode;

void registerAll(aerondt::plugin::Registry& r) {
  r.add<aerondt::InteractionController>(
      "admittance",
      "The paper's contact controller: force observer (Eq. 2, 100 Hz), admittance filter "
      "(Eq. 4, 50 Hz, exact ZOH), PD with force feed-forward (Eq. 5-6, 200 Hz). Defaults: Table I.",
      aerondt::contact_controller::declarations(Mode::Admittance),
      [](const aerondt::ParamSet& p) -> std::unique_ptr<aerondt::InteractionController> {
        return std::make_unique<ContactController>(
            aerondt::contact_controller::fromParamSet(p, Mode::Admittance));
      });
  r.add<aerondt::InteractionController>(
      "pd_baseline",
      "Manual-pilot-like baseline: the same PD without admittance and without force feedback; "
      "the force observer runs for logging only.",
      aerondt::contact_controller::declarations(Mode::PdBaseline),
      [](const aerondt::ParamSet& p) -> std::unique_ptr<aerondt::InteractionController> {
        return std::make_unique<ContactController>(
            aerondt::contact_controller::fromParamSet(p, Mode::PdBaseline));
      });
}

}  // namespace

AERONDT_PLUGIN(contact_controller, "0.1.0", "InteractionController", registerAll)
