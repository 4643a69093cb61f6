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

const std::vector<std::string> kLaws = {"number", "mass", "log-mass"};
const char* kLawHelp =
    "size law within a class: \"number\" = diameters uniform by count (the thesis' linear distribution), "
    "\"mass\" = mass passing linear in d, \"log-mass\" = mass passing linear in log d";

void read_grading(Section g, const std::vector<MaterialSpec>& mats, SpecimenScenario& sc) {
  const bool has_table = g.has("table");
  const bool has_classes = g.has("class");
  if (has_table == has_classes)
    throw ScenarioError(fmt::format("{}: give either grading classes [[grading.class]] or a grading table, not {}",
                                    g.where("table"), has_table ? "both" : "neither"));
  if (has_table) {
    const std::string path = resolve_path(sc.file, g.text("table", "", "grading table CSV (size_mm,percent_passing), relative to the scenario file"));
    const double cut = g.number_required("cut", "m", 1e-7, 10, "coarse/fine cut: diameters below are fines");
    const std::string first = mats.front().base.name;
    const auto cm = material_index(mats, g.text("coarse_material", first, "material of the coarse part"), g.where("coarse_material"));
    const auto fm = material_index(mats, g.text("fine_material", first, "material of the fine part"), g.where("fine_material"));
    try {
      sc.grading = grading_from_table(read_grading_table(path), cut, cm, fm);
    } catch (const std::exception& e) {
      throw ScenarioError(fmt::format("{}: {}", g.where("table"), e.what()));
    }
    if (grading_fines_content(sc.grading) <= 0)
      throw ScenarioError(fmt::format("{}: no part of the table lies below the cut {}", g.where("cut"), mm(cut)));
    sc.grading_source = path;
    g.finish();
    return;
  }
  const std::string def_law = g.choice("distribution", "number", kLaws, kLawHelp);
  double sum = 0;
  std::size_t k = 0;
  for (Section c : g.subs("class", "one [[grading.class]] per size class")) {
    GradingClass gc;
    gc.kind = c.choice("kind", "coarse", {"coarse", "fine"}, "skeleton (coarse) or mobile (fine) particles") == "fine"
                  ? Kind::Fine : Kind::Coarse;
    gc.d_min = c.number_required("d_min", "m", 1e-7, 10, "smallest diameter");
    gc.d_max = c.number("d_max", gc.d_min, "m", 1e-7, 10, "largest diameter (default: d_min, one size)");
    if (gc.d_min > gc.d_max)
      throw ScenarioError(fmt::format("{}: d_min = {} is larger than d_max = {} (need d_min <= d_max)",
                                      c.where("d_min"), mm(gc.d_min), mm(gc.d_max)));
    gc.mass_fraction = c.number_required("fraction", "-", 0, 1, "share of the total solid mass (all classes sum to 1)");
    gc.material = material_index(mats, c.text("material", mats.front().base.name, "material name from [[materials]]"),
                                 c.where("material"));
    gc.law = law_of(c.choice("distribution", def_law, kLaws, kLawHelp));
    c.finish();
    sum += gc.mass_fraction;
    sc.grading.classes.push_back(gc);
    ++k;
  }
  if (sc.grading.classes.empty())
    throw ScenarioError(fmt::format("{}: at least one [[grading.class]] is needed", g.where("class")));
  if (std::abs(sum - 1.0) > 1e-6)
    throw ScenarioError(fmt::format("{}: the mass fractions of the {} classes sum to {:.6g}, they must sum to 1 (within 1e-6)",
                                    g.where("class[*].fraction"), k, sum));
  sc.grading_source = "classes";
  g.finish();
}

