#pragma once
// Specimen generation (docs/specimen.md): from a scenario's grading, container and
// target porosity to a DEM packing in equilibrium.
//
// Method (a) "grow": the particle list is sampled from the grading for the
// solid volume (1 - n0) V; the spheres are placed at random, non-overlapping,
// at a reduced radius (all sizes scaled alike, so fines sit in the pores
// between the coarse from the start, everywhere in the height); the radii then
// grow back to their true values with low friction and no gravity; finally the
// real friction and gravity act and the packing relaxes until the unbalanced
// force ratio is below the limit (velocities that point against the net force
// are zeroed every 20 steps: a per-particle quench). While the radii grow (no gravity) the
// lighter particles get a larger inertial mass (density scaling: every class's
// m/k is raised to the slowest class's, which allows a larger step); the
// relaxation under gravity runs with the true masses. With grow_order =
// "coarse-first" (default) the coarse grow first, the fines at half size in
// their pores, then the fines grow.
// Method (b) "deposit": the spheres fall under gravity from a loose cloud
// above the base (true masses), then the lid is lowered to the container
// height if the deposit stands higher. Method (c) "file": a packing file.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <limits>
#include <string>
#include <vector>

#include "dem/engine.hpp"
#include "scenario/specimen_scenario.hpp"

namespace dfmdem {

// The DEM materials of a specimen: one per grading class (its scenario
// material resolved at the class's mean diameter, docs/theory/dem.md
// "Stiffness from modulus"), then the walls' (resolved at the largest class
// mean diameter). The packing file's material column holds these indices;
// later runs rebuild the same list from the scenario.
struct SpecimenMaterials {
  std::vector<Material> materials;
  std::uint16_t wall = 0;
};
SpecimenMaterials specimen_materials(const SpecimenScenario& sc);

// n0 cannot be reached: the growth jammed (or the deposit/compaction stopped)
// at `densest` porosity.
struct UnreachablePorosity : std::runtime_error {
  UnreachablePorosity(const std::string& what, double densest_porosity, bool near_miss = false)
      : std::runtime_error(what), densest(densest_porosity), near_miss(near_miss) {}
  double densest;  // densest porosity reached [-] (an estimate when near_miss)
  // The skeleton was complete: the fines jammed in its pores, or every radius
  // reached full size with overlaps above the limit.
  bool near_miss;
};

// A stop request (SIGINT/SIGTERM, sim/stop_signal.hpp) while the specimen was
// being built: there is nothing to checkpoint yet; the run starts over.
struct SpecimenStopped : std::runtime_error {
  explicit SpecimenStopped(int sig) : std::runtime_error("stopped while building the specimen"), signal(sig) {}
  int signal;
};

struct GenerationStats {
  std::string method;
  double porosity_target = 0;      // n0 asked for (densest: the final one) [-]
  double porosity_placed = 0;      // container porosity of the reduced-radius placement [-]
  double radius_scale_start = 1;   // radius scale of the placement [-]
  int attempts = 0;                // densest mode, porosity_tolerance: growth attempts that jammed before the final one
  std::uint64_t steps_grow = 0, steps_relax = 0;
  double dt_generation = 0;  // step while the radii grow (scaled masses) [s]
  double dt_relax = 0;       // step of the relaxation (true masses) [s]
  bool equilibrium = false;        // ufr below the limit at the end
  // The unbalanced force ratio of the last consolidation window, taken
  // before the grains that fell through the base were removed (after a
  // removal the contact lists are stale until the next step); NaN: none.
  double consolidation_ufr = std::numeric_limits<double>::quiet_NaN();
  // The ratio the specimen ends with (finish_engine): the engine's, or that
  // window's where the lists are stale; NaN: not generated here.
  double final_ufr = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t steps_rest = 0;    // rest stage ([specimen] rest)
  std::size_t rest_fell_through = 0;  // particles that fell through the base while settling (removed)
  std::size_t rest_dropped = 0;       // grains the landing moved down
  std::size_t rest_held = 0;          // fines the landing held within their pore, unsupported
  std::size_t rest_relanded = 0;      // landings of fines the dynamics shook loose
  double balance_fluid_density = 0;   // the rest stage or consolidation balanced the specimen with buoyancy in this fluid [kg/m3]
  double rest_load_ratio = 0;         // share of the buoyant weight the walls carried at the end [-]
  // Where the rest of it was at the end (the sum of the grains' equations of
  // motion): on grains without contact, and held by the viscous damping of
  // grains creeping in contact [-].
  double rest_loose_weight_share = 0;
  double rest_creep_share = 0;
  double rest_radius_shrink = 0;      // largest relative radius reduction that released the growth overlaps [-]
  double rest_porosity_change = 0;    // porosity increase it made [-]
  bool at_rest = false;            // the rest criterion held within the budget
  // [confinement]: consolidation by servo walls.
  std::uint64_t steps_consolidation = 0;
  bool consolidated = false;          // every controlled wall within the tolerance over the hold window
  double consolidation_axial = 0;     // top platen stress, mean over the last hold window [Pa]
  double consolidation_lateral = 0;   // side walls [Pa]
  double consolidation_volumetric_strain = 0;  // -(V - V0) / V0 of the enclosed volume (compression positive) [-]
  double consolidation_porosity = 0;  // porosity in the enclosed volume at the end [-]
  double wall_time = 0;            // [s]
};

using ProgressFn = std::function<void(const std::string&)>;

// Density of the water a specimen lies in: water at 20 C for a suffusion
// scenario, 0 (dry) otherwise [kg/m^3].
double specimen_fluid_density(const SpecimenScenario& sc);

// The scenario's outlet plate ([plate]) in place of the wall named "zmin",
// its material (resolved at the largest class's mean diameter) appended to
// `materials`; returns that material. Call only when sc.plate.enabled.
Material install_outlet_plate(const SpecimenScenario& sc, std::vector<Wall>& walls, std::vector<Material>& materials);

struct Specimen {
  DemEngine engine;  // true masses, scenario materials per class, container walls
  GenerationStats stats;
};

// Builds the specimen. Throws UnreachablePorosity (densest porosity and a
// hint in the message), std::runtime_error on other failures.
Specimen generate_specimen(const SpecimenScenario& sc, const ProgressFn& progress = {});

}  // namespace dfmdem
