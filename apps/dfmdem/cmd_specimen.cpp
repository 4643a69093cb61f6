// `dfmdem specimen SCENARIO.toml --out DIR` (placeholder until specimen generation lands).
#include <fmt/format.h>

#include "commands.hpp"

namespace dfmdem::cli {

void register_specimen(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand("specimen", "build a specimen from a grading curve (not built yet)");
  static std::string scenario, out;
  sub->add_option("scenario", scenario, "scenario file (TOML)")->required();
  sub->add_option("--out", out, "specimen directory")->required();
  sub->callback([exit_code] {
    fmt::print(stderr, "dfmdem specimen: not built yet\n");
    *exit_code = kExitRuntime;
  });
}

}  // namespace dfmdem::cli
