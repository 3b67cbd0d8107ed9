// aerondt: the command line of the framework. Subcommands register
// themselves from their own cmd_*.cpp files (see subcommand.hpp).
#include "subcommand.hpp"

#include <algorithm>
#include <exception>
#include <iostream>

namespace aerondt::cli {
std::vector<SubcommandEntry>& subcommands() {
  static std::vector<SubcommandEntry> all;
  return all;
}
}  // namespace aerondt::cli

int main(int argc, char** argv) {
  CLI::App app{"aerondt: autonomous aerial contact NDT, from point cloud to thickness report"};
  app.require_subcommand(1);
  int exit_code = 0;
  auto& subs = aerondt::cli::subcommands();
  std::sort(subs.begin(), subs.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& s : subs) s.setup(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "aerondt: error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
