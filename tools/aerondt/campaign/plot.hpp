// summary.png of a campaign: tools/plot_campaign.py (Debian's matplotlib),
// found as `aerondt run` finds plot_experiment.py (AERONDT_CAMPAIGN_PLOT_SCRIPT,
// the build tree, share/aerondt, ./tools) and started with an argv, no shell.
// A missing python3, script or matplotlib is a warning, never a failure.
#pragma once

#include <optional>
#include <string>

namespace aerondt::campaign {

/// A script the `aerondt` command runs (plot_experiment.py, plot_campaign.py):
/// `$env_var` if set, then the build tree's tools/, the install tree's
/// share/aerondt/, then ./tools/. The first that exists, canonical.
[[nodiscard]] std::optional<std::string> findToolScript(const std::string& file,
                                                        const char* env_var);

/// Draws dir/summary.png from dir/campaign.csv. Returns "" or a warning.
[[nodiscard]] std::string plotCampaign(const std::string& dir);

}  // namespace aerondt::campaign
