#include "campaign/layout.hpp"

#include "aerondt/core/error.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace aerondt::campaign {

using nlohmann::json;

namespace {
void writeJson(const std::string& path, const json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw ConfigError(path, 0, "cannot write");
  }
  std::rename(tmp.c_str(), path.c_str());  // readers never see half a file
}
}  // namespace

std::optional<json> readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

std::string runFolderName(int index, int runs) {
  const int width = std::max(3, static_cast<int>(std::to_string(std::max(runs - 1, 0)).size()));
  return fmt::format("{:0{}d}", index, width);
}

void writeRunSpec(const std::string& run_dir, const RunSpec& s) {
  json values = json::array();
  for (const auto& [n, v] : s.drawn) values.push_back({{"name", n}, {"value", v}});
  writeJson(run_dir + "/draw.json", {{"index", s.index},
                                     {"seed", s.seed},
                                     {"drawn", values},
                                     {"max_force_n", s.max_force_n},
                                     {"argv", s.argv},
                                     {"command", shellLine(s.argv)}});
}

RunSpec readRunSpec(const std::string& run_dir) {
  const std::string path = run_dir + "/draw.json";
  const auto j = readJsonFile(path);
  if (!j) throw ConfigError(path, 0, "missing or not JSON (not a campaign run folder?)");
  try {
    RunSpec s;
    s.index = j->at("index").get<int>();
    s.seed = j->at("seed").get<std::uint64_t>();
    for (const auto& v : j->at("drawn")) s.drawn.emplace_back(v.at("name").get<std::string>(), v.at("value").get<double>());
    s.max_force_n = j->at("max_force_n").get<double>();
    s.argv = j->at("argv").get<std::vector<std::string>>();
    return s;
  } catch (const json::exception& e) {
    throw ConfigError(path, 0, e.what());
  }
}

void writeOutcome(const std::string& run_dir, const ProcessOutcome& o) {
  json j = {{"exit_code", o.exit_code}, {"signal", o.signal}, {"timed_out", o.timed_out}, {"wall_s", o.wall_s}};
  if (!o.error.empty()) j["error"] = o.error;
  writeJson(run_dir + "/outcome.json", j);
}

std::optional<ProcessOutcome> readOutcome(const std::string& run_dir) {
  const auto j = readJsonFile(run_dir + "/outcome.json");
  if (!j) return std::nullopt;
  ProcessOutcome o;
  o.exit_code = j->value("exit_code", -1);
  o.signal = j->value("signal", 0);
  o.timed_out = j->value("timed_out", false);
  o.wall_s = j->value("wall_s", 0.0);
  o.error = j->value("error", std::string());
  return o;
}

std::string shellLine(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    if (!s.empty()) s += ' ';
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+") == std::string::npos;
    if (plain) {
      s += a;
      continue;
    }
    s += '\'';
    for (char c : a) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
    s += '\'';
  }
  return s;
}

}  // namespace aerondt::campaign
