// dfmdem command-line front end: parses arguments and hands over to the library.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "dfmdem/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dfmdem: coupled DEM + Dynamic Fluid Mesh simulator of suffusion"};
  app.set_version_flag("--version", std::string("dfmdem ") + dfmdem::kVersion);
  app.require_subcommand(0, 1);
  CLI11_PARSE(app, argc, argv);
  if (app.get_subcommands().empty()) fmt::print("{}", app.help());
  return 0;
}
