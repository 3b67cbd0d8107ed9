#include "campaign/plot.hpp"

#include "campaign/pool.hpp"

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <vector>

namespace aerondt::campaign {

namespace fs = std::filesystem;

std::optional<std::string> findToolScript(const std::string& file, const char* env_var) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv(env_var)) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / "../../tools" / file);  // build tree
    candidates.push_back(exe.parent_path() / "../share/aerondt" / file);
  }
  candidates.push_back(fs::path("tools") / file);
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec).string();
  return std::nullopt;
}

std::string plotCampaign(const std::string& dir) {
  const std::string python = "/usr/bin/python3";
  if (!fs::exists(python)) return "no " + python + ": no summary.png";
  const auto script = findToolScript("plot_campaign.py", "AERONDT_CAMPAIGN_PLOT_SCRIPT");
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
