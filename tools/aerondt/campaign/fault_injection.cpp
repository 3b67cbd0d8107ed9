#include "campaign/fault_injection.hpp"

#include <unistd.h>

#include <cstdlib>
#include <sstream>

namespace aerondt::campaign {

void honourInjectedFault() {
  const char* f = std::getenv("AERONDT_CAMPAIGN_FAULT");
  if (!f) return;
  const std::string fault(f);
  if (fault == "crash") std::abort();
  if (fault == "hang") {
    for (;;) ::pause();
  }
}

std::vector<std::string> injectedFaultEnv(int index) {
  const char* spec = std::getenv("AERONDT_CAMPAIGN_INJECT");
  if (!spec) return {};
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) continue;
    if (std::atoi(item.substr(0, eq).c_str()) == index && item.substr(0, eq).find_first_not_of("0123456789 ") == std::string::npos) {
      return {"AERONDT_CAMPAIGN_FAULT=" + item.substr(eq + 1)};
    }
  }
  return {};
}

}  // namespace aerondt::campaign
