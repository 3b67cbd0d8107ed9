// libFuzzer target: any byte string given to the mission parser yields a
// result with diagnostics, never a crash, hang or sanitizer report.
#include "aerondt/mission/builtin_steps.hpp"
#include "aerondt/mission/parser.hpp"
#include "aerondt/plugin/registry.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {

template <class I>
void addNull(aerondt::plugin::Registry& r, const char* name) {
  r.add<I>(name, "fuzz", {aerondt::ParamDecl::real("gain", 1.0, "", "a gain", 0.0, 10.0),
                          aerondt::ParamDecl::text("world", "w", "world")},
           [](const aerondt::ParamSet&) { return std::unique_ptr<I>(); });
}

const aerondt::plugin::Registry& registry() {
  static aerondt::plugin::Registry* r = [] {
    auto* reg = new aerondt::plugin::Registry();
    aerondt::mission::registerBuiltinSteps(*reg);
    addNull<aerondt::Platform>(*reg, "sim");
    addNull<aerondt::InteractionController>(*reg, "admittance");
    addNull<aerondt::NdtSensor>(*reg, "ut");
    addNull<aerondt::ApproachPlanner>(*reg, "ompl");
    addNull<aerondt::MapSource>(*reg, "map");
    addNull<aerondt::TargetExtractor>(*reg, "extractor");
    return reg;
  }();
  return *r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aerondt::mission::LoadOptions opt;
  opt.read_targets_files = false;  // no file system access beyond includes (which fail)
  const std::string xml(reinterpret_cast<const char*>(data), size);
  const auto r = aerondt::mission::parseMission(xml, "/nonexistent-fuzz-dir/m.xml", registry(), opt);
  for (const auto& d : r.diagnostics) (void)d.text();
  return 0;
}
