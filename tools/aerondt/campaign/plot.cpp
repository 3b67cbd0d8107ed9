#include "campaign/plot.hpp"

#include "campaign/pool.hpp"

#include <cstdlib>
#include <filesystem>
#include <optional>

namespace aerondt::campaign {

namespace fs = std::filesystem;

namespace {
std::optional<std::string> findScript() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("AERONDT_CAMPAIGN_PLOT_SCRIPT")) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / "../../tools/plot_campaign.py");  // build tree
    candidates.push_back(exe.parent_path() / "../share/aerondt/plot_campaign.py");
  }
  candidates.emplace_back("tools/plot_campaign.py");
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec).string();
  return std::nullopt;
}
}  // namespace

std::string plotCampaign(const std::string& dir) {
  const std::string python = "/usr/bin/python3";
  if (!fs::exists(python)) return "no " + python + ": no summary.png";
  const auto script = findScript();
  if (!script) return "tools/plot_campaign.py not found: no summary.png";
  Job job;
  job.argv = {python, *script, dir};
  job.log_path = (fs::path(dir) / "plot.log").string();
  std::string warning;
  runPool({job}, 1, 120.0, [&](const Job&, const ProcessOutcome& o) {
    if (!o.error.empty()) warning = o.error + ": no summary.png";
    else if (o.exit_code != 0) warning = "plotting failed (see " + job.log_path + "): no summary.png";
  });
  return warning;
}

}  // namespace aerondt::campaign