void read_specimen(Section s, const std::vector<MaterialSpec>& mats, SpecimenScenario& sc) {
  SpecimenSpec& p = sc.specimen;
  const std::string method = s.choice("method", "grow", {"grow", "deposit", "file"},
      "(a) grow: random placement at reduced radius + radius growth; (b) deposit: gravity deposition "
      "(+ compaction); (c) file: load a packing");
  p.method = method == "deposit" ? SpecimenSpec::Method::Deposit
           : method == "file"    ? SpecimenSpec::Method::File : SpecimenSpec::Method::Grow;
  if (s.is_text("porosity") && s.text("porosity", "", "") == "densest") {
    p.densest = true;
  } else if (p.method == SpecimenSpec::Method::File && !s.has("porosity")) {
    p.porosity_as_loaded = true;  // a loaded packing has the porosity it has
  } else {
    p.porosity = s.number_required("porosity", "-", 0.05, 0.95,
        "target porosity n0 = void / container volume, or \"densest\" (method = \"file\": optional, "
        "the loaded packing's)");
    p.porosity_tolerance = s.number("porosity_tolerance", 0.0, "-", 0.0, 0.05,
        "grow: when the growth jams short of porosity, retry at the jam + 0.005 (force-biased: + 0.001) up to "
        "porosity + porosity_tolerance, and report the porosity reached (0: the target or an error)");
  }
  if (p.method == SpecimenSpec::Method::File) {
    p.packing = resolve_path(sc.file, s.text("packing", "", "packing file to load (x y z r [kind] [material]), relative to the scenario"));
    p.relax_loaded = s.boolean("relax", true, "file: relax the loaded packing to equilibrium (false: keep positions as read)");
  }
  p.wall_material = material_index(mats, s.text("wall_material", mats.front().base.name, "material of the container walls"),
                                   s.where("wall_material"));
  p.place_solid_fraction = s.number("place_solid_fraction", p.place_solid_fraction, "-", 0.01, 0.45,
      "grow: solid fraction of the random placement at reduced radius");
  p.grow_friction = s.number("grow_friction", p.grow_friction, "-", 0, 10, "grow: friction while the radii grow");
  p.grow_rate = s.number("grow_rate", p.grow_rate, "-", 1e-8, 1e-2, "grow: largest relative radius increase per step (the fines stage of coarse-first: 5 x)");
  {
    const std::string order = s.choice("grow_order", "coarse-first", {"coarse-first", "skeleton-first", "together", "force-biased"},
        "grow: \"coarse-first\" grows the coarse skeleton with the fines at half size in its pores, then the fines; "
        "\"skeleton-first\" grows the coarse alone, then places the fines at random in the skeleton's pore space "
        "(at 0.8 of their size, where they fit at full size) and grows them there (denser skeletons, faster); "
        "\"together\" grows all radii alike; \"force-biased\" packs the coarse skeleton by the force-biased "
        "algorithm (a geometric rearrangement, no DEM) to 0.99 of its size, then goes on as skeleton-first "
        "(densest skeletons; for dense targets: a loose skeleton without growth contacts relaxes slowly)");
    p.grow_order = order == "together"         ? SpecimenSpec::GrowOrder::Together
                   : order == "skeleton-first" ? SpecimenSpec::GrowOrder::SkeletonFirst
                   : order == "force-biased"   ? SpecimenSpec::GrowOrder::ForceBiased
                                               : SpecimenSpec::GrowOrder::CoarseFirst;
  }
  p.force_biased_step = s.number("force_biased_step", p.force_biased_step, "-", 1e-8, 1e-3,
      "grow_order = \"force-biased\": decrease of the outer radius scale per iteration (smaller: denser, slower)");
  p.grow_overlap = s.number("grow_overlap", p.grow_overlap, "-", 1e-5, 0.1,
      "grow: growth pauses while an overlap exceeds this share of the smaller radius");
  p.cloud_solid_fraction = s.number("cloud_solid_fraction", p.cloud_solid_fraction, "-", 0.01, 0.45,
      "deposit: solid fraction of the loose cloud the particles fall from");
  p.compact = s.boolean("compact", p.compact, "deposit: lower the lid to the container height after deposition");
  p.restitution = s.number("restitution", p.restitution, "-", 0.01, 1,
      "normal dashpot restitution during generation (a numerical device; the run uses [[materials]])");
  p.damping = s.number("damping", p.damping, "-", 0, 1,
      "global viscous damping during relaxation under gravity, as a share of one contact's critical damping "
      "(small: it also brakes falling particles)");
  p.grow_damping = s.number("grow_damping", p.grow_damping, "-", 0, 1,
      "global viscous damping while the radii grow, as a share of one contact's critical damping");
  p.gravity = s.boolean("gravity", p.gravity, "relax to equilibrium under the [dem] gravity");
  p.ufr_limit = s.number("ufr", p.ufr_limit, "-", 1e-6, 1, "unbalanced force ratio that counts as equilibrium");
  p.rest = s.boolean("rest", p.rest,
                     "method a: after the generation, settle on the run's base (the outlet plate where there is one) with the "
                     "top wall off and buoyancy in suffusion scenarios, until the fines stop landing (docs/specimen.md)");
  p.rest_max_steps = static_cast<std::uint64_t>(
      s.integer("rest_max_steps", static_cast<std::int64_t>(p.rest_max_steps), 1000, 100000000,
                "step budget of the rest stage"));
  p.rest_ufr = s.number("rest_ufr", p.rest_ufr, "-", 1e-6, 1,
                        "rest stage: unbalanced force ratio below which the specimen is at rest (gravity-level "
                        "contact forces: a fine rocking in its pocket weighs as much as the mean contact force)");
  p.rest_max_drop = s.number("rest_max_drop", p.rest_max_drop, "-", 0, 1000,
                             "rest stage: deepest landing of a fine below where the growth left it, in mean coarse "
                             "diameters (0: no limit; 0.5 keeps it within its pore, unsupported where that has no floor)");
  p.rest_free_fines = s.number("rest_free_fines", p.rest_free_fines, "-", 0, 1,
                               "rest stage: share of fines without contact below which the fines rest");
  p.overlap_limit = s.number("overlap_limit", p.overlap_limit, "-", 1e-6, 0.5,
      "largest accepted overlap as a share of the smaller radius");
  p.max_steps = static_cast<std::uint64_t>(s.integer("max_steps", static_cast<std::int64_t>(p.max_steps), 1, std::int64_t(1) << 40,
      "step budget of the whole generation"));
  p.progress_s = s.number("progress", p.progress_s, "s", 0, 1e6, "wall-clock interval of progress lines (0: none)");
  p.layers = static_cast<int>(s.integer("layers", 5, 1, 1000, "number of equal layers of the fines-spread report"));
  s.finish();
}

