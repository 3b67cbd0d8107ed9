// Ground-truth checks shared by the simulated survey tests: the simulator's
// truth.csv and the runtime's events.jsonl of one flight.
#pragma once

#include "aerondt/mission/truth_safety.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace aerondt::mission::test {

struct TruthCount {
  int rows = 0;        ///< samples in truth.csv (-1: file or column missing)
  int collisions = 0;  ///< samples with the cage touching anything
};

/// Counts the cage_collision samples of out_dir/truth.csv (read by the
/// campaign's ground-truth judge, aerondt/mission/truth_safety.hpp).
inline TruthCount countCageCollisions(const std::filesystem::path& out_dir) {
  const TruthSafety s = judgeTruthSafety(out_dir.string());
  if (!s.ok) return {-1, 0};
  return {s.rows, s.cage_samples};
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
