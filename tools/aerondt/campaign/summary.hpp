// The outputs of a campaign from its judged runs: campaign.csv (a row per
// run) and summary.json (runs, measured fraction, unsafe count, why and
// where, what the runs lost by class (not_measured_why, runs_ended_by) and
// per target, silent failures, p5/p50/p95/max of each metric, the worst
// runs with the command that re-flies each).
#pragma once

#include "campaign/judge.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace aerondt::campaign {

/// What the campaign was (campaign.json), carried into summary.json.
struct CampaignInfo {
  std::string mission, vary;
  int runs = 0;
  std::uint64_t seed = 1;
};

void writeCampaignCsv(const std::string& path, const std::vector<RunRecord>& runs);
[[nodiscard]] nlohmann::json summarize(const CampaignInfo& info, const std::vector<RunRecord>& runs);
void writeSummaryJson(const std::string& path, const nlohmann::json& summary);

void writeCampaignInfo(const std::string& dir, const CampaignInfo& info);
/// From dir/campaign.json; empty fields if there is none.
[[nodiscard]] CampaignInfo readCampaignInfo(const std::string& dir);

}  // namespace aerondt::campaign