void read_plate(Section s, const std::vector<MaterialSpec>& mats, SpecimenScenario& sc) {
  PlateSpec& p = sc.plate;
  p.enabled = true;
  p.hole = s.number_required("hole", "m", 1e-7, 10, "side of the square holes");
  p.pitch = s.number_required("pitch", "m", 1e-7, 10, "hole centre spacing (hole + bar width)");
  if (!(p.pitch > p.hole))
    throw ScenarioError(fmt::format("{}: pitch {} must be larger than the hole {}", s.where("pitch"), mm(p.pitch), mm(p.hole)));
  const auto off = s.numbers("offset", "m", -10, 10, "[x, y] of one hole centre (default [0, 0])");
  if (!off.empty()) {
    if (off.size() != 2) throw ScenarioError(fmt::format("{}: needs two lengths [x, y]", s.where("offset")));
    p.offset_x = off[0];
    p.offset_y = off[1];
  }
  p.material = material_index(mats, s.text("material", mats[sc.specimen.wall_material].base.name, "plate material"),
                              s.where("material"));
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
          "fines must be smaller than the plate holes", plate.where("hole"), mm(sc.plate.hole), k + 1, mm(c.d_max), k));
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
  if (root.has("plate")) read_plate(root.sub("plate"), sc.materials, sc);
  sc.dem = read_dem_settings(root.sub("dem"), sc.simulation.threads);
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
