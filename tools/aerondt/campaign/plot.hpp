// summary.png of a campaign: tools/plot_campaign.py (Debian's matplotlib),
// found as `aerondt run` finds plot_experiment.py (AERONDT_CAMPAIGN_PLOT_SCRIPT,
// the build tree, share/aerondt, ./tools) and started with an argv, no shell.
// A missing python3, script or matplotlib is a warning, never a failure.
#pragma once

#include <string>

namespace aerondt::campaign {

/// Draws dir/summary.png from dir/campaign.csv. Returns "" or a warning.
[[nodiscard]] std::string plotCampaign(const std::string& dir);

}  // namespace aerondt::campaign
