#include "scenario/keys.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "fluid/options.hpp"

namespace dfmdem::keys {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Where a key lives: its section and the readers that take that section.
struct Place {
  const char* section;
  unsigned readers;
};
constexpr Place kTop{"", Dem | Specimen | Suffusion | Triaxial};
constexpr Place kSimulation{"simulation", Dem | Specimen | Suffusion | Triaxial};
constexpr Place kContainer{"container", Dem | Specimen | Suffusion | Triaxial};
constexpr Place kMaterial{"materials[]", Dem | Specimen | Suffusion | Triaxial};
constexpr Place kGrading{"grading", Specimen | Suffusion | Triaxial};
constexpr Place kClass{"grading.class[]", Specimen | Suffusion | Triaxial};
constexpr Place kSpecimen{"specimen", Specimen | Suffusion | Triaxial};
constexpr Place kPlate{"plate", Specimen | Suffusion};
constexpr Place kConfinement{"confinement", Specimen | Suffusion | Triaxial};
constexpr Place kDem{"dem", Dem | Specimen | Suffusion | Triaxial};
constexpr Place kTriaxial{"triaxial", Triaxial};
constexpr Place kCloudTop{"", Dem};
constexpr Place kCloud{"cloud[]", Dem};
constexpr Place kRun{"run", Dem | Suffusion};
constexpr Place kCoupledRun{"run", Suffusion};
constexpr Place kRegion{"run.region[]", Suffusion};
constexpr Place kFluid{"fluid", Suffusion};
constexpr Place kFlow{"flow", Suffusion};
constexpr Place kSeepageSimulation{"simulation", Seepage};
constexpr Place kSeepageFluid{"fluid", Seepage};
constexpr Place kColumn{"column", Seepage};
constexpr Place kLoading{"loading", Seepage};
constexpr Place kOutput{"output", Seepage};

// A default: fixed (a value or a word), derived from other keys, or none.
struct Def {
  Key::Default kind = Key::Default::Fixed;
  double value = 0;
  std::string word;
  std::vector<double> values;
  std::string text;  // derived / none: what describe prints
};
Def v(double x) {
  return {Key::Default::Fixed, x, "", {}, ""};
}
Def w(std::string s) {
  return {Key::Default::Fixed, 0, std::move(s), {}, ""};
}
Def vs(std::vector<double> x) {
  return {Key::Default::Fixed, 0, "", std::move(x), ""};
}
Def derived(std::string how) {
  return {Key::Default::Derived, 0, "", {}, std::move(how)};
}
Def required(const std::string& when = "") {
  return {Key::Default::None,
          0,
          "",
          {},
          "(required" + (when.empty() || when[0] == ';' ? when : " " + when) + ")"};
}
Def optional(const std::string& absent) {
  return {Key::Default::None, 0, "", {}, "(none: " + absent + ")"};
}

Key make(Place p, const char* name, Type type, const char* unit, Def d, std::string help) {
  Key k;
  k.section = p.section;
  k.name = name;
  k.type = type;
  k.unit = unit;
  k.def = d.kind;
  k.value = d.value;
  k.word = d.word;
  k.values = d.values;
  k.help = std::move(help);
  k.readers = p.readers;
  k.default_text = d.text;
  return k;
}

Key number(Place p, const char* name, const char* unit, Def d, double lo, double hi,
           std::string help, std::string also = "") {
  Key k = make(p, name, Type::Number, unit, d, std::move(help));
  k.min = lo;
  k.max = hi;
  k.also = std::move(also);
  if (k.def == Key::Default::Fixed)
    k.default_text = k.word.empty() ? fmt::format("{}", k.value) : "\"" + k.word + "\"";
  return k;
}

Key integer(Place p, const char* name, Def d, double lo, double hi, std::string help) {
  Key k = make(p, name, Type::Integer, "-", d, std::move(help));
  k.min = lo;
  k.max = hi;
  if (k.def == Key::Default::Fixed)
    k.default_text = fmt::format("{}", static_cast<std::int64_t>(k.value));
  return k;
}

Key choice(Place p, const char* name, Def d, std::vector<std::string> allowed, std::string help) {
  Key k = make(p, name, Type::Choice, "-", d, std::move(help));
  k.choices = std::move(allowed);
  if (k.def == Key::Default::Fixed) k.default_text = "\"" + k.word + "\"";
  return k;
}

Key text(Place p, const char* name, Def d, std::string help) {
  Key k = make(p, name, Type::Text, "-", d, std::move(help));
  if (k.def == Key::Default::Fixed) k.default_text = "\"" + k.word + "\"";
  return k;
}

Key boolean(Place p, const char* name, Def d, std::string help) {
  Key k = make(p, name, Type::Boolean, "-", d, std::move(help));
  if (k.def == Key::Default::Fixed) k.default_text = k.value != 0 ? "true" : "false";
  return k;
}

Key numbers(Place p, const char* name, const char* unit, Def d, double lo, double hi,
            std::string help) {
  Key k = make(p, name, Type::Numbers, unit, d, std::move(help));
  k.min = lo;
  k.max = hi;
  if (k.def == Key::Default::Fixed) k.default_text = fmt::format("[{}]", fmt::join(k.values, ", "));
  return k;
}

Key tables(Place p, const char* name, std::string absent, std::string help) {
  Key k = make(p, name, Type::Tables, "-", derived(std::move(absent)), std::move(help));
  return k;
}

// Defaults of the fluid options: the model preset's (fluid::fluid_preset).
using Options = fluid::FluidOptions;
const Options& preset(const char* model) {
  static const Options d = fluid::fluid_preset("dfmdem"), t = fluid::fluid_preset("thesis");
  return std::string(model) == "thesis" ? t : d;
}
std::string by_model(const std::string& dfmdem, const std::string& thesis) {
  return dfmdem == thesis ? dfmdem + " (both models)"
                          : dfmdem + " (model \"thesis\": " + thesis + ")";
}
std::string by_model(double dfmdem, double thesis) {
  return by_model(fmt::format("{}", dfmdem), fmt::format("{}", thesis));
}
std::string by_model(bool dfmdem, bool thesis) {
  return by_model(std::string(dfmdem ? "true" : "false"), std::string(thesis ? "true" : "false"));
}
std::string by_model(int dfmdem, int thesis) {
  return by_model(fmt::format("{}", dfmdem), fmt::format("{}", thesis));
}
// The default of a fluid option: its value in each preset.
template <class T>
Def model_default(T Options::*field) {
  return derived(by_model(preset("dfmdem").*field, preset("thesis").*field));
}
// The same for a choice whose allowed values are listed in the order of the option's enum.
template <class E>
Def model_default(const std::vector<std::string>& names, E Options::*field) {
  auto name = [&](const char* model) {
    return "\"" + names.at(static_cast<std::size_t>(preset(model).*field)) + "\"";
  };
  return derived(by_model(name("dfmdem"), name("thesis")));
}

// Choice lists in the order of their enums (Section::choice_index).
const std::vector<std::string> kSchemes = {"implicit", "explicit", "steady"};  // fluid::Scheme
const std::vector<std::string> kGrainDiameters = {"sauter", "fines"};      // fluid::GrainDiameter
const std::vector<std::string> kFaceAreas = {"full", "open"};              // fluid::FaceArea
const std::vector<std::string> kForces = {"linear", "plain", "gradient"};  // fluid::ForceModel
const std::vector<std::string> kKcPorosities = {"cell", "coarse_pores"};   // fluid::KcPorosity
const std::vector<std::string> kTransfers = {"containing", "nearest"};     // fluid::TransferRule
const std::vector<std::string> kBookings = {"centre", "overlap"};     // fluid::FinesBookingRule
const std::vector<std::string> kFlowLaws = {"darcy", "forchheimer"};  // fluid::FlowLaw
const std::vector<std::string> kLaws = {"number", "mass", "log-mass"};
const char* kLawHelp =
    "size law within a class: \"number\" = diameters uniform by count (the thesis' linear "
    "distribution), "
    "\"mass\" = mass passing linear in d, \"log-mass\" = mass passing linear in log d";
const char* kDtHelp = "time step in s, or \"auto\" (0.1 x the stability limit)";

}  // namespace

