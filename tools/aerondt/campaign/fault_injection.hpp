// A hidden test hook: the campaign tests need a run that crashes and a run
// that never ends. With AERONDT_CAMPAIGN_INJECT="2=crash,4=hang" in the
// campaign's environment, the worker of run 2 gets
// AERONDT_CAMPAIGN_FAULT=crash (it aborts, SIGABRT, as it starts) and that of
// run 4 AERONDT_CAMPAIGN_FAULT=hang (it sleeps until the timeout kills it).
// Every `aerondt` process honours AERONDT_CAMPAIGN_FAULT before parsing its
// command line; nothing sets it but the campaign, and only when asked.
#pragma once

#include <string>
#include <vector>

namespace aerondt::campaign {

/// Aborts or hangs if AERONDT_CAMPAIGN_FAULT says so; returns otherwise.
void honourInjectedFault();
/// The environment entries for run `index` from AERONDT_CAMPAIGN_INJECT (usually none).
[[nodiscard]] std::vector<std::string> injectedFaultEnv(int index);

}  // namespace aerondt::campaign
