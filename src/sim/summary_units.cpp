#include "sim/summary_units.hpp"

#include <array>
#include <regex>
#include <string_view>
#include <unordered_map>
#include <utility>

namespace dfmdem {

namespace {

// Keys whose names do not carry their unit, by writer: runs (sim/dem_run,
// sim/suffusion_run, sim/seepage_run) and specimens (sim/specimen_output).
// A new key without a unit suffix belongs here (tests/io/test_summary_units
// checks that every numeric key of the runs' summaries has a unit).
const std::unordered_map<std::string, std::string>& unit_table() {
  static const std::unordered_map<std::string, std::string> t = [] {
    std::unordered_map<std::string, std::string> m;
    for (const char* k :
         {// dimensionless ratios
          "porosity", "porosity_initial", "specimen_porosity", "porosity_target", "porosity_tolerance",
          "porosity_below_top", "porosity_placed", "porosity_densest", "consolidation_porosity",
          "rest_porosity_change", "fines_content", "fines_content_target", "m_e_fines", "m_e_total",
          "gradient_final", "re_max_final", "flow_iterations_mean", "coordination", "coordination_number",
          "coordination_coarse", "unbalanced_force_ratio", "mass_balance_worst", "overlap_max_rel",
          "overlap_mean_rel", "fines_no_contact_share", "fines_under_two_contacts_share",
          "earth_pressure_coefficient_mid", "fines_share_layers_bottom_up", "rest_radius_shrink", "rest_load_ratio",
          "rest_loose_weight_share", "rest_creep_share", "wall_stress_axial_max_error", "wall_stress_lateral_max_error",
          "consolidation_volumetric_strain", "radius_scale_start",
          // counts
          "count_coarse", "count_fine", "count_total", "fines_left", "eroded_count", "coarse_escaped", "steps",
          "steps_grow", "steps_relax", "threads", "seed", "remesh_every", "mesh_cells", "mesh_rebuilds",
          "fluid_steps", "mesh_rebuilds_kept", "mesh_rebuilds_untriangulated", "fluid_analyses",
          "fluid_factorizations", "flow_iterations", "flow_iterations_max", "list_builds", "explicit_substeps",
          "layers", "rest_steps", "rest_fell_through", "rest_grains_landed", "rest_relanded", "rest_fines_held",
          "consolidation_steps", "densest_attempts_jammed"})
      m.emplace(k, "1");
    for (const char* k : {"sim_time", "wall_time", "dt", "dt_crit", "dt_fluid", "flow_start", "dt_generation", "dt_relax"})
      m.emplace(k, "s");
    for (const char* k : {"specimen_length", "length", "dx", "specimen_height", "d10", "d30", "d60", "d10_target",
                          "d30_target", "d60_target"})
      m.emplace(k, "m");
    for (const char* k : {"eroded_mass", "mass_initial_total", "mass_initial_fines", "mass_coarse", "mass_fine"})
      m.emplace(k, "kg");
    for (const char* k : {"p_top", "p_bottom", "p_initial"}) m.emplace(k, "Pa");
    m.emplace("kinetic_energy", "J");
    m.emplace("container_volume", "m^3");
    m.emplace("permeability", "m^2");
    m.emplace("viscosity", "Pa s");
    m.emplace("fluid_density", "kg/m^3");
    m.emplace("compressibility", "1/Pa");
    m.emplace("diffusivity", "m^2/s");
    return m;
  }();
  return t;
}

// Unit suffixes of key names (the timeseries.csv convention), longest first.
constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kSuffixes = {{
    {"_m_s", "m/s"}, {"_m2", "m^2"}, {"_m3", "m^3"}, {"_Pa", "Pa"}, {"_kg", "kg"}, {"_J", "J"}, {"_s", "s"}, {"_m", "m"}}};

bool numeric(const JsonValue& v) {
  return std::holds_alternative<double>(v) || std::holds_alternative<std::int64_t>(v) ||
         std::holds_alternative<std::vector<double>>(v);
}

}  // namespace

std::optional<std::string> summary_unit(const std::string& key) {
  if (const auto it = unit_table().find(key); it != unit_table().end()) return it->second;
  static const std::regex layer_share("layer_[0-9]+_fines_share");
  if (std::regex_match(key, layer_share)) return "1";
  for (const auto& [suffix, unit] : kSuffixes)
    if (key.size() > suffix.size() && key.ends_with(suffix)) return std::string(unit);
  return std::nullopt;
}

JsonObject with_units(JsonObject summary) {
  JsonStrings units;
  for (const auto& [key, value] : summary)
    if (numeric(value))
      if (const auto u = summary_unit(key)) units.emplace_back(key, *u);
  summary.emplace_back("units", std::move(units));
  return summary;
}

}  // namespace dfmdem
