// `dfmdem bench dem --packing FILE --steps N --threads T [--box LX LY LZ]`
#include <fmt/format.h>

#include "commands.hpp"

namespace dfmdem::cli {

void register_bench_dem(CLI::App& bench, int* exit_code) {
  auto* sub = bench.add_subcommand("dem", "DEM benchmark of shared/bench/PROTOCOL.md");
  sub->callback([exit_code] { *exit_code = kExitRuntime; });
}

}  // namespace dfmdem::cli
