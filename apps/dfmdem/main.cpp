// dfmdem command-line front end: parses arguments and hands over to the library.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "dfmdem/version.hpp"

int main(int argc, char** argv) {
  using namespace dfmdem::cli;
  CLI::App app{
      "dfmdem: coupled DEM + Dynamic Fluid Mesh simulator of suffusion (internal erosion)"};
  app.set_version_flag("--version", std::string("dfmdem ") + dfmdem::kVersion);
  app.require_subcommand(0, 1);
  int exit_code = kExitOk;
  register_run(app, &exit_code);
  register_specimen(app, &exit_code);
  register_describe(app, &exit_code);
  auto* bench = app.add_subcommand("bench", "performance benchmarks (shared/bench protocol)");
  bench->require_subcommand(1);
  register_bench_dem(*bench, &exit_code);
  register_bench_fluid(*bench, &exit_code);
  register_bench_coupled(*bench, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  if (app.get_subcommands().empty()) fmt::print("{}", app.help());
  return exit_code;
}
