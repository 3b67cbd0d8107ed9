// Ground-truth checks shared by the simulated survey tests: the simulator's
// truth.csv and the runtime's events.jsonl of one flight.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace aerondt::mission::test {

struct TruthCount {
  int rows = 0;        ///< samples in truth.csv (-1: file or column missing)
  int collisions = 0;  ///< samples with the cage touching anything
};

/// Counts the cage_collision samples of out_dir/truth.csv.
inline TruthCount countCageCollisions(const std::filesystem::path& out_dir) {
  TruthCount n;
  std::ifstream truth(out_dir / "truth.csv");
  std::string line;
  if (!truth.good() || !std::getline(truth, line)) return {-1, 0};
  int col = -1, i = 0;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ','); ++i)
    if (c == "cage_collision") col = i;
  if (col < 0) return {-1, 0};
  while (std::getline(truth, line)) {
    std::stringstream ls(line);
    std::string c;
    for (int k = 0; k <= col && std::getline(ls, c, ','); ++k) {
    }
    ++n.rows;
    n.collisions += (c == "1" || c == "true") ? 1 : 0;
  }
  return n;
}

/// Number of lines of out_dir/events.jsonl of the given kind.
inline int countEvents(const std::filesystem::path& out_dir, const std::string& kind) {
  std::ifstream events(out_dir / "events.jsonl");
  const std::string key = "\"kind\":\"" + kind + "\"";
  int n = 0;
  for (std::string line; std::getline(events, line);) n += line.find(key) != std::string::npos;
  return n;
}

}  // namespace aerondt::mission::test
