// Fluid subcommands: `dfmdem bench fluid` and seepage-only runs (S1).
// Placeholder until the Dynamic Fluid Mesh lands: both report "not built yet".
#include <fmt/format.h>

#include "commands.hpp"

namespace dfmdem::cli {

void register_bench_fluid(CLI::App& bench, int* exit_code) {
  auto* sub = bench.add_subcommand("fluid", "fluid update benchmark (not built yet)");
  sub->callback([exit_code] {
    fmt::print(stderr, "dfmdem bench fluid: the fluid mesh is not built yet\n");
    *exit_code = kExitRuntime;
  });
}

int run_seepage_scenario(const std::string& scenario_path, const std::string&) {
  fmt::print(stderr, "{}: seepage scenarios need the fluid mesh, which is not built yet\n", scenario_path);
  return kExitRuntime;
}

}  // namespace dfmdem::cli
