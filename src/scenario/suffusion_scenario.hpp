#pragma once
// Scenario sections of a coupled suffusion run ([simulation] kind =
// "suffusion"; docs/theory/coupling.md, docs/scenario-reference.md). On top
// of the specimen sections (io/specimen_scenario.hpp: [simulation],
// [container], [[materials]], [grading], [specimen], [plate], [dem]):
//
//   [fluid]   model preset, scheme, viscosity, density, compressibility,
//             grain_diameter, face_area, pressure_force, porosity_min, flow_law,
//             forchheimer_tolerance, forchheimer_max_iterations, drag,
//             fines_pressure_force, buoyancy, steps_per_update | dt, remesh_every, transfer
//   [flow]    gradient | dp, direction, schedule (constant | steps | ramp |
//             cyclic) with its keys, start (flow begins; before: still water)
//   [run]     duration, monitor_interval, vtk_interval, layers,
//             layer_numbering, plots, checkpoint_steps, checkpoint_wall,
//             checkpoint_keep, [[run.region]] {name, lo, hi}
//
// Every key has a unit, a default and a help text (`dfmdem describe`).
#include <string>
#include <vector>

#include "fluid/boundary.hpp"
#include "fluid/options.hpp"
#include "scenario/run_scenario.hpp"
#include "scenario/specimen_scenario.hpp"

namespace dfmdem {

struct FluidRunSpec {
  std::string model = "dfmdem";     // preset the options started from
  fluid::FluidOptions options;      // preset + the keys given
  std::string drag = "resistance";  // "resistance" | "difelice" | "thesis" (coupling.md)
  bool fines_pressure_force = true; // -V grad p on the fines
  bool buoyancy = true;
  int steps_per_update = 100;       // DEM steps per fluid step (dt_f = N dt)
  int remesh_every = 1;             // fluid steps per mesh rebuild (between: the mesh moves)
};

struct FlowSpec {
  fluid::GradientSchedule schedule;  // hydraulic gradient i(t - start)
  fluid::FlowDirection direction = fluid::FlowDirection::Downward;
  double start = 0;                  // time the flow starts [s]; before: i = 0 (settling in still water)
  double length = 0;                 // L of i = dp / (rho_f g L): the container height [m]
  // The scenario gave dp: the pressure drop stays dp. Otherwise, under
  // [confinement], the run takes the gradient over the platen's height
  // (SuffusionRun::flow_length).
  bool dp_given = false;
};

struct RegionSpec {
  std::string name;
  Vec3 lo, hi;  // axis-aligned box [m]
};

struct CoupledRunSpec {
  RunSpec run;                  // duration, intervals, layers, plots, checkpoints
  bool layers_top_down = true;  // layer 1 at the top (inlet side of a downward flow)
  std::vector<RegionSpec> regions;
};

struct SuffusionScenario {
  SpecimenScenario specimen;
  FluidRunSpec fluid;
  FlowSpec flow;
  CoupledRunSpec run;
};

// Reads every section (unknown keys are errors). Throws ScenarioError naming
// the file, the key and the allowed range.
SuffusionScenario read_suffusion_scenario(ScenarioReader& reader);

}  // namespace dfmdem
