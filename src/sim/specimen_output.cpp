#include "sim/specimen_output.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "dfmdem/version.hpp"
#include "core/atomic_file.hpp"
#include "core/packing.hpp"
#include "sim/summary_units.hpp"

namespace dfmdem {


double sampled_diameter_at(const ParticleStore& P, double p) {
  std::vector<std::size_t> order(P.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return P.r[a] < P.r[b]; });
  double total = 0;
  for (std::size_t i = 0; i < P.size(); ++i) total += P.r[i] * P.r[i] * P.r[i];
  double acc = 0;
  for (std::size_t i : order) {
    acc += P.r[i] * P.r[i] * P.r[i];
    if (acc >= p * total) return 2 * P.r[i];
  }
  return order.empty() ? 0.0 : 2 * P.r[order.back()];
}

JsonObject specimen_summary(const SpecimenScenario& sc, const Specimen& s, const SpecimenReport& r) {
  const auto& st = s.stats;
  const auto& P = s.engine.particles;
  return {
      {"status", std::string(st.equilibrium ? "ok" : "not_in_equilibrium")},
      {"name", sc.simulation.name},
      {"scenario", sc.file},
      {"method", st.method},
      {"porosity", r.porosity},
      {"porosity_initial", r.porosity},
      {"porosity_target", st.porosity_target},
      {"porosity_requested", sc.specimen.densest              ? std::string("densest")
                             : sc.specimen.porosity_as_loaded ? std::string("as loaded")
                                                              : fmt::format("{}", sc.specimen.porosity)},
      {"porosity_tolerance", sc.specimen.porosity_tolerance},
      {"porosity_below_top", r.porosity_below_top},
      {"specimen_height", r.height},
      {"container_volume", sc.container.volume()},
      {"fines_content", r.fines_content},
      {"fines_content_target", grading_fines_content(sc.grading)},
      {"count_coarse", static_cast<std::int64_t>(r.count_coarse)},
      {"count_fine", static_cast<std::int64_t>(r.count_fine)},
      {"count_total", static_cast<std::int64_t>(P.size())},
      {"mass_coarse", r.mass_coarse},
      {"mass_fine", r.mass_fine},
      {"layers", static_cast<std::int64_t>(r.fines_share_layers.size())},
      {"fines_share_layers_bottom_up", r.fines_share_layers},
      {"coordination_number", r.coordination},
      {"coordination_coarse", r.coordination_coarse},
      {"overlap_max_rel", r.overlap.max_rel},
      {"overlap_mean_rel", r.overlap.mean_rel},
      {"unbalanced_force_ratio", r.unbalanced_force_ratio},
      {"fines_no_contact_share", r.fines_no_contact_share},
      {"fines_under_two_contacts_share", r.fines_under_two_contacts_share},
      {"mean_stress_mid_Pa", r.mean_stress_mid},
      {"vertical_stress_mid_Pa", r.vertical_stress_mid},
      {"geostatic_stress_mid_Pa", r.geostatic_stress_mid},
      {"earth_pressure_coefficient_mid", r.earth_pressure_mid},
      {"stress_profile_z_m", r.profile_z},
      {"stress_profile_vertical_Pa", r.profile_vertical},
      {"stress_profile_lateral_Pa", r.profile_lateral},
      {"stress_profile_geostatic_Pa", r.profile_geostatic},
      {"rest_steps", static_cast<std::int64_t>(st.steps_rest)},
      {"rest_fell_through", static_cast<std::int64_t>(st.rest_fell_through)},
      {"rest_grains_landed", static_cast<std::int64_t>(st.rest_dropped)},
      {"rest_radius_shrink", st.rest_radius_shrink},
      {"rest_load_ratio", st.rest_load_ratio},
      {"rest_loose_weight_share", st.rest_loose_weight_share},
      {"rest_creep_share", st.rest_creep_share},
      {"rest_relanded", static_cast<std::int64_t>(st.rest_relanded)},
      {"rest_fines_held", static_cast<std::int64_t>(st.rest_held)},
      {"rest_porosity_change", st.rest_porosity_change},
      {"at_rest", st.at_rest},
      {"confinement_stress_Pa", sc.confinement.enabled ? sc.confinement.stress : 0.0},
      {"consolidated", st.consolidated},
      {"consolidation_steps", static_cast<std::int64_t>(st.steps_consolidation)},
      {"consolidation_axial_stress_Pa", st.consolidation_axial},
      {"consolidation_lateral_stress_Pa", st.consolidation_lateral},
      {"consolidation_volumetric_strain", st.consolidation_volumetric_strain},
      {"consolidation_porosity", st.consolidation_porosity},
      {"kinetic_energy", r.kinetic_energy},
      {"d10", sampled_diameter_at(P, 0.1)},
      {"d30", sampled_diameter_at(P, 0.3)},
      {"d60", sampled_diameter_at(P, 0.6)},
      {"d10_target", grading_diameter_at(sc.grading, 0.1)},
      {"d30_target", grading_diameter_at(sc.grading, 0.3)},
      {"d60_target", grading_diameter_at(sc.grading, 0.6)},
      {"radius_scale_start", st.radius_scale_start},
      {"porosity_placed", st.porosity_placed},
      {"densest_attempts_jammed", static_cast<std::int64_t>(st.attempts)},
      {"steps", static_cast<std::int64_t>(st.steps_grow + st.steps_relax)},
      {"steps_grow", static_cast<std::int64_t>(st.steps_grow)},
      {"steps_relax", static_cast<std::int64_t>(st.steps_relax)},
      {"dt_generation", st.dt_generation},
      {"dt_relax", st.dt_relax},
      {"seed", static_cast<std::int64_t>(sc.simulation.seed)},
      {"threads", static_cast<std::int64_t>(sc.simulation.threads)},
      {"wall_time", st.wall_time},
      {"dfmdem_version", std::string(kVersion)},
  };
}

