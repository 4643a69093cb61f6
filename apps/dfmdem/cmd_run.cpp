// `dfmdem run [SCENARIO.toml] --out DIR`
#include <fmt/format.h>

#include "commands.hpp"

namespace dfmdem::cli {

void register_run(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand("run", "run a scenario (no file: the embedded default)");
  static std::string scenario, out = "runs/default";
  sub->add_option("scenario", scenario, "scenario file (TOML)");
  sub->add_option("--out", out, "run directory");
  sub->callback([exit_code] {
    fmt::print(stderr, "dfmdem run: not built yet\n");
    *exit_code = kExitRuntime;
  });
}

}  // namespace dfmdem::cli