std::string Key::range_text() const {
  switch (type) {
    case Type::Integer:
      return fmt::format("[{}, {}]", static_cast<std::int64_t>(min),
                         static_cast<std::int64_t>(max));
    case Type::Choice: {
      std::string list;
      for (const auto& a : choices) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
      return "one of " + list;
    }
    case Type::Text:
    case Type::Tables:
      return "any";
    case Type::Boolean:
      return "true or false";
    case Type::Number:
    case Type::Numbers: {
      const bool l = std::isfinite(min), h = std::isfinite(max);
      const std::string u = (unit.empty() || unit == "-") ? "" : " " + unit;
      std::string r = l && h ? fmt::format("[{}, {}]{}", min, max, u)
                      : l    ? fmt::format(">= {}{}", min, u)
                      : h    ? fmt::format("<= {}{}", max, u)
                             : std::string("any");
      if (!also.empty()) r += " or \"" + also + "\"";
      return r;
    }
  }
  return "any";
}

const char* type_name(Type t) {
  switch (t) {
    case Type::Number:
      return "number";
    case Type::Integer:
      return "integer";
    case Type::Choice:
    case Type::Text:
      return "string";
    case Type::Boolean:
      return "boolean";
    case Type::Numbers:
      return "array";
    case Type::Tables:
      return "array of tables";
  }
  return "?";
}

