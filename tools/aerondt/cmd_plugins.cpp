// `aerondt plugins`: what the host found on the plugin search path: each
// plugin with its components and their declared parameters, then every
// library that was rejected and why. Exit code 0 even with rejections (they
// are reported, the host keeps working).
#include "cli_common.hpp"
#include "subcommand.hpp"

#include <fmt/format.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

namespace aerondt::cli {
namespace {

std::vector<std::string> splitKinds(const std::string& kinds) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : kinds + ",") {
    if (c == ',') {
      const auto b = cur.find_first_not_of(' ');
      const auto e = cur.find_last_not_of(' ');
      if (b != std::string::npos) out.push_back(cur.substr(b, e - b + 1));
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

std::string rangeText(const ParamDecl& d) {
  if (d.min && d.max) return fmt::format("[{}, {}]", *d.min, *d.max);
  if (d.min) return fmt::format(">= {}", *d.min);
  if (d.max) return fmt::format("<= {}", *d.max);
  return "";
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

nlohmann::ordered_json paramJson(const ParamDecl& d) {
  nlohmann::ordered_json j;
  j["name"] = d.name;
  j["type"] = toString(d.type);
  j["unit"] = d.unit;
  j["required"] = d.required;
  j["default"] =
      d.required ? nlohmann::ordered_json() : nlohmann::ordered_json(formatParam(d.default_value));
  j["min"] = d.min ? nlohmann::ordered_json(*d.min) : nlohmann::ordered_json();
  j["max"] = d.max ? nlohmann::ordered_json(*d.max) : nlohmann::ordered_json();
  j["choices"] = d.choices;
  j["help"] = d.help;
  return j;
}

using ByPlugin = std::map<std::string, std::vector<plugin::ComponentInfo>>;

ByPlugin componentsByPlugin(const plugin::Registry& reg) {
  ByPlugin out;
  for (auto& c : reg.components()) out[c.plugin].push_back(c);
  return out;
}

void printJson(plugin::Host& h, const std::vector<std::string>& search) {
  const auto by = componentsByPlugin(h.registry());
  nlohmann::ordered_json root;
  root["search_path"] = search;
  root["plugins"] = nlohmann::ordered_json::array();
  for (const auto& p : h.loader().loaded()) {
    nlohmann::ordered_json jp;
    jp["name"] = p.name;
    jp["version"] = p.version;
    jp["sdk_version"] = p.sdk_version;
    jp["library"] = p.library;
    jp["kinds"] = splitKinds(p.kinds);
    jp["components"] = nlohmann::ordered_json::array();
    if (auto it = by.find(p.name); it != by.end()) {
      for (const auto& c : it->second) {
        nlohmann::ordered_json jc;
        jc["kind"] = plugin::toString(c.kind);
        jc["name"] = c.name;
        jc["help"] = c.help;
        jc["params"] = nlohmann::ordered_json::array();
        for (const auto& d : c.params) jc["params"].push_back(paramJson(d));
        jp["components"].push_back(std::move(jc));
      }
    }
    root["plugins"].push_back(std::move(jp));
  }
  root["rejected"] = nlohmann::ordered_json::array();
  for (const auto& r : h.loader().rejected()) {
    root["rejected"].push_back({{"library", r.library},
                                {"code", aerondt::toString(r.status.code())},
                                {"reason", r.status.reason()}});
  }
  std::cout << root.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
}

void printText(plugin::Host& h, const std::vector<std::string>& search) {
  const auto by = componentsByPlugin(h.registry());
  const auto& loaded = h.loader().loaded();
  std::cout << "Search path:";
  if (search.empty()) std::cout << " (empty)";
  std::cout << "\n";
  for (const auto& d : search) std::cout << "  " << d << "\n";
  std::cout << fmt::format("\n{} {} loaded\n", loaded.size(),
                           loaded.size() == 1 ? "plugin" : "plugins");
  for (const auto& p : loaded) {
    std::cout << fmt::format("\n{} {}  (SDK {})\n  library: {}\n  kinds:   {}\n", p.name, p.version,
                             p.sdk_version, p.library, joined(splitKinds(p.kinds), ", "));
    auto it = by.find(p.name);
    if (it == by.end()) {
      std::cout << "  (no components)\n";
      continue;
    }
    for (const auto& c : it->second) {
      std::cout << fmt::format("  {} {}: {}\n", plugin::toString(c.kind), c.name, c.help);
      for (const auto& d : c.params) {
        std::string line = fmt::format("      {} ({}", d.name, toString(d.type));
        if (!d.unit.empty()) line += ", " + d.unit;
        line += ")";
        line += d.required ? " required" : " = " + formatParam(d.default_value);
        if (const auto r = rangeText(d); !r.empty()) line += " range " + r;
        if (!d.choices.empty()) line += " one of " + joined(d.choices, "|");
        if (!d.help.empty()) line += ": " + d.help;
        std::cout << line << "\n";
      }
    }
  }
  const auto& rejected = h.loader().rejected();
  if (!rejected.empty()) {
    std::cout << fmt::format("\nREJECTED: {} {}\n", rejected.size(),
                             rejected.size() == 1 ? "library" : "libraries");
    for (const auto& r : rejected) {
      std::cout << fmt::format("  {}\n      reason: {}\n", r.library, r.status.reason());
    }
  }
}

const RegisterSubcommand reg("plugins", [](CLI::App& app, int& /*rc*/) {
  auto* sub = app.add_subcommand(
      "plugins",
      "List the plugins found (name, version, kinds, components and their parameters) and "
      "every rejected library with the reason");
  addPluginPathOption(*sub, "--path");
  static bool json = false;
  sub->add_flag("--json", json, "Machine-readable output");
  sub->callback([] {
    const std::vector<std::string> search = searchPath();
    plugin::Host& h = host();
    if (json) {
      printJson(h, search);
    } else {
      printText(h, search);
    }
  });
});

}  // namespace
}  // namespace aerondt::cli
