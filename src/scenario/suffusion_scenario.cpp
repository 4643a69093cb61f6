#include "scenario/suffusion_scenario.hpp"

#include <cmath>

#include <fmt/format.h>

namespace dfmdem {

namespace {

template <class E>
E as(std::size_t index) {
  return static_cast<E>(index);
}
template <class E>
std::size_t index(E e) {
  return static_cast<std::size_t>(e);
}

void read_fluid(Section f, const SpecimenScenario& sc, FluidRunSpec& out) {
  out.model = f.choice(keys::fluid_model);
  fluid::FluidOptions& o = out.options;
  o = fluid::fluid_preset(out.model);  // the defaults of the keys below (keys.cpp prints them)
  // Choices listed in the order of their enums (keys.cpp).
  o.scheme = as<fluid::Scheme>(f.choice_index(keys::fluid_scheme, index(o.scheme)));
  o.viscosity = f.number(keys::fluid_viscosity, o.viscosity);
  o.density = f.number(keys::fluid_density, o.density);
  o.compressibility = f.number(keys::fluid_compressibility, o.compressibility);
  o.grain_diameter = as<fluid::GrainDiameter>(f.choice_index(keys::fluid_grain_diameter, index(o.grain_diameter)));
  o.face_area = as<fluid::FaceArea>(f.choice_index(keys::fluid_face_area, index(o.face_area)));
  o.force = as<fluid::ForceModel>(f.choice_index(keys::fluid_pressure_force, index(o.force)));
  o.kc_porosity = as<fluid::KcPorosity>(f.choice_index(keys::fluid_kc_porosity, index(o.kc_porosity)));
  o.porosity_min = f.number(keys::fluid_porosity_min, o.porosity_min);
  o.porosity_max_kc = f.number(keys::fluid_porosity_max_kc, o.porosity_max_kc);
  o.wall_surface = f.boolean(keys::fluid_wall_surface, o.wall_surface);
  o.virtual_radius_factor = f.number(keys::fluid_virtual_radius, o.virtual_radius_factor);
  o.transfer = as<fluid::TransferRule>(f.choice_index(keys::fluid_transfer, index(o.transfer)));
  o.fines_booking = as<fluid::FinesBookingRule>(f.choice_index(keys::fluid_fines_booking, index(o.fines_booking)));
  o.flow_law = as<fluid::FlowLaw>(f.choice_index(keys::fluid_flow_law, index(o.flow_law)));
  o.forchheimer_tolerance = f.number(keys::fluid_forchheimer_tolerance, o.forchheimer_tolerance);
  o.forchheimer_max_iterations =
      static_cast<int>(f.integer(keys::fluid_forchheimer_max_iterations, o.forchheimer_max_iterations));
  out.drag = f.choice(keys::fluid_drag, out.model == "thesis" ? "thesis" : "resistance");
  out.fines_pressure_force = f.boolean(keys::fluid_fines_pressure_force, out.drag == "resistance");
  out.buoyancy = f.boolean(keys::fluid_buoyancy);
  const double dt = sc.dem.dt;
  if (f.has(keys::fluid_dt) && f.has(keys::fluid_steps_per_update))
    throw ScenarioError(
        fmt::format("{}: give either the fluid step dt or steps_per_update, not both", f.where(keys::fluid_dt)));
  if (f.has(keys::fluid_dt)) {
    const double dtf = f.number(keys::fluid_dt);
    if (!(dt > 0))
      throw ScenarioError(
          fmt::format("{}: needs a fixed [dem] dt (not \"auto\") to be a multiple of", f.where(keys::fluid_dt)));
    const double n = dtf / dt;
    if (std::abs(n - std::round(n)) > 1e-6 * n || std::round(n) < 1)
      throw ScenarioError(fmt::format("{}: dt_f = {:.6g} s is not a whole multiple of the DEM step {:.6g} s",
                                      f.where(keys::fluid_dt), dtf, dt));
    out.steps_per_update = static_cast<int>(std::round(n));
  } else {
    out.steps_per_update = static_cast<int>(f.integer(keys::fluid_steps_per_update));
  }
  out.remesh_every = static_cast<int>(f.integer(keys::fluid_remesh_every));
  f.finish();
}

void read_flow(Section s, const SpecimenScenario& sc, const FluidRunSpec& fluid, FlowSpec& out) {
  out.length = sc.container.shape == ContainerSpec::Shape::Box ? sc.container.size.z : sc.container.height;
  const double rho_g_l = fluid.options.density * fluid.options.gravity * out.length;
  fluid::GradientSchedule& g = out.schedule;
  const std::string kind = s.choice(keys::flow_schedule);
  g.kind = kind == "steps"  ? fluid::GradientSchedule::Kind::Steps
           : kind == "ramp" ? fluid::GradientSchedule::Kind::Ramp
           : kind == "cyclic" ? fluid::GradientSchedule::Kind::Cyclic
                              : fluid::GradientSchedule::Kind::Constant;
  if (s.has(keys::flow_gradient) && s.has(keys::flow_dp))
    throw ScenarioError(
        fmt::format("{}: give either the hydraulic gradient or dp, not both", s.where(keys::flow_gradient)));
  if (s.has(keys::flow_dp)) {
    out.dp_given = true;
    g.gradient = s.number(keys::flow_dp) / rho_g_l;
  } else {
    g.gradient = s.number(keys::flow_gradient);
  }
  if (g.kind == fluid::GradientSchedule::Kind::Steps) {
    g.step_times = s.numbers(keys::flow_step_times);
    g.step_values = s.numbers(keys::flow_step_values);
    if (g.step_times.size() != g.step_values.size())
      throw ScenarioError(fmt::format("{}: {} values for {} step_times (need one value per time)",
                                      s.where(keys::flow_step_values), g.step_values.size(), g.step_times.size()));
    for (std::size_t k = 1; k < g.step_times.size(); ++k)
      if (g.step_times[k] <= g.step_times[k - 1])
        throw ScenarioError(fmt::format("{}: must increase", s.where(keys::flow_step_times)));
  }
  if (g.kind == fluid::GradientSchedule::Kind::Ramp) {
    g.ramp_to = s.number(keys::flow_ramp_to);
    g.ramp_duration = s.number(keys::flow_ramp_duration);
  }
  if (g.kind == fluid::GradientSchedule::Kind::Cyclic) g.period = s.number(keys::flow_period);
  out.direction = s.choice(keys::flow_direction) == "upward" ? fluid::FlowDirection::Upward
                                                             : fluid::FlowDirection::Downward;
  out.start = s.number(keys::flow_start);
  s.finish();
}

void read_coupled_run(Section s, const ContainerSpec& box, CoupledRunSpec& out) {
  out.run = read_run_keys(s);
  out.layers_top_down = s.choice(keys::run_layer_numbering) == "top-down";
  int k = 0;
  for (Section r : s.subs(keys::run_region)) {
    RegionSpec reg;
    reg.name = r.text(keys::region_name, fmt::format("region{}", ++k));
    const auto lo = r.numbers(keys::region_lo);
    const auto hi = r.numbers(keys::region_hi);
    if (lo.size() != 3 || hi.size() != 3)
      throw ScenarioError(fmt::format("{}: lo and hi need three lengths [x, y, z]", r.where(keys::region_lo)));
    reg.lo = {lo[0], lo[1], lo[2]};
    reg.hi = {hi[0], hi[1], hi[2]};
    for (int a = 0; a < 3; ++a)
      if (!(reg.hi[a] > reg.lo[a]))
        throw ScenarioError(fmt::format("{}: hi must exceed lo in every coordinate", r.where(keys::region_hi)));
    // A region without grains would write NaN columns (issue 18).
    const Vec3 c_lo = box.lo(), c_hi = box.hi();
    for (int a = 0; a < 3; ++a)
      if (!(reg.hi[a] > c_lo[a] && reg.lo[a] < c_hi[a]))
        throw ScenarioError(fmt::format(
            "{}: region '{}' [{:g}, {:g}, {:g}] - [{:g}, {:g}, {:g}] m lies outside the container [{:g}, {:g}, {:g}] - "
            "[{:g}, {:g}, {:g}] m",
            r.where(keys::region_lo), reg.name, reg.lo.x, reg.lo.y, reg.lo.z, reg.hi.x, reg.hi.y, reg.hi.z, c_lo.x,
            c_lo.y, c_lo.z, c_hi.x, c_hi.y, c_hi.z));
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
  read_coupled_run(root.sub("run"), s.specimen.container, s.run);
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
