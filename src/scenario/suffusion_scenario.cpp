#include "scenario/suffusion_scenario.hpp"

#include <cmath>

#include <fmt/format.h>

namespace dfmdem {

namespace {

void read_fluid(Section f, const SpecimenScenario& sc, FluidRunSpec& out) {
  out.model = f.choice("model", "dfmdem", {"dfmdem", "thesis"},
                       "option preset (SPEC 5.3): \"dfmdem\" (the defaults below) or \"thesis\" "
                       "(fines-mean d_m, open face areas, plain pressure force, nearest-centroid transfer); "
                       "the keys below override single options");
  fluid::FluidOptions& o = out.options;
  o = fluid::fluid_preset(out.model);
  const std::string scheme = f.choice("scheme", o.scheme == fluid::Scheme::Explicit ? "explicit" : "implicit",
                                      {"implicit", "explicit", "steady"},
                                      "time scheme of the compressible Darcy flow (steady: incompressible)");
  o.scheme = scheme == "explicit" ? fluid::Scheme::Explicit
             : scheme == "steady" ? fluid::Scheme::Steady
                                  : fluid::Scheme::Implicit;
  o.viscosity = f.number("viscosity", o.viscosity, "Pa s", 1e-6, 1e3, "dynamic viscosity mu_f");
  o.density = f.number("density", o.density, "kg/m^3", 1, 1e5, "fluid density rho_f (drag, buoyancy, gradient)");
  o.compressibility = f.number("compressibility", o.compressibility, "-", 1e-15, 1e-3,
                               "fluid compressibility beta [1/Pa] (default: water, 4.615e-7 / 999.75)");
  const std::string dm = f.choice("grain_diameter", o.grain_diameter == fluid::GrainDiameter::Sauter ? "sauter" : "fines",
                                  {"sauter", "fines"},
                                  "d_m of Kozeny-Carman: the Sauter diameter of the cell's solids, or the mean fines diameter");
  o.grain_diameter = dm == "sauter" ? fluid::GrainDiameter::Sauter : fluid::GrainDiameter::FinesMean;
  o.face_area = f.choice("face_area", o.face_area == fluid::FaceArea::Full ? "full" : "open", {"full", "open"},
                         "conductance area of a face: the whole triangle, or its part open to flow") == "full"
                    ? fluid::FaceArea::Full
                    : fluid::FaceArea::Open;
  const char* force_names[] = {"linear", "plain", "gradient"};
  const std::string force = f.choice("pressure_force", force_names[static_cast<int>(o.force)],
                                     {"linear", "plain", "gradient"},
                                     "pressure force on coarse particles (SPEC 6): linear pressure per cell integrated "
                                     "exactly, the thesis' plain sum p_c a_kc, or -V grad p");
  o.force = force == "plain" ? fluid::ForceModel::Plain
            : force == "gradient" ? fluid::ForceModel::Gradient
                                  : fluid::ForceModel::Linear;
  o.kc_porosity = f.choice("kc_porosity", o.kc_porosity == fluid::KcPorosity::Cell ? "cell" : "coarse_pores",
                           {"cell", "coarse_pores"},
                           "porosity in Kozeny-Carman: the cell's, or that of the space between the coarse (the "
                           "fines' packing; the thesis preset, whose open face areas already take the coarse out)") ==
                          "cell"
                      ? fluid::KcPorosity::Cell
                      : fluid::KcPorosity::CoarsePores;
  o.porosity_min = f.number("porosity_min", o.porosity_min, "-", 1e-4, 0.5, "porosity floor of a cell");
  o.porosity_max_kc = f.number("porosity_max_kc", o.porosity_max_kc, "-", 0.3, 0.99,
                               "Kozeny-Carman is evaluated at min(phi, this) (it diverges at phi -> 1)");
  o.wall_surface = f.boolean("wall_surface", o.wall_surface,
                             "the side walls' area counts as wetted surface in the hydraulic radius of the cells along "
                             "them (Mehta and Hawley 1969: K / M^2, B M, M = 1 + S_wall / S_solid); off in the thesis");
  o.virtual_radius_factor =
      f.number("virtual_radius", o.virtual_radius_factor, "-", 0, 3,
               "solid radius of the virtual boundary vertices / mean coarse radius (0: none; thesis preset 1.1)");
  o.transfer = f.choice("transfer", o.transfer == fluid::TransferRule::Containing ? "containing" : "nearest",
                        {"containing", "nearest"},
                        "remesh state transfer: from the old cell containing the new centroid, or the nearest old centroid") ==
                       "containing"
                   ? fluid::TransferRule::Containing
                   : fluid::TransferRule::NearestCentroid;
  o.fines_booking = f.choice("fines_booking", o.fines_booking == fluid::FinesBookingRule::Overlap ? "overlap" : "centre",
                             {"overlap", "centre"},
                             "fines' volume per cell: split by the cells their spheres overlap (a fine crossing a face "
                             "moves its volume continuously), or all to the cell of the centre (the thesis: a crossing "
                             "is a jump of V_fine in dV_p/dt)") == "overlap"
                        ? fluid::FinesBookingRule::Overlap
                        : fluid::FinesBookingRule::Centre;
  const bool thesis = out.model == "thesis";
  o.flow_law = f.choice("flow_law", thesis ? "darcy" : "forchheimer", {"forchheimer", "darcy"},
                        "face flow law: Darcy plus Ergun's inertial term (-grad p = mu q / K + B q abs(q)), or "
                        "Darcy's linear law (the thesis; overestimates the flow above Re_p ~ 10)") == "darcy"
                   ? fluid::FlowLaw::Darcy
                   : fluid::FlowLaw::Forchheimer;
  o.forchheimer_tolerance =
      f.number("forchheimer_tolerance", o.forchheimer_tolerance, "-", 1e-10, 0.1,
               "Forchheimer iterations of a fluid step stop when the face fluxes change by less than this (relative)");
  o.forchheimer_max_iterations = static_cast<int>(
      f.integer("forchheimer_max_iterations", o.forchheimer_max_iterations, 1, 1000,
                "Forchheimer iterations (pressure solves) of a fluid step at most"));
  out.drag = f.choice("drag", thesis ? "thesis" : "resistance", {"resistance", "difelice", "thesis"},
                      "fluid force on the grains: \"resistance\" (each grain takes its wetted-surface share of its "
                      "cell's flow resistance: water and grains exchange one momentum; docs/theory/coupling.md), "
                      "Di Felice's drag on the fines only, or the thesis' variant of it (one-way, SPEC 6)");
  out.fines_pressure_force =
      f.boolean("fines_pressure_force", out.drag == "resistance",
                "pressure-gradient force -V grad p on the fines (default: on with drag = \"resistance\", where it is "
                "part of the momentum exchange; off in the thesis)");
  out.buoyancy = f.boolean("buoyancy", true, "buoyancy -rho_f V g on every particle");
  const double dt = sc.dem.dt;
  if (f.has("dt") && f.has("steps_per_update"))
    throw ScenarioError(fmt::format("{}: give either the fluid step dt or steps_per_update, not both", f.where("dt")));
  if (f.has("dt")) {
    const double dtf = f.number_required("dt", "s", 1e-12, 1.0, "fluid time step dt_f (a multiple of the DEM step)");
    if (!(dt > 0))
      throw ScenarioError(fmt::format("{}: needs a fixed [dem] dt (not \"auto\") to be a multiple of", f.where("dt")));
    const double n = dtf / dt;
    if (std::abs(n - std::round(n)) > 1e-6 * n || std::round(n) < 1)
      throw ScenarioError(fmt::format("{}: dt_f = {:.6g} s is not a whole multiple of the DEM step {:.6g} s",
                                      f.where("dt"), dtf, dt));
    out.steps_per_update = static_cast<int>(std::round(n));
  } else {
    out.steps_per_update = static_cast<int>(f.integer("steps_per_update", 100, 1, 1000000,
                                                      "DEM steps per fluid step (dt_f = N dt; 100 in the thesis)"));
  }
  out.remesh_every = static_cast<int>(f.integer("remesh_every", 1, 1, 1000000,
                                                "fluid steps per mesh rebuild (in between the mesh moves with the coarse)"));
  f.finish();
}

void read_flow(Section s, const SpecimenScenario& sc, const FluidRunSpec& fluid, FlowSpec& out) {
  out.length = sc.container.shape == ContainerSpec::Shape::Box ? sc.container.size.z : sc.container.height;
  const double rho_g_l = fluid.options.density * fluid.options.gravity * out.length;
  fluid::GradientSchedule& g = out.schedule;
  const std::string kind = s.choice("schedule", "constant", {"constant", "steps", "ramp", "cyclic"},
                                    "gradient schedule over time since the flow started");
  g.kind = kind == "steps"  ? fluid::GradientSchedule::Kind::Steps
           : kind == "ramp" ? fluid::GradientSchedule::Kind::Ramp
           : kind == "cyclic" ? fluid::GradientSchedule::Kind::Cyclic
                              : fluid::GradientSchedule::Kind::Constant;
  if (s.has("gradient") && s.has("dp"))
    throw ScenarioError(fmt::format("{}: give either the hydraulic gradient or dp, not both", s.where("gradient")));
  if (s.has("dp")) {
    const double dp = s.number_required("dp", "Pa", 0, 1e9,
                                        "pressure drop inlet -> outlet (i = dp / (rho_f g L), L = container height)");
    g.gradient = dp / rho_g_l;
  } else {
    g.gradient = s.number("gradient", 1.0, "-", -1e4, 1e4,
                          "hydraulic gradient i (constant: i; ramp: i at the start; cyclic: amplitude; steps: i "
                          "before the first step)");
  }
  if (g.kind == fluid::GradientSchedule::Kind::Steps) {
    g.step_times = s.numbers("step_times", "s", 0, 1e6, "steps: times (since the flow start) of the gradient steps", true);
    g.step_values = s.numbers("step_values", "-", -1e4, 1e4, "steps: gradient from each step time on", true);
    if (g.step_times.size() != g.step_values.size())
      throw ScenarioError(fmt::format("{}: {} values for {} step_times (need one value per time)", s.where("step_values"),
                                      g.step_values.size(), g.step_times.size()));
    for (std::size_t k = 1; k < g.step_times.size(); ++k)
      if (g.step_times[k] <= g.step_times[k - 1])
        throw ScenarioError(fmt::format("{}: must increase", s.where("step_times")));
  }
  if (g.kind == fluid::GradientSchedule::Kind::Ramp) {
    g.ramp_to = s.number_required("ramp_to", "-", -1e4, 1e4, "ramp: gradient reached at ramp_duration and kept");
    g.ramp_duration = s.number_required("ramp_duration", "s", 0, 1e6, "ramp: duration of the ramp");
  }
  if (g.kind == fluid::GradientSchedule::Kind::Cyclic)
    g.period = s.number_required("period", "s", 1e-9, 1e6,
                                 "cyclic: period of i(t) = gradient sin(2 pi t / period) (reverses the flow)");
  out.direction = s.choice("direction", "downward", {"downward", "upward"},
                           "flow direction: downward = inlet at the top, outlet at the bottom plate") == "upward"
                      ? fluid::FlowDirection::Upward
                      : fluid::FlowDirection::Downward;
  out.start = s.number("start", 0.0, "s", 0, 1e6,
                       "time the flow starts; before it the specimen settles in still water (i = 0)");
  s.finish();
}

void read_coupled_run(Section s, CoupledRunSpec& out) {
  out.run = read_run_keys(s);
  out.layers_top_down = s.choice("layer_numbering", "top-down", {"top-down", "bottom-up"},
                                 "layer 1 at the top (top-down) or at the bottom (bottom-up)") == "top-down";
  out.checkpoint_steps = static_cast<std::uint64_t>(
      s.integer("checkpoint_steps", 0, 0, std::int64_t(1) << 50, "checkpoint every N DEM steps (0: by wall time only)"));
  out.checkpoint_wall = s.number("checkpoint_wall", 60.0, "s", 0, 1e7,
                                 "checkpoint at least every T wall-clock seconds (0: off)");
  out.checkpoint_keep =
      static_cast<int>(s.integer("checkpoint_keep", 2, 1, 1000, "newest checkpoints kept in checkpoints/"));
  int k = 0;
  for (Section r : s.subs("region", "monitor boxes for local fines density, porosity and fluid velocity")) {
    RegionSpec reg;
    reg.name = r.text("name", fmt::format("region{}", ++k), "label in regions.csv");
    const auto lo = r.numbers("lo", "m", -1e3, 1e3, "lower corner [x, y, z]", true);
    const auto hi = r.numbers("hi", "m", -1e3, 1e3, "upper corner [x, y, z]", true);
    if (lo.size() != 3 || hi.size() != 3)
      throw ScenarioError(fmt::format("{}: lo and hi need three lengths [x, y, z]", r.where("lo")));
    reg.lo = {lo[0], lo[1], lo[2]};
    reg.hi = {hi[0], hi[1], hi[2]};
    for (int a = 0; a < 3; ++a)
      if (!(reg.hi[a] > reg.lo[a]))
        throw ScenarioError(fmt::format("{}: hi must exceed lo in every coordinate", r.where("hi")));
    r.finish();
    out.regions.push_back(reg);
  }
  s.finish();
}

}  // namespace

SuffusionScenario read_suffusion_scenario(ScenarioReader& reader) {
  SuffusionScenario s;
  Section root = reader.root();
  s.specimen = read_specimen_sections(root);
  read_fluid(root.sub("fluid"), s.specimen, s.fluid);
  read_flow(root.sub("flow"), s.specimen, s.fluid, s.flow);
  read_coupled_run(root.sub("run"), s.run);
  root.finish();
  // The mean fines diameter (Kozeny-Carman's fines d_m and the Sauter fallback).
  // Number-weighted: a class of mass share f holds ~ f / d^3 particles.
  double sum_d = 0, count = 0;
  for (const auto& c : s.specimen.grading.classes)
    if (c.kind == Kind::Fine) {
      const double d = 0.5 * (c.d_min + c.d_max);
      sum_d += c.mass_fraction / (d * d);
      count += c.mass_fraction / (d * d * d);
    }
  s.fluid.options.fines_diameter = count > 0 ? sum_d / count : 0;
  return s;
}

}  // namespace dfmdem
