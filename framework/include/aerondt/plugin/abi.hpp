// Plugin ABI. A plugin library exports exactly one C entry point,
// `aerondt_plugin_entry`, emitted by AERONDT_PLUGIN(...). The host reads the
// descriptor it returns and checks the ABI version, the descriptor's size and
// alignment, and the SDK version (same major; below 1.0 same minor; see
// plugin::sdkCompatible in loader.hpp) before calling anything else in it.
//
//   static void registerAll(aerondt::plugin::Registry& r) { r.add<Platform>(...); }
//   AERONDT_PLUGIN(my_vehicle, "1.2.0", "Platform", registerAll)
//
// The same source linked statically (no AERONDT_PLUGIN_SHARED) emits only
// `aerondt_plugin_descriptor_<ident>()`, so tests can register it directly.
#pragma once

#include <cstddef>
#include <cstdint>

namespace aerondt::plugin {
class Registry;
}

/// Bump on any change to the descriptor, the Registry or an interface's vtable
/// (or a type an interface passes). 4: outcomes are aerondt::Status / Result<T>
/// (core/status.hpp) in every interface. 5: InteractionController::setRobustMode. 6: Telemetry::range
/// (RangeFrame), VehicleInfo::range_zones/range_max_m,
/// MissionContext::refineTarget, InteractionController::setTransitMode. 7:
/// InteractionController::beginIdentification/endIdentification
/// (InnerLoopIdentification, calibration/inner_loop.hpp). 8:
/// MissionContext::unloading (the slots of blackboard, reportMeasurement and
/// event moved). 9: InteractionController::suspendForceFeedback (the slots
/// after forgetForceEstimate moved). 10: InteractionController::setKeepOut
/// (the slots after setTransitMode moved).
#define AERONDT_PLUGIN_ABI_VERSION 10u
#define AERONDT_PLUGIN_ENTRY_SYMBOL "aerondt_plugin_entry"

extern "C" {
struct aerondt_plugin_descriptor {
  std::uint32_t abi_version;        ///< AERONDT_PLUGIN_ABI_VERSION at build time
  std::uint32_t descriptor_size;    ///< sizeof(aerondt_plugin_descriptor)
  std::uint32_t descriptor_align;   ///< alignof(aerondt_plugin_descriptor)
  const char* name;                 ///< plugin name, unique across loaded plugins
  const char* version;              ///< plugin's own version
  const char* sdk_version;          ///< aerondt SDK version it was built against
  const char* kinds;                ///< comma separated, for listings before loading
  void (*register_components)(aerondt::plugin::Registry* registry);
};
typedef const aerondt_plugin_descriptor* (*aerondt_plugin_entry_fn)(void);
}

#if defined(_WIN32)
#define AERONDT_PLUGIN_EXPORT_ATTR __declspec(dllexport)
#else
#define AERONDT_PLUGIN_EXPORT_ATTR __attribute__((visibility("default")))
#endif

#ifdef AERONDT_PLUGIN_SHARED
#define AERONDT_PLUGIN_EXPORT_ENTRY_(IDENT)                                               \
  extern "C" AERONDT_PLUGIN_EXPORT_ATTR const aerondt_plugin_descriptor*                  \
  aerondt_plugin_entry(void) {                                                            \
    return aerondt_plugin_descriptor_##IDENT();                                           \
  }
#else
#define AERONDT_PLUGIN_EXPORT_ENTRY_(IDENT)
#endif

#ifndef AERONDT_SDK_VERSION_STRING
#define AERONDT_SDK_VERSION_STRING "0.1.0"
#endif

#define AERONDT_PLUGIN_WITH_ABI_(IDENT, VERSION, KINDS, REGISTER_FN, ABI)                 \
  static void aerondt_register_##IDENT(aerondt::plugin::Registry* r) { REGISTER_FN(*r); } \
  extern "C" const aerondt_plugin_descriptor* aerondt_plugin_descriptor_##IDENT(void) {   \
    static const aerondt_plugin_descriptor d{                                             \
        (ABI),                                                                            \
        static_cast<std::uint32_t>(sizeof(aerondt_plugin_descriptor)),                    \
        static_cast<std::uint32_t>(alignof(aerondt_plugin_descriptor)),                   \
        #IDENT,                                                                           \
        VERSION,                                                                          \
        AERONDT_SDK_VERSION_STRING,                                                       \
        KINDS,                                                                            \
        &aerondt_register_##IDENT};                                                       \
    return &d;                                                                            \
  }                                                                                       \
  AERONDT_PLUGIN_EXPORT_ENTRY_(IDENT)

/// Declares a plugin: IDENT (its name, a C identifier), VERSION string, KINDS
/// string ("Platform,NdtSensor"), and a function `void f(aerondt::plugin::Registry&)`.
#define AERONDT_PLUGIN(IDENT, VERSION, KINDS, REGISTER_FN) \
  AERONDT_PLUGIN_WITH_ABI_(IDENT, VERSION, KINDS, REGISTER_FN, AERONDT_PLUGIN_ABI_VERSION)