std::string reader_names(unsigned bits) {
  std::string out;
  for (auto [bit, name] :
       {std::pair{Dem, "kind = \"dem\""}, std::pair{Seepage, "kind = \"seepage\""},
        std::pair{Suffusion, "kind = \"suffusion\""}, std::pair{Specimen, "dfmdem specimen"},
        std::pair{Triaxial, "kind = \"triaxial\""}})
    if (bits & bit) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

// ---------------------------------------------------------------- [simulation]
const Key simulation_kind =
    choice(kSimulation, "kind", w("dem"), {"dem", "seepage", "suffusion", "triaxial"},
           "what the run does: DEM only, fluid only (S1), coupled suffusion, or a drained triaxial test "
           "(`dfmdem triaxial`)");
const Key simulation_name =
    text(kSimulation, "name", w("dfmdem"), "a label for the run, echoed in summary.json");
const Key simulation_seed =
    integer(kSimulation, "seed", v(1), 0, static_cast<double>(std::int64_t(1) << 62),
            "random seed; same seed, same specimen");
const Key simulation_threads = integer(kSimulation, "threads", v(1), 1, 256, "OpenMP threads");

// ---------------------------------------------------------------- [container]
const Key container_shape =
    choice(kContainer, "shape", w("box"), {"box", "cylinder"}, "container shape");
const Key container_size = numbers(kContainer, "size", "m", required("with shape = \"box\""), 0,
                                   1e3, "box edge lengths [Lx, Ly, Lz] (three, > 0), box [0, L]");
const Key container_diameter =
    number(kContainer, "diameter", "m", required("with shape = \"cylinder\""), 1e-6, 1e3,
           "cylinder inner diameter (axis z through x = y = 0)");
const Key container_height =
    number(kContainer, "height", "m", required("with shape = \"cylinder\""), 1e-6, 1e3,
           "cylinder height, from z = 0");
const Key container_wall_material = text(kContainer, "wall_material", w(""),
                                         "material of the container walls of a DEM run (\"\": the "
                                         "first [[materials]]; specimens and suffusion "
                                         "runs take [specimen] wall_material)");

// ---------------------------------------------------------------- [[materials]]
const Key materials = tables(kTop, "materials", "one material \"default\" with the defaults below",
                             "one [[materials]] table per material");
const Key material_name =
    text(kMaterial, "name", derived("\"material<k>\" (k = 0, 1, ... in file order)"),
         "name that grading classes and walls refer to");
const Key material_density =
    number(kMaterial, "density", "kg/m^3", v(2650), 1, 1e5, "solid density rho_s");
const Key material_young =
    number(kMaterial, "young", "Pa", required("with poisson; not with kn, kt"), 1, 1e13,
           "Young's modulus E (stiffness from modulus, docs/theory/dem.md)");
const Key material_poisson =
    number(kMaterial, "poisson", "-", required("with young"), 0, 0.2 - 1e-12,
           "Poisson's ratio nu; the lattice relations need nu < 0.2");
const Key material_kn = number(kMaterial, "kn", "N/m", v(1e6), 1e-3, 1e15,
                               "normal stiffness of one particle (series rule between two)");
const Key material_kt = number(kMaterial, "kt", "N/m", derived("kn / 2"), 0, 1e15,
                               "tangential stiffness of one particle");
const Key material_friction =
    number(kMaterial, "friction", "-", v(0.5), 0, 10, "Coulomb friction coefficient mu");
const Key material_restitution = number(kMaterial, "restitution", "-", v(1.0), 1e-6, 1,
                                        "restitution coefficient of the normal dashpot (1: none)");
const Key material_cohesion =
    number(kMaterial, "cohesion", "N", v(0), 0, 1e9, "bond shear strength F_s0 (0: cohesionless)");
const Key material_bond_break =
    number(kMaterial, "bond_break", "m", v(0), 0, 1, "tensile break distance X_b of a bond");

// ---------------------------------------------------------------- [grading]
const Key grading_table =
    text(kGrading, "table", optional("[[grading.class]] instead; one of the two"),
         "grading table CSV (size_mm,percent_passing), relative to the scenario file");
const Key grading_cut = number(kGrading, "cut", "m", required("with table"), 1e-7, 10,
                               "table: coarse/fine cut, diameters below are fines");
const Key grading_coarse_material =
    text(kGrading, "coarse_material", derived("the first [[materials]]"),
         "table: material of the coarse part");
const Key grading_fine_material =
    text(kGrading, "fine_material", derived("the first [[materials]]"),
         "table: material of the fine part");
const Key grading_distribution = choice(kGrading, "distribution", w("number"), kLaws,
                                        std::string("classes: default of each class; ") + kLawHelp);
const Key grading_class = tables(kGrading, "class", "none: table instead; one of the two",
                                 "one [[grading.class]] per size class");
const Key class_kind = choice(kClass, "kind", w("coarse"), {"coarse", "fine"},
                              "skeleton (coarse) or mobile (fine) particles");
const Key class_d_min = number(kClass, "d_min", "m", required(), 1e-7, 10, "smallest diameter");
const Key class_d_max =
    number(kClass, "d_max", "m", derived("d_min (one size)"), 1e-7, 10, "largest diameter");
const Key class_fraction = number(kClass, "fraction", "-", required(), 0, 1,
                                  "share of the total solid mass (all classes sum to 1)");
const Key class_material = text(kClass, "material", derived("the first [[materials]]"),
                                "material name from [[materials]]");
const Key class_distribution =
    choice(kClass, "distribution", derived("[grading] distribution"), kLaws, kLawHelp);

// ---------------------------------------------------------------- [specimen]
const Key specimen_method = choice(
    kSpecimen, "method", w("grow"), {"grow", "deposit", "file"},
    "(a) grow: random placement at reduced radius + radius growth; (b) deposit: gravity deposition "
    "(+ compaction); (c) file: load a packing");
const Key specimen_porosity =
    number(kSpecimen, "porosity", "-",
           required("; method = \"file\": optional, the loaded packing's"), 0.05, 0.95,
           "target porosity n0 = void / container volume, or \"densest\" (the densest the "
           "generator reaches)",
           "densest");
const Key specimen_porosity_tolerance =
    number(kSpecimen, "porosity_tolerance", "-", v(0), 0, 0.05,
           "grow: when the growth jams short of porosity, retry at the jam + 0.005 (force-biased: "
           "+ 0.001) up to "
           "porosity + porosity_tolerance, and report the porosity reached (0: the target or an "
           "error); not with "
           "porosity = \"densest\"");
const Key specimen_packing =
    text(kSpecimen, "packing", required("with method = \"file\""),
         "file: packing file to load (x y z r [kind] [material]), relative to the scenario");
const Key specimen_relax =
    boolean(kSpecimen, "relax", v(1),
            "file: relax the loaded packing to equilibrium (false: keep positions as read)");
const Key specimen_wall_material =
    text(kSpecimen, "wall_material", derived("the first [[materials]]"),
         "material of the container walls");
const Key specimen_place_solid_fraction =
    number(kSpecimen, "place_solid_fraction", "-", v(0.30), 0.01, 0.45,
           "grow: solid fraction of the random placement at reduced radius");
const Key specimen_grow_friction =
    number(kSpecimen, "grow_friction", "-", v(0), 0, 10, "grow: friction while the radii grow");
const Key specimen_grow_rate = number(
    kSpecimen, "grow_rate", "-", v(2e-5), 1e-8, 1e-2,
    "grow: largest relative radius increase per step (the fines stage of coarse-first: 5 x)");
const Key specimen_grow_order =
    choice(kSpecimen, "grow_order", w("coarse-first"),
           {"coarse-first", "skeleton-first", "together", "force-biased"},
           "grow: \"coarse-first\" grows the coarse skeleton with the fines at half size in its "
           "pores, then the fines; "
           "\"skeleton-first\" grows the coarse alone, then places the fines at random in the "
           "skeleton's pore space "
           "(at 0.8 of their size, where they fit at full size) and grows them there (denser "
           "skeletons, faster); "
           "\"together\" grows all radii alike; \"force-biased\" packs the coarse skeleton by the "
           "force-biased "
           "algorithm (a geometric rearrangement, no DEM) to 0.99 of its size, then goes on as "
           "skeleton-first "
           "(densest skeletons; for dense targets: a loose skeleton without growth contacts "
           "relaxes slowly)");
const Key specimen_force_biased_step =
    number(kSpecimen, "force_biased_step", "-", v(5e-7), 1e-8, 1e-3,
           "grow_order = \"force-biased\": decrease of the outer radius scale per iteration "
           "(smaller: denser, slower)");
const Key specimen_grow_overlap =
    number(kSpecimen, "grow_overlap", "-", v(0.005), 1e-5, 0.1,
           "grow: growth pauses while an overlap exceeds this share of the smaller radius");
const Key specimen_cloud_solid_fraction =
    number(kSpecimen, "cloud_solid_fraction", "-", v(0.25), 0.01, 0.45,
           "deposit: solid fraction of the loose cloud the particles fall from");
const Key specimen_compact = boolean(
    kSpecimen, "compact", v(1), "deposit: lower the lid to the container height after deposition");
const Key specimen_restitution = number(kSpecimen, "restitution", "-", v(0.3), 0.01, 1,
                                        "normal dashpot restitution during generation (a numerical "
                                        "device; the run uses [[materials]])");
const Key specimen_damping = number(kSpecimen, "damping", "-", v(0.005), 0, 1,
                                    "global viscous damping during relaxation under gravity, as a "
                                    "share of one contact's critical damping "
                                    "(small: it also brakes falling particles)");
const Key specimen_grow_damping = number(
    kSpecimen, "grow_damping", "-", v(0.1), 0, 1,
    "global viscous damping while the radii grow, as a share of one contact's critical damping");
const Key specimen_gravity =
    boolean(kSpecimen, "gravity", v(1), "relax to equilibrium under the [dem] gravity");
const Key specimen_ufr = number(kSpecimen, "ufr", "-", v(0.01), 1e-6, 1,
                                "unbalanced force ratio that counts as equilibrium");
const Key specimen_rest = boolean(kSpecimen, "rest", derived("true for method = \"grow\" in kind = \"suffusion\", else false"),
                                  "method a: after the generation, settle on the run's base (the "
                                  "outlet plate where there is one) with the "
                                  "top wall off and buoyancy in suffusion scenarios, until the "
                                  "fines stop landing (docs/specimen.md)");
const Key specimen_rest_max_steps = integer(kSpecimen, "rest_max_steps", v(100000), 1000, 100000000,
                                            "step budget of the rest stage");
const Key specimen_rest_ufr = number(
    kSpecimen, "rest_ufr", "-", v(0.1), 1e-6, 1,
    "rest stage: unbalanced force ratio below which the specimen is at rest (gravity-level "
    "contact forces: a fine rocking in its pocket weighs as much as the mean contact force)");
const Key specimen_rest_max_drop = number(
    kSpecimen, "rest_max_drop", "-", v(0), 0, 1000,
    "rest stage: deepest landing of a fine below where the growth left it, in mean coarse "
    "diameters (0: no limit; 0.5 keeps it within its pore, unsupported where that has no floor)");
const Key specimen_rest_free_fines =
    number(kSpecimen, "rest_free_fines", "-", v(0.05), 0, 1,
           "rest stage: share of fines without contact below which the fines rest");
const Key specimen_overlap_limit =
    number(kSpecimen, "overlap_limit", "-", v(0.01), 1e-6, 0.5,
           "largest accepted overlap as a share of the smaller radius");
const Key specimen_max_steps =
    integer(kSpecimen, "max_steps", v(2000000), 1, static_cast<double>(std::int64_t(1) << 40),
            "step budget of the whole generation");
const Key specimen_progress = number(kSpecimen, "progress", "s", v(10), 0, 1e6,
                                     "wall-clock interval of progress lines (0: none)");
const Key specimen_layers = integer(kSpecimen, "layers", v(5), 1, 1000,
                                    "number of equal layers of the fines-spread report");

// ---------------------------------------------------------------- [plate]
const Key plate_hole = number(kPlate, "hole", "m", required("with [plate]"), 1e-7, 10,
                              "side of the square holes (no [plate]: no outlet plate)");
const Key plate_pitch = number(kPlate, "pitch", "m", required("with [plate]"), 1e-7, 10,
                               "hole centre spacing (hole + bar width), > hole");
const Key plate_offset =
    numbers(kPlate, "offset", "m", vs({0, 0}), -10, 10, "[x, y] of one hole centre");
const Key plate_material =
    text(kPlate, "material", derived("[specimen] wall_material"), "plate material");

// ---------------------------------------------------------------- [confinement]
const Key confinement_stress =
    number(kConfinement, "stress", "Pa", required("with [confinement]"), 1, 1e8,
           "effective confining stress p' the servo walls consolidate the specimen to and hold during the run "
           "(docs/specimen.md \"Confinement\")");
const Key confinement_mode = choice(kConfinement, "mode", w("isotropic"), {"isotropic", "k0"},
                                    "\"isotropic\": top platen and side walls under the stress; \"k0\": the "
                                    "top platen under it, the sides fixed (no lateral strain: a K0 loading)");
const Key confinement_tolerance =
    number(kConfinement, "tolerance", "-", v(0.02), 1e-4, 0.5,
           "consolidated when every controlled wall's stress, averaged over `hold`, is within this of the target");
const Key confinement_ufr = number(
    kConfinement, "ufr", "-", v(0.05), 1e-6, 1,
    "consolidated only at rest: the unbalanced force ratio at the end of two successive hold windows within the "
    "tolerance must lie below this (a stress reached while the grains still move is lost when they settle)");
const Key confinement_hold = number(kConfinement, "hold", "s", v(1e-3), 1e-6, 10,
                                    "window over which the wall stresses are averaged to judge the consolidation");
const Key confinement_settle = number(
    kConfinement, "settle", "s", v(0), 0, 10,
    "the consolidated specimen counts as at rest only after this long on target under the run's contact law "
    "(successive `hold` windows, at least two): a loose specimen that reads p' for two windows and then "
    "collapses is held until it stands (docs/specimen.md \"Confinement\")");
const Key confinement_max_speed =
    number(kConfinement, "max_speed", "m/s", v(0.02), 1e-6, 10, "cap on the servo walls' speed");
const Key confinement_max_strain_rate = number(
    kConfinement, "max_strain_rate", "1/s", v(0.5), 1e-6, 1e4,
    "cap on each servo wall's speed over its distance from the centre: every axis strains at most this fast "
    "(quasi-static: inertial number ~ rate d sqrt(rho / p'), 7e-4 for S4 at 25 kPa)");
const Key confinement_alpha = number(kConfinement, "alpha", "-", v(0.5), 0.01, 0.99,
                                     "servo relaxation factor: the gain is alpha A / (k_n N_c dt)");
const Key confinement_max_steps = integer(kConfinement, "max_steps", v(2000000), 1000, 1e9,
                                          "step budget of the consolidation (it fails beyond)");

// ---------------------------------------------------------------- [triaxial]
const Key triaxial_strain_rate = number(
    kTriaxial, "strain_rate", "1/s", v(0.5), 1e-6, 1e4,
    "axial strain rate of the platen after consolidation to sigma_3 ([confinement] stress); quasi-static "
    "while the inertial number rate d50 sqrt(rho_s / p') stays below 1e-3 (a rate giving above 0.1 at "
    "sigma_3 is refused)");
const Key triaxial_max_axial_strain =
    number(kTriaxial, "max_axial_strain", "-", v(0.15), 1e-4, 0.5, "the test ends at this axial strain");
const Key triaxial_record_strain =
    number(kTriaxial, "record_strain", "-", v(5e-4), 1e-6, 0.05,
           "axial strain between rows of triaxial.csv (each row averages the wall stresses over its interval)");
const Key triaxial_peak_window = number(
    kTriaxial, "peak_window", "-", v(0.005), 0, 0.1,
    "the peak is the largest q of the rows averaged over this much axial strain (0: of single rows; a small "
    "specimen's q jumps with stick-slip events)");
const Key triaxial_vtk_strain = number(kTriaxial, "vtk_strain", "-", v(0.025), 0, 0.5,
                                       "axial strain between ParaView snapshots (0: the first and the last only)");
const Key triaxial_wall_friction =
    number(kTriaxial, "wall_friction", "-", v(0), 0, 10,
           "friction coefficient of the platens and the lateral wall (0: smooth platens and a frictionless "
           "membrane, the usual DEM idealisation)");
const Key triaxial_plots = boolean(kTriaxial, "plots", v(1), "draw plots/ (q and volumetric strain against axial strain)");

// ---------------------------------------------------------------- [dem]
const Key dem_dt = number(kDem, "dt", "s", w("auto"), 1e-12, 1, kDtHelp, "auto");  // 0 is no time step: "auto" is its own value (issue 18)
const Key dem_damping =
    number(kDem, "damping", "-", v(0.01), 0, 10,
           "damping ratio: of the global viscous damping as a fraction of optimal (docs/theory/dem.md), or of the "
           "contact dashpots (damping_form)");
const Key dem_damping_form = choice(
    kDem, "damping_form", derived("\"contacts\" in kind = \"suffusion\" and \"triaxial\", else \"velocity\""),
    {"velocity", "contacts"},
    "where `damping` acts in a run: \"velocity\" a global viscous force on each grain's absolute velocity "
    "(docs/theory/dem.md; in water it adds to the drag), \"contacts\" a normal dashpot of damping ratio `damping` on "
    "every contact (unless the material's restitution damps more), global damping off (docs/theory/dem.md)");
const Key dem_skin =
    number(kDem, "skin", "m", v(0), 0, 1, "Verlet distance; 0: 20 % of the smallest radius");
const Key dem_gravity =
    numbers(kDem, "gravity", "m/s^2", vs({0, 0, -9.81}), -1e4, 1e4, "gravity vector [gx, gy, gz]");
const Key dem_sort_every = integer(kDem, "sort_every", v(8), 0, 1000000,
                                   "spatial re-sort every N neighbour-list builds (0: never)");

// ---------------------------------------------------------------- [[cloud]]
const Key cloud = tables(kCloudTop, "cloud", "none (a DEM run needs one)",
                         "loose random spheres a DEM run starts from, one [[cloud]] per class");
const Key cloud_count = integer(kCloud, "count", required(), 1, 100000000, "number of spheres");
const Key cloud_d_min = number(kCloud, "d_min", "m", required(), 1e-9, 10, "smallest diameter");
const Key cloud_d_max = number(kCloud, "d_max", "m", required(), 1e-9, 10,
                               "largest diameter (uniform in [d_min, d_max])");
const Key cloud_kind = choice(kCloud, "kind", w("coarse"), {"coarse", "fine"}, "particle kind");
const Key cloud_material =
    text(kCloud, "material", derived("the first [[materials]]"), "material name");

// ---------------------------------------------------------------- [run]
const Key run_duration = number(kRun, "duration", "s", v(0.01), 0, 1e6, "simulated time");
const Key run_monitor_interval = number(kRun, "monitor_interval", "s", derived("duration / 100"), 0,
                                        1e6, "time between time-series rows");
const Key run_vtk_interval = number(kRun, "vtk_interval", "s", derived("duration / 10"), 0, 1e6,
                                    "time between ParaView snapshots (0: first and last only)");
const Key run_layers =
    integer(kRun, "layers", v(5), 1, 1000, "number of horizontal layers for the fines shares");
const Key run_plots = boolean(kRun, "plots", v(1), "write PNG plots at the end");
const Key run_layer_numbering =
    choice(kCoupledRun, "layer_numbering", w("top-down"), {"top-down", "bottom-up"},
           "layer 1 at the top (top-down) or at the bottom (bottom-up)");
const Key run_checkpoint_steps =
    integer(kRun, "checkpoint_steps", v(0), 0, static_cast<double>(std::int64_t(1) << 50),
            "checkpoint every N DEM steps (0: by wall time only)");
const Key run_checkpoint_wall = number(kRun, "checkpoint_wall", "s", v(60), 0, 1e7,
                                "checkpoint at least every T wall-clock seconds (0: off)");
const Key run_checkpoint_interval =
    number(kRun, "checkpoint_interval", "s", v(0), 0, 1e6,
           "checkpoint after every multiple of T simulated seconds, at the next point where a restart is exact "
           "(the same steps in every run of the scenario; 0: off)");
const Key run_checkpoint_keep = integer(kRun, "checkpoint_keep", v(2), 1, 1000,
                                 "newest checkpoints kept in checkpoints/");
const Key run_max_output_gb =
    number(kRun, "max_output_gb", "-", v(20), 1e-6, 1e6,
           "refuse a run whose estimated outputs (snapshots, series) exceed this many gigabytes (1e9 bytes)");
const Key run_max_memory_gb =
    number(kRun, "max_memory_gb", "-", v(0), 0, 1e6,
           "refuse a run whose estimated memory (50 MB + 2 kB per particle) exceeds this many gigabytes (0: 80 % of "
           "this machine's memory)");
const Key run_max_particles = number(kRun, "max_particles", "-", v(5e7), 1, 1e12,
                                     "refuse a run whose estimated particle count exceeds this");
const Key run_region = tables(kCoupledRun, "region", "none",
                              "monitor boxes for local fines density, porosity and fluid velocity");
const Key region_name =
    text(kRegion, "name", derived("\"region<k>\" (k = 1, 2, ...)"), "label in regions.csv");
const Key region_lo = numbers(kRegion, "lo", "m", required(), -1e3, 1e3, "lower corner [x, y, z]");
const Key region_hi = numbers(kRegion, "hi", "m", required(), -1e3, 1e3, "upper corner [x, y, z]");

// ---------------------------------------------------------------- [fluid]
const Key fluid_model =
    choice(kFluid, "model", w("dfmdem"), {"dfmdem", "thesis"},
           "option preset (docs/theory/README.md): \"dfmdem\" or \"thesis\" (fines-mean d_m, open face "
           "areas, plain pressure force, nearest-centroid transfer); the keys below override "
           "single options, their defaults are the preset's");
const Key fluid_scheme =
    choice(kFluid, "scheme", model_default(kSchemes, &Options::scheme), kSchemes,
           "time scheme of the compressible Darcy flow (steady: incompressible)");
const Key fluid_viscosity = number(kFluid, "viscosity", "Pa s", model_default(&Options::viscosity),
                                   1e-6, 1e3, "dynamic viscosity mu_f");
const Key fluid_density = number(kFluid, "density", "kg/m^3", model_default(&Options::density), 1,
                                 1e5, "fluid density rho_f (drag, buoyancy, gradient)");
const Key fluid_compressibility =
    number(kFluid, "compressibility", "1/Pa", model_default(&Options::compressibility), 1e-15, 1e-3,
           "fluid compressibility beta (water: 4.615e-7 / 999.75)");
const Key fluid_grain_diameter = choice(
    kFluid, "grain_diameter", model_default(kGrainDiameters, &Options::grain_diameter),
    kGrainDiameters,
    "d_m of Kozeny-Carman: the Sauter diameter of the cell's solids, or the mean fines diameter");
const Key fluid_face_area =
    choice(kFluid, "face_area", model_default(kFaceAreas, &Options::face_area), kFaceAreas,
           "conductance area of a face: the whole triangle, or its part open to flow");
const Key fluid_pressure_force = choice(
    kFluid, "pressure_force", model_default(kForces, &Options::force), kForces,
    "pressure force on coarse particles (docs/theory/coupling.md): linear pressure per cell integrated exactly, the "
    "thesis' plain sum p_c a_kc, or -V grad p");
const Key fluid_kc_porosity = choice(
    kFluid, "kc_porosity", model_default(kKcPorosities, &Options::kc_porosity), kKcPorosities,
    "porosity in Kozeny-Carman: the cell's, or that of the space between the coarse (the fines' "
    "packing; "
    "the thesis preset, whose open face areas already take the coarse out)");
const Key fluid_porosity_min =
    number(kFluid, "porosity_min", "-", model_default(&Options::porosity_min), 1e-4, 0.5,
           "porosity floor of a cell");
const Key fluid_porosity_max_kc =
    number(kFluid, "porosity_max_kc", "-", model_default(&Options::porosity_max_kc), 0.3, 0.99,
           "Kozeny-Carman is evaluated at min(phi, this) (it diverges at phi -> 1)");
const Key fluid_wall_surface = boolean(
    kFluid, "wall_surface", model_default(&Options::wall_surface),
    "the side walls' area counts as wetted surface in the hydraulic radius of the cells along them "
    "(Mehta and Hawley 1969: K / M^2, B M, M = 1 + S_wall / S_solid)");
const Key fluid_virtual_radius =
    number(kFluid, "virtual_radius", "-", model_default(&Options::virtual_radius_factor), 0, 3,
           "solid radius of the virtual boundary vertices / mean coarse radius (0: none)");
const Key fluid_transfer =
    choice(kFluid, "transfer", model_default(kTransfers, &Options::transfer), kTransfers,
           "remesh state transfer: from the old cell containing the new centroid, or the nearest "
           "old centroid");
const Key fluid_fines_booking =
    choice(kFluid, "fines_booking", model_default(kBookings, &Options::fines_booking), kBookings,
           "fines' volume per cell: all to the cell of the centre (the thesis: a crossing is a "
           "jump of V_fine in "
           "dV_p/dt), or split by the cells their spheres overlap (a fine crossing a face moves "
           "its volume "
           "continuously)");
const Key fluid_flow_law =
    choice(kFluid, "flow_law", model_default(kFlowLaws, &Options::flow_law), kFlowLaws,
           "face flow law: Darcy's linear law (the thesis; overestimates the flow above Re_p ~ "
           "10), or Darcy plus "
           "Ergun's inertial term (-grad p = mu q / K + B q abs(q))");
const Key fluid_forchheimer_tolerance =
    number(kFluid, "forchheimer_tolerance", "-", model_default(&Options::forchheimer_tolerance),
           1e-10, 0.1,
           "Forchheimer iterations of a fluid step stop when the face fluxes change by less than "
           "this (relative)");
const Key fluid_forchheimer_max_iterations = integer(
    kFluid, "forchheimer_max_iterations", model_default(&Options::forchheimer_max_iterations), 1,
    1000, "Forchheimer iterations (pressure solves) of a fluid step at most");
const Key fluid_drag = choice(
    kFluid, "drag", derived(by_model(std::string("\"resistance\""), std::string("\"thesis\""))),
    {"resistance", "difelice", "thesis"},
    "fluid force on the grains: \"resistance\" (each grain takes its wetted-surface share of its "
    "cell's "
    "flow resistance: water and grains exchange one momentum; docs/theory/coupling.md), Di "
    "Felice's drag "
    "on the fines only, or the thesis' variant of it (one-way, docs/theory/coupling.md)");
const Key fluid_fines_pressure_force = boolean(
    kFluid, "fines_pressure_force", derived("true with drag = \"resistance\", else false"),
    "pressure-gradient force -V grad p on the fines (part of the momentum exchange with drag = "
    "\"resistance\"; off in the thesis)");
const Key fluid_buoyancy =
    boolean(kFluid, "buoyancy", v(1), "buoyancy -rho_f V g on every particle");
const Key fluid_dt =
    number(kFluid, "dt", "s", optional("steps_per_update instead; not both"), 1e-12, 1.0,
           "fluid time step dt_f (a whole multiple of a fixed [dem] dt)");
const Key fluid_steps_per_update =
    integer(kFluid, "steps_per_update", v(100), 1, 1000000,
            "DEM steps per fluid step (dt_f = N dt; 100 in the thesis)");
const Key fluid_remesh_every =
    integer(kFluid, "remesh_every", v(1), 1, 1000000,
            "fluid steps per mesh rebuild (in between the mesh moves with the coarse)");

// ---------------------------------------------------------------- [flow]
const Key flow_schedule =
    choice(kFlow, "schedule", w("constant"), {"constant", "steps", "ramp", "cyclic"},
           "gradient schedule over time since the flow started");
const Key flow_gradient =
    number(kFlow, "gradient", "-", v(1.0), -1e4, 1e4,
           "hydraulic gradient i (constant: i; ramp: i at the start; cyclic: amplitude; "
           "steps: i before the first step), over the container's height or, under [confinement], over the "
           "platen's height above the base (dp = i rho_f g h)");
const Key flow_dp =
    number(kFlow, "dp", "Pa", optional("gradient instead; not both"), 0, 1e9,
           "pressure drop inlet -> outlet, kept under [confinement] too (i = dp / (rho_f g L), L = container height)");
const Key flow_step_times =
    numbers(kFlow, "step_times", "s", required("with schedule = \"steps\""), 0, 1e6,
            "steps: times (since the flow start) of the gradient steps, increasing");
const Key flow_step_values =
    numbers(kFlow, "step_values", "-", required("with schedule = \"steps\""), -1e4, 1e4,
            "steps: gradient from each step time on (one per time)");
const Key flow_ramp_to = number(kFlow, "ramp_to", "-", required("with schedule = \"ramp\""), -1e4,
                                1e4, "ramp: gradient reached at ramp_duration and kept");
const Key flow_ramp_duration =
    number(kFlow, "ramp_duration", "s", required("with schedule = \"ramp\""), 0, 1e6,
           "ramp: duration of the ramp");
const Key flow_period =
    number(kFlow, "period", "s", required("with schedule = \"cyclic\""), 1e-9, 1e6,
           "cyclic: period of i(t) = gradient sin(2 pi t / period) (reverses the flow)");
const Key flow_direction =
    choice(kFlow, "direction", w("downward"), {"downward", "upward"},
           "flow direction: downward = inlet at the top, outlet at the bottom plate");
const Key flow_start =
    number(kFlow, "start", "s", v(0), 0, 1e6,
           "time the flow starts; before it the specimen settles in still water (i = 0)");

// ---------------------------------------------------------------- kind = "seepage"
const Key seepage_kind =
    choice(kSeepageSimulation, "kind", w("seepage"), {"seepage"}, "simulation kind");
const Key seepage_name = text(kSeepageSimulation, "name", w("seepage"), "run name");
const Key seepage_model = choice(kSeepageFluid, "model", w("dfmdem"), {"dfmdem", "thesis"},
                                 "fluid model preset (docs/theory/README.md)");
const Key seepage_scheme = choice(
    kSeepageFluid, "scheme", model_default(kSchemes, &Options::scheme), kSchemes, "time scheme");
const Key seepage_dt = number(kSeepageFluid, "dt", "s", v(1e-8), 1e-15, 1.0, "fluid time step");
const Key seepage_viscosity =
    number(kSeepageFluid, "viscosity", "Pa s", v(1.01e-3), 1e-6, 1e3, "dynamic viscosity mu_f");
const Key seepage_compressibility =
    number(kSeepageFluid, "compressibility", "1/Pa", v(fluid::kWaterCompressibility), 1e-15, 1e-3,
           "fluid compressibility beta (water: 4.615e-7 / 999.75)");
const Key column_mesh = choice(kColumn, "mesh", w("1d"), {"1d", "3d"},
                               "1d: column of cells; 3d: tetrahedral mesh of the column");
const Key column_length = number(kColumn, "length", "m", v(1.0), 1e-6, 1e3, "column length L");
const Key column_dx =
    number(kColumn, "dx", "m", v(0.01), 1e-6, 1e3, "cell size along the column (at most length)");
const Key column_porosity = number(kColumn, "porosity", "-", v(0.2), 1e-3, 1.0, "porosity phi");
const Key column_permeability =
    number(kColumn, "permeability", "m^2", v(1e-10), 1e-25, 1.0, "intrinsic permeability K");
const Key column_width =
    number(kColumn, "width", "m", v(0.02), 1e-6, 10.0, "3d: side of the square cross-section");
const Key column_lattice_xy =
    integer(kColumn, "lattice_xy", v(3), 2, 50, "3d: lattice points per side");
const Key column_jitter =
    number(kColumn, "jitter", "-", v(0.1), 0.0, 0.3, "3d: lattice jitter, fraction of the spacing");
const Key loading_p_top =
    number(kLoading, "p_top", "Pa", v(1e5), -1e9, 1e9, "pressure at the top from t = 0");
const Key loading_p_bottom =
    number(kLoading, "p_bottom", "Pa", v(0), -1e9, 1e9, "pressure at the bottom outlet");
const Key loading_bottom = choice(kLoading, "bottom", w("outlet"), {"outlet", "impermeable"},
                                  "bottom surface: outlet at p_bottom or impermeable");
const Key loading_p_initial =
    number(kLoading, "p_initial", "Pa", v(0), -1e9, 1e9, "initial pressure inside");
const Key output_times = numbers(kOutput, "times", "s", vs({1e-7, 5e-7, 1e-6}), 0.0, 1e6,
                                 "profile output times (ascending)");

// clang-format off
const std::vector<const Key*>& all() {
  static const std::vector<const Key*> table = {
      &simulation_kind, &simulation_name, &simulation_seed, &simulation_threads,
      &container_shape, &container_size, &container_diameter, &container_height,
      &container_wall_material,
      &materials, &cloud,
      &material_name, &material_density, &material_young, &material_poisson, &material_kn,
      &material_kt, &material_friction, &material_restitution, &material_cohesion,
      &material_bond_break,
      &grading_table, &grading_cut, &grading_coarse_material, &grading_fine_material,
      &grading_distribution, &grading_class,
      &class_kind, &class_d_min, &class_d_max, &class_fraction, &class_material,
      &class_distribution,
      &specimen_method, &specimen_porosity, &specimen_porosity_tolerance, &specimen_packing,
      &specimen_relax, &specimen_wall_material, &specimen_place_solid_fraction,
      &specimen_grow_friction, &specimen_grow_rate, &specimen_grow_order,
      &specimen_force_biased_step, &specimen_grow_overlap, &specimen_cloud_solid_fraction,
      &specimen_compact, &specimen_restitution, &specimen_damping, &specimen_grow_damping,
      &specimen_gravity, &specimen_ufr, &specimen_rest, &specimen_rest_max_steps,
      &specimen_rest_ufr, &specimen_rest_max_drop, &specimen_rest_free_fines,
      &specimen_overlap_limit, &specimen_max_steps, &specimen_progress, &specimen_layers,
      &plate_hole, &plate_pitch, &plate_offset, &plate_material,
      &confinement_stress, &confinement_mode, &confinement_tolerance, &confinement_ufr, &confinement_hold, &confinement_settle, &confinement_max_speed,
      &confinement_max_strain_rate, &confinement_alpha, &confinement_max_steps,
      &triaxial_strain_rate, &triaxial_max_axial_strain, &triaxial_record_strain, &triaxial_peak_window, &triaxial_vtk_strain,
      &triaxial_wall_friction, &triaxial_plots,
      &dem_dt, &dem_damping, &dem_damping_form, &dem_skin, &dem_gravity, &dem_sort_every,
      &cloud_count, &cloud_d_min, &cloud_d_max, &cloud_kind, &cloud_material,
      &run_duration, &run_monitor_interval, &run_vtk_interval, &run_layers, &run_plots,
      &run_layer_numbering, &run_checkpoint_steps, &run_checkpoint_wall, &run_checkpoint_interval, &run_checkpoint_keep,
      &run_max_output_gb, &run_max_memory_gb, &run_max_particles,
      &run_region,
      &region_name, &region_lo, &region_hi,
      &fluid_model, &fluid_scheme, &fluid_viscosity, &fluid_density, &fluid_compressibility,
      &fluid_grain_diameter, &fluid_face_area, &fluid_pressure_force, &fluid_kc_porosity,
      &fluid_porosity_min, &fluid_porosity_max_kc, &fluid_wall_surface, &fluid_virtual_radius,
      &fluid_transfer, &fluid_fines_booking, &fluid_flow_law, &fluid_forchheimer_tolerance,
      &fluid_forchheimer_max_iterations, &fluid_drag, &fluid_fines_pressure_force,
      &fluid_buoyancy, &fluid_dt, &fluid_steps_per_update, &fluid_remesh_every,
      &flow_schedule, &flow_gradient, &flow_dp, &flow_step_times, &flow_step_values,
      &flow_ramp_to, &flow_ramp_duration, &flow_period, &flow_direction, &flow_start,
      &seepage_kind, &seepage_name,
      &seepage_model, &seepage_scheme, &seepage_dt, &seepage_viscosity, &seepage_compressibility,
      &column_mesh, &column_length, &column_dx, &column_porosity, &column_permeability,
      &column_width, &column_lattice_xy, &column_jitter,
      &loading_p_top, &loading_p_bottom, &loading_bottom, &loading_p_initial,
      &output_times};
  return table;
}
// clang-format on

}  // namespace dfmdem::keys
