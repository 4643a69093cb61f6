#include "scenario/specimen_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

namespace dfmdem {

namespace {

std::string mm(double m) { return fmt::format("{:.4g} mm", m * 1e3); }

std::string resolve_path(const std::string& scenario_file, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(scenario_file).parent_path() / p).lexically_normal().string();
}

SizeLaw law_of(const std::string& s) {
  if (s == "mass") return SizeLaw::Mass;
  if (s == "log-mass") return SizeLaw::LogMass;
  return SizeLaw::Number;
}

void read_grading(Section g, const std::vector<MaterialSpec>& mats, SpecimenScenario& sc) {
  const bool has_table = g.has(keys::grading_table);
  const bool has_classes = g.has(keys::grading_class);
  if (has_table == has_classes)
    throw ScenarioError(fmt::format("{}: give either grading classes [[grading.class]] or a grading table, not {}",
                                    g.where(keys::grading_table), has_table ? "both" : "neither"));
  const std::string first = mats.front().base.name;
  if (has_table) {
    const std::string path = resolve_path(sc.file, g.text(keys::grading_table));
    const double cut = g.number(keys::grading_cut);
    const auto cm = material_index(mats, g.text(keys::grading_coarse_material, first),
                                   g.where(keys::grading_coarse_material));
    const auto fm = material_index(mats, g.text(keys::grading_fine_material, first),
                                   g.where(keys::grading_fine_material));
    try {
      sc.grading = grading_from_table(read_grading_table(path), cut, cm, fm);
    } catch (const std::exception& e) {
      throw ScenarioError(fmt::format("{}: {}", g.where(keys::grading_table), e.what()));
    }
    if (grading_fines_content(sc.grading) <= 0)
      throw ScenarioError(
          fmt::format("{}: no part of the table lies below the cut {}", g.where(keys::grading_cut), mm(cut)));
    sc.grading_source = path;
    g.finish();
    return;
  }
  const std::string def_law = g.choice(keys::grading_distribution);
  double sum = 0;
  std::size_t k = 0;
  for (Section c : g.subs(keys::grading_class)) {
    GradingClass gc;
    gc.kind = c.choice(keys::class_kind) == "fine" ? Kind::Fine : Kind::Coarse;
    gc.d_min = c.number(keys::class_d_min);
    gc.d_max = c.number(keys::class_d_max, gc.d_min);
    if (gc.d_min > gc.d_max)
      throw ScenarioError(fmt::format("{}: d_min = {} is larger than d_max = {} (need d_min <= d_max)",
                                      c.where(keys::class_d_min), mm(gc.d_min), mm(gc.d_max)));
    gc.mass_fraction = c.number(keys::class_fraction);
    gc.material = material_index(mats, c.text(keys::class_material, first), c.where(keys::class_material));
    gc.law = law_of(c.choice(keys::class_distribution, def_law));
    c.finish();
    sum += gc.mass_fraction;
    sc.grading.classes.push_back(gc);
    ++k;
  }
  if (sc.grading.classes.empty())
    throw ScenarioError(
        fmt::format("{}: at least one [[grading.class]] is needed", g.where(keys::grading_class)));
  if (std::abs(sum - 1.0) > 1e-6)
    throw ScenarioError(fmt::format("{}: the mass fractions of the {} classes sum to {:.6g}, they must sum to 1 (within 1e-6)",
                                    g.where("class[*].fraction"), k, sum));
  sc.grading_source = "classes";
  g.finish();
}

void read_specimen(Section s, const std::vector<MaterialSpec>& mats, SpecimenScenario& sc) {
  SpecimenSpec& p = sc.specimen;
  const std::string method = s.choice(keys::specimen_method);
  p.method = method == "deposit" ? SpecimenSpec::Method::Deposit
           : method == "file"    ? SpecimenSpec::Method::File : SpecimenSpec::Method::Grow;
  if (p.method == SpecimenSpec::Method::File && !s.has(keys::specimen_porosity)) {
    p.porosity_as_loaded = true;  // a loaded packing has the porosity it has
  } else if (const auto n0 = s.number_or_word(keys::specimen_porosity)) {
    p.porosity = *n0;
    p.porosity_tolerance = s.number(keys::specimen_porosity_tolerance);
  } else {
    p.densest = true;
  }
  if (p.method == SpecimenSpec::Method::File) {
    p.packing = resolve_path(sc.file, s.text(keys::specimen_packing));
    p.relax_loaded = s.boolean(keys::specimen_relax);
  }
  p.wall_material = material_index(mats, s.text(keys::specimen_wall_material, mats.front().base.name),
                                   s.where(keys::specimen_wall_material));
  p.place_solid_fraction = s.number(keys::specimen_place_solid_fraction);
  p.grow_friction = s.number(keys::specimen_grow_friction);
  p.grow_rate = s.number(keys::specimen_grow_rate);
  {
    const std::string order = s.choice(keys::specimen_grow_order);
    p.grow_order = order == "together"         ? SpecimenSpec::GrowOrder::Together
                   : order == "skeleton-first" ? SpecimenSpec::GrowOrder::SkeletonFirst
                   : order == "force-biased"   ? SpecimenSpec::GrowOrder::ForceBiased
                                               : SpecimenSpec::GrowOrder::CoarseFirst;
  }
  p.force_biased_step = s.number(keys::specimen_force_biased_step);
  p.grow_overlap = s.number(keys::specimen_grow_overlap);
  p.cloud_solid_fraction = s.number(keys::specimen_cloud_solid_fraction);
  p.compact = s.boolean(keys::specimen_compact);
  p.restitution = s.number(keys::specimen_restitution);
  p.damping = s.number(keys::specimen_damping);
  p.grow_damping = s.number(keys::specimen_grow_damping);
  p.gravity = s.boolean(keys::specimen_gravity);
  p.ufr_limit = s.number(keys::specimen_ufr);
  // Grown specimens of coupled runs come to rest on the run's base unless
  // the file says otherwise (issue 13: no locked-in growth stresses, no
  // floating fines when the water starts).
  p.rest = s.boolean(keys::specimen_rest, sc.simulation.kind == "suffusion" && p.method == SpecimenSpec::Method::Grow);
  p.rest_max_steps = static_cast<std::uint64_t>(s.integer(keys::specimen_rest_max_steps));
  p.rest_ufr = s.number(keys::specimen_rest_ufr);
  p.rest_max_drop = s.number(keys::specimen_rest_max_drop);
  p.rest_free_fines = s.number(keys::specimen_rest_free_fines);
  p.overlap_limit = s.number(keys::specimen_overlap_limit);
  p.max_steps = static_cast<std::uint64_t>(s.integer(keys::specimen_max_steps));
  p.progress_s = s.number(keys::specimen_progress);
  p.layers = static_cast<int>(s.integer(keys::specimen_layers));
  s.finish();
}

void read_plate(Section s, const std::vector<MaterialSpec>& mats, SpecimenScenario& sc) {
  PlateSpec& p = sc.plate;
  p.enabled = true;
  p.hole = s.number(keys::plate_hole);
  p.pitch = s.number(keys::plate_pitch);
  if (!(p.pitch > p.hole))
    throw ScenarioError(fmt::format("{}: pitch {} must be larger than the hole {}", s.where(keys::plate_pitch),
                                    mm(p.pitch), mm(p.hole)));
  const auto off = s.numbers(keys::plate_offset);
  if (off.size() != 2)
    throw ScenarioError(fmt::format("{}: needs two lengths [x, y]", s.where(keys::plate_offset)));
  p.offset_x = off[0];
  p.offset_y = off[1];
  p.material = material_index(mats, s.text(keys::plate_material, mats[sc.specimen.wall_material].base.name),
                              s.where(keys::plate_material));
  s.finish();
}

void read_confinement(Section s, SpecimenScenario& sc) {
  ConfinementSpec& c = sc.confinement;
  c.enabled = true;
  c.stress = s.number(keys::confinement_stress);
  c.isotropic = s.choice(keys::confinement_mode) == "isotropic";
  c.tolerance = s.number(keys::confinement_tolerance);
  c.ufr = s.number(keys::confinement_ufr);
  c.hold = s.number(keys::confinement_hold);
  c.settle = s.number(keys::confinement_settle);
  c.max_speed = s.number(keys::confinement_max_speed);
  c.max_strain_rate = s.number(keys::confinement_max_strain_rate);
  c.alpha = s.number(keys::confinement_alpha);
  c.max_steps = static_cast<std::uint64_t>(s.integer(keys::confinement_max_steps));
  s.finish();
}

void cross_check(Section root, SpecimenScenario& sc) {
  if (!sc.plate.enabled) return;
  Section plate = root.sub("plate");
  for (std::size_t k = 0; k < sc.grading.classes.size(); ++k) {
    const auto& c = sc.grading.classes[k];
    if (c.kind == Kind::Fine && !(c.d_max < sc.plate.hole))
      throw ScenarioError(fmt::format(
          "{}: the holes ({}) do not let the fines of grading class {} pass (d_max = {}; key 'grading.class[{}].d_max'); "
          "fines must be smaller than the plate holes", plate.where(keys::plate_hole), mm(sc.plate.hole), k + 1, mm(c.d_max), k));
  }
}

}  // namespace

