#pragma once
// Scenario sections of specimen generation (docs/specimen.md, docs/scenario-reference.md):
//
//   [grading]    classes [[grading.class]] {kind, d_min, d_max, fraction,
//                material, distribution} or table = "file.csv" (header
//                size_mm,percent_passing) with cut, coarse_material, fine_material
//   [specimen]   method = "grow" | "deposit" | "file", porosity (n0 or "densest"),
//                generation controls (see the help texts / `dfmdem describe`)
//   [plate]      perforated outlet plate at the bottom: hole, pitch, offset
//                (later runs build the wall with make_plate_z; here it only
//                checks that the fines pass its holes)
//
// read_specimen_scenario() also reads the shared sections [simulation],
// [container], [[materials]] and [dem]. Other sections (fluid, flow, ...)
// belong to later run kinds and are left alone.
#include <cstdint>
#include <string>
#include <vector>

#include "scenario/scenario_common.hpp"
#include "scenario/scenario_reader.hpp"
#include "specimen/grading.hpp"

namespace dfmdem {

struct PlateSpec {
  bool enabled = false;
  double hole = 0;               // side a of the square holes [m]
  double pitch = 0;              // hole centre spacing p [m], > hole
  double offset_x = 0, offset_y = 0;  // centre of one hole in the plane z = 0 [m]
  std::uint16_t material = 0;    // index into [[materials]]
};

// [confinement]: servo walls consolidate the specimen to p' after the
// generation (and the rest stage) and hold it during the run.
struct ConfinementSpec {
  bool enabled = false;
  double stress = 0;          // p' [Pa]
  bool isotropic = true;      // false: K0 (sides fixed)
  double tolerance = 0.02;    // relative
  double ufr = 0.05;          // at rest: unbalanced force ratio below this [-]
  double hold = 1e-3;         // averaging window [s]
  double settle = 0;          // at least this long on target under the run's contact law [s]
  double max_speed = 0.02;    // [m/s]
  double max_strain_rate = 0.5;  // [1/s]
  double alpha = 0.5;
  std::uint64_t max_steps = 2000000;
};

struct SpecimenSpec {
  enum class Method { Grow, Deposit, File };
  Method method = Method::Grow;
  double porosity = 0.4;       // target n0 = void / container volume [-]
  bool densest = false;        // porosity = "densest": the densest the generator reaches
  bool porosity_as_loaded = false;  // method "file" without a porosity: the target is the loaded packing's
  double porosity_tolerance = 0;  // grow: after a jam, retry up to porosity + this (0: the target exactly) [-]
  std::string packing;         // method "file": packing to load (path as given, resolved)
  bool relax_loaded = true;    // method "file": relax the loaded packing to equilibrium (false: keep it as read)
  std::uint16_t wall_material = 0;  // index into [[materials]]
  // Method "grow" (a).
  double place_solid_fraction = 0.30;  // solid fraction of the reduced-radius random placement [-]
  double grow_friction = 0.0;   // friction coefficient while the radii grow [-]
  double grow_rate = 2e-5;      // largest relative radius increase per step [-]
  // coarse-first: the coarse skeleton grows with the fines at half size in its
  // pores, then the fines grow; skeleton-first: the coarse alone grow, the fines
  // are then placed at random in the skeleton's pore space and grow there;
  // together: all radii grow alike; force-biased: as skeleton-first, but the
  // skeleton is first packed by the force-biased algorithm
  // (specimen/force_biased.hpp) to 0.99 of its size, the DEM growth going on
  // from there.
  enum class GrowOrder { CoarseFirst, SkeletonFirst, Together, ForceBiased };
  GrowOrder grow_order = GrowOrder::CoarseFirst;
  double force_biased_step = 5e-7;  // force-biased: outer radius scale decrease per iteration [-]
  double grow_overlap = 0.005;  // growth pauses while an overlap exceeds this share of the smaller radius [-]
  // Method "deposit" (b).
  double cloud_solid_fraction = 0.25;  // solid fraction of the loose cloud above the base [-]
  bool compact = true;          // lower the lid to the container height after deposition
  // Relaxation and acceptance (all methods that move particles).
  double restitution = 0.3;     // normal dashpot during generation (numerical device) [-]
  double damping = 0.005;       // global viscous damping ratio (of one contact's critical) while relaxing under gravity [-]
  double grow_damping = 0.1;    // the same while the radii grow (no gravity) [-]
  bool gravity = true;          // relax to equilibrium under [dem] gravity
  double ufr_limit = 0.01;      // unbalanced force ratio at equilibrium [-]
  // Rest state (issue 13): after the generation, settle on the run's base
  // (the outlet plate where there is one), top wall off, with buoyancy when
  // the scenario is a suffusion run, until the fines stop landing.
  bool rest = false;
  std::uint64_t rest_max_steps = 100000;  // settling budget [steps]
  double rest_ufr = 0.1;           // rest stage: unbalanced force ratio at rest [-]
  double rest_max_drop = 0;        // rest stage: deepest landing of a fine, in mean coarse diameters (0: no limit) [-]
  double rest_free_fines = 0.05;   // rest stage: largest share of fines without contact at rest [-]
  double overlap_limit = 0.01;  // largest overlap / smaller radius accepted [-]
  std::uint64_t max_steps = 2000000;  // step budget of the whole generation
  double progress_s = 10;       // wall-clock seconds between progress lines (0: none)
  int layers = 5;               // layers for the fines-spread report
};

struct SpecimenScenario {
  std::string file;
  SimulationSpec simulation;
  ContainerSpec container;
  std::vector<MaterialSpec> materials;
  Grading grading;
  std::string grading_source;   // "classes" or the table path
  SpecimenSpec specimen;
  PlateSpec plate;
  ConfinementSpec confinement;
  DemSettings dem;
};

// Reads and cross-checks every specimen section. Throws ScenarioError naming
// the file, the key and the allowed range (fractions that do not sum to 1,
// d_min > d_max, fines that cannot pass the plate holes, unknown materials).
SpecimenScenario read_specimen_scenario(ScenarioReader& reader);
SpecimenScenario read_specimen_scenario(const std::string& path);
// The same on the root section of a reader whose other sections the caller
// reads too (root.finish() is the caller's).
SpecimenScenario read_specimen_sections(Section& root);

}  // namespace dfmdem
