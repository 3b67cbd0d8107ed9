// Helpers of the `aerondt campaign` end-to-end tests: run the CLI with an
// argv (no shell), read campaign.csv.
#pragma once

#include "campaign/pool.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace aerondt::test {

namespace fs = std::filesystem;
using aerondt::campaign::Job;
using aerondt::campaign::ProcessOutcome;

inline const std::string kSource = AERONDT_SOURCE_DIR;
inline const std::string kPaper = kSource + "/missions/paper_single_point.xml";
inline const std::string kEnvelope = kSource + "/missions/campaigns/robustness.xml";

inline fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(AERONDT_TEST_OUT) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

/// Runs a program with argv (no shell) and returns how it ended; its output in `log`.
inline ProcessOutcome spawnProgram(std::vector<std::string> argv, const fs::path& log, std::vector<std::string> env = {}) {
  Job j;
  j.argv = std::move(argv);
  j.log_path = log.string();
  j.env = std::move(env);
  ProcessOutcome out;
  aerondt::campaign::runPool({j}, 1, 280.0, [&](const Job&, const ProcessOutcome& o) { out = o; });
  return out;
}

inline ProcessOutcome runAerondt(std::vector<std::string> args, const fs::path& log, std::vector<std::string> env = {}) {
  args.insert(args.begin(), AERONDT_EXE);
  return spawnProgram(std::move(args), log, std::move(env));
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

inline std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      f.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

inline Csv readCsv(const fs::path& p) {
  Csv t;
  std::ifstream in(p);
  std::string line;
  if (!std::getline(in, line)) return t;
  t.header = fields(line);
  while (std::getline(in, line)) {
    const auto f = fields(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < t.header.size() && i < f.size(); ++i) row[t.header[i]] = f[i];
    t.rows.push_back(row);
  }
  return t;
}

/// The table without the columns that may differ between identical runs.
inline std::vector<std::map<std::string, std::string>> withoutWallTime(Csv t) {
  for (auto& r : t.rows) r.erase("wall_s");
  return t.rows;
}

/// summary.json without what depends on the machine (timing) or the folder (commands).
inline nlohmann::json comparable(nlohmann::json s) {
  s.erase("timing");
  for (auto& w : s["worst"]) w.erase("command");
  return s;
}

}  // namespace aerondt::test