SpecimenScenario read_specimen_scenario(ScenarioReader& reader) {
  Section root = reader.root();
  return read_specimen_sections(root);
}

SpecimenScenario read_specimen_sections(Section& root) {
  SpecimenScenario sc;
  sc.file = root.file();
  sc.simulation = read_simulation(root.sub("simulation"));
  sc.container = read_container(root.sub("container"));
  sc.materials = read_materials(root);
  read_grading(root.sub("grading"), sc.materials, sc);
  read_specimen(root.sub("specimen"), sc.materials, sc);
  if (root.has_table("plate")) read_plate(root.sub("plate"), sc.materials, sc);
  if (root.has_table("confinement")) read_confinement(root.sub("confinement"), sc);
  // Contact dashpots by default where grains sit in water (suffusion) and in a triaxial test (a global
  // viscous force on absolute velocities would resist the shearing itself).
  sc.dem = read_dem_settings(root.sub("dem"), sc.simulation.threads,
                             sc.simulation.kind == "suffusion" || sc.simulation.kind == "triaxial");
  cross_check(root, sc);
  if (!sc.specimen.densest && sc.specimen.method != SpecimenSpec::Method::File) {
    // Every class needs room: the largest particle must fit the container.
    double dmax = 0;
    for (const auto& c : sc.grading.classes) dmax = std::max(dmax, c.d_max);
    const Vec3 lo = sc.container.lo(), hi = sc.container.hi();
    for (int k = 0; k < 3; ++k)
      if (dmax >= hi[k] - lo[k])
        throw ScenarioError(fmt::format("{}: the largest particle ({}) does not fit the container",
                                        root.sub("grading").where("class[*].d_max"), mm(dmax)));
  }
  return sc;
}

SpecimenScenario read_specimen_scenario(const std::string& path) {
  ScenarioReader r = ScenarioReader::from_file(path);
  return read_specimen_scenario(r);
}

}  // namespace dfmdem
