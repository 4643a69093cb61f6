#pragma once
// A DEM-only run ([simulation] kind = "dem"): a loose cloud of spheres
// settles in its container. Writes the run directory of SPEC §15:
// summary.json, timeseries.csv, layers.csv, vtk/ (particles, contacts, walls; .pvd each),
// view.py (ParaView), plots/.
#include <string>

#include "scenario/run_scenario.hpp"
#include "scenario/scenario_common.hpp"
#include "scenario/scenario_reader.hpp"

namespace dfmdem {

struct RunOutcome {
  double sim_time = 0, wall_time = 0;
  std::uint64_t steps = 0;
};

// Every section of a "dem" scenario, read and checked (unknown keys are errors).
struct DemRunSpec {
  SimulationSpec sim;
  ContainerSpec box;
  std::vector<MaterialSpec> materials;
  std::vector<CloudClass> cloud;
  DemSettings dem;
  RunSpec run;
};
DemRunSpec read_dem_run(ScenarioReader& reader);

// Reads every section of the scenario (unknown keys are errors), runs it and
// writes its outputs into out_dir. Throws ScenarioError / std::invalid_argument
// on bad input (before anything is written), std::runtime_error otherwise.
RunOutcome run_dem_scenario(ScenarioReader& reader, const std::string& out_dir,
                            const std::string& plot_script);

// Runs `python3 plot_script run_dir`; returns false (after a warning) when it fails.
bool make_plots(const std::string& plot_script, const std::string& run_dir);

}  // namespace dfmdem
