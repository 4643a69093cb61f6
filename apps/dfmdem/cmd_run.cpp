// `dfmdem run [SCENARIO.toml] --out DIR` and `dfmdem plot DIR`.
// With no scenario, runs the embedded default (io/run_scenario.cpp).
#include <filesystem>

#include <fmt/format.h>

#include "commands.hpp"
#include "coupling/dem_run.hpp"
#include "io/run_scenario.hpp"
#include "io/scenario_reader.hpp"

namespace dfmdem::cli {

std::string plot_script() { return std::string(DFMDEM_SOURCE_DIR) + "/python/dfmdem_plot.py"; }

namespace {

ScenarioReader open_scenario(const std::string& path) {
  if (path.empty()) return ScenarioReader::from_string(default_scenario_toml(), "<embedded default scenario>");
  if (!std::filesystem::exists(path)) throw ScenarioError(fmt::format("scenario file {} does not exist", path));
  return ScenarioReader::from_file(path);
}

// [simulation] kind, read from a throw-away reader (the run re-reads everything).
std::string scenario_kind(const std::string& path) {
  ScenarioReader r = open_scenario(path);
  Section sim = r.root().sub("simulation");
  return sim.choice("kind", "dem", {"dem", "seepage", "suffusion"});
}

int run_command(const std::string& scenario, const std::string& out) {
  try {
    const std::string kind = scenario_kind(scenario);
    if (kind == "seepage") return run_seepage_scenario(scenario, out);
    if (kind == "suffusion") {
      fmt::print(stderr, "{}: kind = \"suffusion\" runs need the fluid coupling, which is not built yet\n", scenario);
      return kExitRuntime;
    }
    ScenarioReader r = open_scenario(scenario);
    run_dem_scenario(r, out, plot_script());
    return kExitOk;
  } catch (const ScenarioError& e) {
    fmt::print(stderr, "dfmdem run: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "dfmdem run: {}: {}\n", scenario.empty() ? "<embedded default scenario>" : scenario, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dfmdem run: {}\n", e.what());
    return kExitRuntime;
  }
}

}  // namespace

void register_run(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand("run", "run a scenario (no file: the embedded default)");
  static std::string scenario, out = "runs/default";
  sub->add_option("scenario", scenario, "scenario file (TOML); omitted: the embedded default");
  sub->add_option("--out", out, "run directory (created; files in it are replaced)");
  sub->callback([exit_code] { *exit_code = run_command(scenario, out); });

  auto* plot = app.add_subcommand("plot", "(re)draw the PNG plots of a run directory");
  static std::string dir;
  plot->add_option("dir", dir, "run directory")->required()->check(CLI::ExistingDirectory);
  plot->callback([exit_code] { *exit_code = make_plots(plot_script(), dir) ? kExitOk : kExitRuntime; });
}

}  // namespace dfmdem::cli
