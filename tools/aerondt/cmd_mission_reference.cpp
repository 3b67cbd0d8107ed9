// `aerondt mission-reference`: Markdown of every mission element and
// attribute, generated from the declarations (committed as missions/REFERENCE.md).
#include "aerondt/mission/reference.hpp"
#include "cli_common.hpp"
#include "subcommand.hpp"

#include <fstream>
#include <iostream>

namespace {

struct Options {
  std::string out;
};

const aerondt::cli::RegisterSubcommand reg("mission-reference", [](CLI::App& app, int& rc) {
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("mission-reference",
                                 "Print the mission language reference (Markdown) generated from "
                                 "the declarations of the language and of the loaded plugins");
  aerondt::cli::addPluginPathOption(*sub);
  sub->add_option("-o,--out", opt->out, "write to this file instead of stdout");
  sub->callback([opt, &rc] {
    aerondt::plugin::Host& host = aerondt::cli::host();
    const std::string md = aerondt::mission::missionReferenceMarkdown(host.registry());
    if (opt->out.empty()) {
      std::cout << md;
      return;
    }
    std::ofstream f(opt->out);
    f << md;
    if (!f) {
      std::cerr << "aerondt: error: cannot write " << opt->out << "\n";
      rc = 1;
    }
  });
});

}  // namespace
