#pragma once
// Every scenario key, declared once (docs/scenario-reference.md): section, name, type, unit,
// default, allowed range and meaning. The section readers read through these
// records (Section::number(keys::fluid_viscosity), ...), so a key that is
// not here cannot be read, and its default, range and help come only from
// here; `dfmdem describe` and docs/scenario-reference.md print this table.
//
// A default is one of: a fixed value (the reader applies it), derived from
// other keys (the text says how, e.g. "kn / 2"; the reader computes it and
// passes it to the accessor), or none (required, or optional with the text
// saying what its absence means). tests/io/test_keys.cpp runs every reader
// over every scenario file and checks that the keys they accept are exactly
// this table's.
#include <string>
#include <vector>

namespace dfmdem::keys {

enum class Type { Number, Integer, Choice, Text, Boolean, Numbers, Tables };

// Which readers take a key: a run kind of `dfmdem run`, or `dfmdem specimen`.
enum Reader : unsigned { Dem = 1u, Seepage = 2u, Suffusion = 4u, Specimen = 8u, Triaxial = 16u };

struct Key {
  enum class Default { Fixed, Derived, None };
  std::string section;  // dotted path; "" the top level; "materials[]": each [[materials]] entry
  std::string name;
  Type type = Type::Number;
  std::string unit = "-";  // SI unit of a number; "-" dimensionless
  Default def = Default::Fixed;
  std::string default_text;          // as `describe` prints it
  double value = 0;                  // fixed default of a number, integer or boolean (0/1)
  std::string word;                  // fixed default of a choice or text
  std::vector<double> values;        // fixed default of an array of numbers
  double min = 0, max = 0;           // allowed range of a number (each entry of an array), integer
  std::vector<std::string> choices;  // allowed values of a choice
  std::string also;                  // a number key: the one word it takes instead ("auto")
  std::string help;
  unsigned readers = 0;  // Reader bits

  std::string dotted() const { return section.empty() ? name : section + "." + name; }
  // "[0, 1]", ">= 0 m", "one of \"a\", \"b\"", ... (also in error messages).
  std::string range_text() const;
};

// "number", "integer", "string", "boolean", "array", "array of tables".
const char* type_name(Type t);

// The table, in the order `describe` prints it.
const std::vector<const Key*>& all();
// "dem, specimen, suffusion": the readers of `bits` by name.
std::string reader_names(unsigned bits);

// [simulation]
extern const Key simulation_kind, simulation_name, simulation_seed, simulation_threads;
// [container]
extern const Key container_shape, container_size, container_diameter, container_height,
    container_wall_material;
// [[materials]]
extern const Key materials, material_name, material_density, material_young, material_poisson,
    material_kn, material_kt, material_friction, material_restitution, material_cohesion,
    material_bond_break;
// [grading], [[grading.class]]
extern const Key grading_table, grading_cut, grading_coarse_material, grading_fine_material,
    grading_distribution, grading_class, class_kind, class_d_min, class_d_max, class_fraction,
    class_material, class_distribution;
// [specimen]
extern const Key specimen_method, specimen_porosity, specimen_porosity_tolerance, specimen_packing,
    specimen_relax, specimen_wall_material, specimen_place_solid_fraction, specimen_grow_friction,
    specimen_grow_rate, specimen_grow_order, specimen_force_biased_step, specimen_grow_overlap,
    specimen_cloud_solid_fraction, specimen_compact, specimen_restitution, specimen_damping,
    specimen_grow_damping, specimen_gravity, specimen_ufr, specimen_rest, specimen_rest_max_steps,
    specimen_rest_ufr, specimen_rest_max_drop, specimen_rest_free_fines, specimen_overlap_limit,
    specimen_max_steps, specimen_progress, specimen_layers;
// [plate]
extern const Key plate_hole, plate_pitch, plate_offset, plate_material;
// [confinement]
extern const Key confinement_stress, confinement_mode, confinement_tolerance, confinement_ufr, confinement_hold, confinement_settle,
    confinement_max_speed, confinement_max_strain_rate, confinement_alpha, confinement_max_steps;
// [triaxial] (kind = "triaxial")
extern const Key triaxial_strain_rate, triaxial_max_axial_strain, triaxial_record_strain, triaxial_peak_window, triaxial_vtk_strain,
    triaxial_wall_friction, triaxial_plots;
// [dem]
extern const Key dem_dt, dem_damping, dem_damping_form, dem_skin, dem_gravity, dem_sort_every;
// [[cloud]] (kind = "dem")
extern const Key cloud, cloud_count, cloud_d_min, cloud_d_max, cloud_kind, cloud_material;
// [run], [[run.region]]
extern const Key run_duration, run_monitor_interval, run_vtk_interval, run_layers, run_plots,
    run_layer_numbering, run_checkpoint_steps, run_checkpoint_wall, run_checkpoint_interval, run_checkpoint_keep, run_max_output_gb, run_max_memory_gb,
    run_max_particles, run_region,
    region_name, region_lo, region_hi;
// [fluid] (kind = "suffusion")
extern const Key fluid_model, fluid_scheme, fluid_viscosity, fluid_density, fluid_compressibility,
    fluid_grain_diameter, fluid_face_area, fluid_pressure_force, fluid_kc_porosity,
    fluid_porosity_min, fluid_porosity_max_kc, fluid_wall_surface, fluid_virtual_radius,
    fluid_transfer, fluid_fines_booking, fluid_flow_law, fluid_forchheimer_tolerance,
    fluid_forchheimer_max_iterations, fluid_drag, fluid_fines_pressure_force, fluid_buoyancy,
    fluid_dt, fluid_steps_per_update, fluid_remesh_every;
// [flow]
extern const Key flow_schedule, flow_gradient, flow_dp, flow_step_times, flow_step_values,
    flow_ramp_to, flow_ramp_duration, flow_period, flow_direction, flow_start;
// kind = "seepage": [simulation], [fluid], [column], [loading], [output]
extern const Key seepage_kind, seepage_name, seepage_model, seepage_scheme, seepage_dt,
    seepage_viscosity, seepage_compressibility, column_mesh, column_length, column_dx,
    column_porosity, column_permeability, column_width, column_lattice_xy, column_jitter,
    loading_p_top, loading_p_bottom, loading_bottom, loading_p_initial, output_times;

}  // namespace dfmdem::keys