SpecimenReport write_specimen(const std::string& dir, const SpecimenScenario& sc, const Specimen& s) {
  make_directories(dir);
  const auto& P = s.engine.particles;
  std::vector<std::size_t> order(P.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return P.id[a] < P.id[b]; });
  std::vector<PackingRecord> recs;
  recs.reserve(P.size());
  for (std::size_t i : order) {
    PackingRecord r;
    r.x = P.x[i];
    r.r = P.r[i];
    r.kind = P.kind[i];
    r.has_kind = true;
    r.material = P.mat[i];
    recs.push_back(r);
  }
  SpecimenReport rep = measure_specimen(s.engine, sc.container, sc.specimen.layers, specimen_fluid_density(sc),
                                        s.stats.balance_fluid_density);
  // The generator's own final ratio (after a consolidation whose last window
  // lost grains through the base the engine's contact lists are stale and
  // would read inf).
  if (std::isfinite(s.stats.final_ufr)) rep.unbalanced_force_ratio = s.stats.final_ufr;
  write_packing(dir + "/specimen.txt", recs,
                fmt::format("dfmdem {} specimen of {} (seed {}, method {}); material = grading class index",
                            kVersion, sc.file, sc.simulation.seed, s.stats.method));
  write_json_atomically(dir + "/summary.json", with_units(specimen_summary(sc, s, rep)));
  return rep;
}

void write_unreachable_summary(const std::string& dir, const SpecimenScenario& sc, const UnreachablePorosity& u,
                               double wall_time) {
  make_directories(dir);
  write_json_atomically(dir + "/summary.json",
                        with_units({{"status", std::string("unreachable")},
                         {"name", sc.simulation.name},
                         {"scenario", sc.file},
                         {"porosity_target", sc.specimen.porosity},
                         {"porosity_densest", u.densest},
                         {"message", std::string(u.what())},
                         {"seed", static_cast<std::int64_t>(sc.simulation.seed)},
                         {"threads", static_cast<std::int64_t>(sc.simulation.threads)},
                         {"wall_time", wall_time},
                         {"dfmdem_version", std::string(kVersion)}}));
}

std::string format_report(const SpecimenScenario& sc, const Specimen& s, const SpecimenReport& r) {
  std::string layers;
  for (double f : r.fines_share_layers) layers += fmt::format(" {:.3f}", f);
  // Where the target moved after jams: what was asked for and how often it jammed.
  std::string requested;
  if (sc.specimen.densest)
    requested = fmt::format(", the densest reached; {} attempts jammed", s.stats.attempts);
  else if (sc.specimen.porosity_as_loaded)
    requested = ": as loaded";
  else if (sc.specimen.porosity_tolerance > 0)
    requested = fmt::format(", asked {:.4f} + up to {:.4f}; {} attempts jammed", sc.specimen.porosity,
                            sc.specimen.porosity_tolerance, s.stats.attempts);
  return fmt::format(
      "specimen ({} method, seed {}, {} threads, {:.1f} s wall):\n"
      "  porosity {:.4f} (target {:.4f}{}; {:.4f} below the top at {:.4g} m)\n"
      "  fines content {:.4f} (target {:.4f}); {} coarse + {} fines\n"
      "  fines share per layer, bottom up:{}\n"
      "  coordination {:.3f} (coarse-coarse {:.3f}); overlap max {:.3e}, mean {:.3e} of the smaller radius\n"
      "  unbalanced force ratio {:.3e}{}\n"
      "  fines without contact {:.3f}, with fewer than two {:.3f}\n"
      "  middle layer: mean stress {:.4g} Pa, vertical {:.4g} Pa against the weight above {:.4g} Pa{}, "
      "K = {:.3f}\n",
      s.stats.method, sc.simulation.seed, sc.simulation.threads, s.stats.wall_time, r.porosity,
      s.stats.porosity_target, requested, r.porosity_below_top, r.height, r.fines_content, grading_fines_content(sc.grading),
      r.count_coarse, r.count_fine, layers, r.coordination, r.coordination_coarse, r.overlap.max_rel,
      r.overlap.mean_rel, r.unbalanced_force_ratio, s.stats.equilibrium ? "" : " (NOT in equilibrium)",
      r.fines_no_contact_share, r.fines_under_two_contacts_share, r.mean_stress_mid, r.vertical_stress_mid,
      r.geostatic_stress_mid, specimen_fluid_density(sc) > 0 ? " (buoyant)" : "", r.earth_pressure_mid);
}

}  // namespace dfmdem
