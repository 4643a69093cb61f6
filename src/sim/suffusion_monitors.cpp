#include "sim/suffusion_monitors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sim/monitors.hpp"

namespace dfmdem {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void SpecimenOrigin::record(const ParticleStore& P) {
  x0_by_id.assign(P.next_id(), Vec3{});
  for (std::size_t i = 0; i < P.size(); ++i) {
    x0_by_id[P.id[i]] = P.x[i];
    mass_total += P.m[i];
    if (P.kind[i] == Kind::Fine) {
      mass_fines += P.m[i];
      ++count_fine;
    } else {
      ++count_coarse;
      height = std::max(height, P.x[i].z + P.r[i]);
    }
  }
}

namespace {

// Remaining fines, their displacement, height of the coarse skeleton.
void measure_particles(SuffusionSample& s) {
  const ParticleStore& P = s.e.particles;
  const auto& x0 = s.origin.x0_by_id;
  double m_fines = 0, disp = 0, height = 0;
  std::size_t n_fines = 0;
  for (std::size_t k = 0; k < P.size(); ++k) {
    if (P.kind[k] == Kind::Fine) {
      m_fines += P.m[k];
      disp += norm(P.x[k] - x0[P.id[k]]);
      ++n_fines;
    } else {
      height = std::max(height, P.x[k].z + P.r[k]);
    }
  }
  s.m_fines = m_fines;
  s.disp = disp;
  s.height = height;
  s.n_fines = n_fines;
}

// Mean cell porosity (thesis eq. IV.3), pore and cell volume, pore-volume
// weighted speed; the pore (particle) Reynolds number of the flow,
// rho_f |q| d_m / mu per cell (q the Darcy velocity, d_m the cell's grain
// diameter): volume-weighted mean and maximum.
void measure_cells(SuffusionSample& s) {
  const fluid::DfmFluid& f = s.model.fluid();
  const auto& phi = f.medium().porosity;
  const auto& vp = f.medium().pore_volume;
  const auto& vol = f.cells().volume;
  const auto& vel = s.model.cell_velocities().interstitial;
  double phi_mean = 0, vp_sum = 0, v_sum = 0, speed = 0;
  for (std::size_t c = 0; c < phi.size(); ++c) {
    phi_mean += phi[c];
    vp_sum += vp[c];
    v_sum += vol[c];
    if (c < vel.size()) speed += vp[c] * norm(vel[c]);
  }
  const std::size_t nc = phi.size();
  if (nc > 0) phi_mean /= nc;
  s.cells = nc;
  s.phi_mean = phi_mean;
  s.vp_sum = vp_sum;
  s.v_sum = v_sum;
  s.speed = speed;
  const auto& qd = s.model.cell_velocities().darcy;
  const auto& dm = f.medium().grain_diameter;
  const fluid::FluidOptions& fo = s.spec.fluid.options;
  double re_p_sum = 0, re_p_max = 0;
  for (std::size_t c = 0; c < nc && c < qd.size(); ++c) {
    const double re = fo.density * norm(qd[c]) * dm[c] / fo.viscosity;
    re_p_sum += std::max(vol[c], 0.0) * re;
    re_p_max = std::max(re_p_max, re);
  }
  s.re_p_max = re_p_max;
  s.re_p_mean = v_sum > 0 ? re_p_sum / v_sum : 0.0;
}

}  // namespace

void measure(SuffusionSample& s, MonitorMemory& memory) {
  const ContainerSpec& box = s.spec.specimen.container;
  s.contacts = engine_contact_stats(s.e);
  const double t = s.e.time();
  const fluid::BoundaryPressure& bc = s.model.boundary();
  s.dp = std::abs(bc.at(fluid::Surface::Top) - bc.at(fluid::Surface::Bottom));
  s.area = box.shape == ContainerSpec::Shape::Box ? box.size.x * box.size.y
                                                  : 0.25 * std::numbers::pi * box.diameter * box.diameter;
  // Under servo walls the fluid's section is the one they enclose.
  if (s.spec.specimen.confinement.enabled && s.walls.platen_area > 0) s.area = s.walls.platen_area;
  s.q = s.model.stats().last_solve.outflow;
  s.darcy = s.q / s.area;
  measure_particles(s);
  measure_cells(s);
  if (std::isnan(memory.wall_volume_initial)) memory.wall_volume_initial = s.walls.volume;
  s.wall_volume0 = memory.wall_volume_initial;
  if (s.spec.fluid.options.flow_law == fluid::FlowLaw::Darcy && s.re_p_max > 10 && !memory.warned_darcy) {
    memory.warned_darcy = true;
    fmt::print(stderr, "warning: t = {:.6g} s: flow_law = \"darcy\" at a pore Reynolds number of {:.3g} (mean {:.3g}): "
               "Darcy's law holds below ~10 and overestimates the flow beyond (Ergun); flow_law = \"forchheimer\" "
               "adds the inertial term\n", t, s.re_p_max, s.re_p_mean);
  }
  // Fluid forces on the grains along the flow (buoyancy excluded) against
  // the seepage force dp A that the water loses between inlet and outlet.
  s.dir = bc.at(fluid::Surface::Top) >= bc.at(fluid::Surface::Bottom) ? -1.0 : 1.0;
  if (!std::isfinite(memory.porosity_initial) && s.cells > 0) memory.porosity_initial = s.phi_mean;
  const double strain_e = s.contacts.strain_energy_n + s.contacts.strain_energy_t;
  s.strain_rate = std::isfinite(memory.strain_energy) && t > memory.strain_time
                      ? (strain_e - memory.strain_energy) / (t - memory.strain_time)
                      : 0.0;
  memory.strain_energy = strain_e;
  memory.strain_time = t;
  const double eroded = s.erosion.fines_mass();
  s.m_e_fines = eroded + s.m_fines > 0 ? eroded / (eroded + s.m_fines) : 0.0;
}

const MonitorTable<SuffusionSample>& suffusion_monitors() {
  using S = SuffusionSample;
  static const MonitorTable<S> kTable = concat<S>({
      {{"time_s", [](const S& s) { return s.e.time(); }},
       {"step", [](const S& s) { return static_cast<double>(s.model.dem_steps()); }},
       {"gradient", [](const S& s) { return s.gradient; }},
       {"dp_Pa", [](const S& s) { return s.dp; }},
       {"outlet_flux_m3_s", [](const S& s) { return s.q; }},
       {"inlet_flux_m3_s", [](const S& s) { return s.model.stats().last_solve.inflow; }},
       {"darcy_velocity_m_s", [](const S& s) { return s.darcy; }},
       {"hydraulic_conductivity_m_s", [](const S& s) { return s.gradient != 0 ? s.darcy / std::abs(s.gradient) : kNaN; }},
       {"permeability_m2",
        [](const S& s) {
          return s.dp > 0 ? s.spec.fluid.options.viscosity * s.q * s.length / (s.area * s.dp) : kNaN;
        }},
       {"eroded_mass_kg", [](const S& s) { return s.erosion.fines_mass(); }},
       {"m_e_fines", [](const S& s) { return s.m_e_fines; }},
       {"m_e_total", [](const S& s) { return s.erosion.fines_mass() / s.origin.mass_total; }},
       {"fines_left", [](const S& s) { return static_cast<double>(s.n_fines); }},
       {"eroded_count", [](const S& s) { return static_cast<double>(s.erosion.fines()); }},
       {"coarse_escaped", [](const S& s) { return static_cast<double>(s.erosion.escaped()); }},
       {"porosity_mean_cell", [](const S& s) { return s.cells ? s.phi_mean : kNaN; }},
       {"porosity_volume", [](const S& s) { return s.v_sum > 0 ? s.vp_sum / s.v_sum : kNaN; }},
       {"mean_fine_displacement_m", [](const S& s) { return s.n_fines ? s.disp / s.n_fines : 0.0; }}},
      contact_monitors<S>(),
      {{"coordination_coarse", [](const S& s) { return s.contacts.coordination_coarse; }},
       {"anisotropy", [](const S& s) { return s.contacts.anisotropy; }},
       {"anisotropy_strong", [](const S& s) { return s.contacts.anisotropy_strong; }},
       {"strain_energy_n_J", [](const S& s) { return s.contacts.strain_energy_n; }},
       {"strain_energy_t_J", [](const S& s) { return s.contacts.strain_energy_t; }},
       {"strain_energy_rate_W", [](const S& s) { return s.strain_rate; }},
       {"kinetic_energy_J", [](const S& s) { return s.e.kinetic_energy(); }},
       {"unbalanced_force_ratio", [](const S& s) { return s.e.unbalanced_force_ratio(); }},
       {"volumetric_strain",
        [](const S& s) { return s.origin.height > 0 ? (s.origin.height - s.height) / s.origin.height : 0.0; }},
       {"height_m", [](const S& s) { return s.height; }},
       {"wall_stress_axial_Pa", [](const S& s) { return s.walls.axial; }},
       {"wall_stress_lateral_Pa", [](const S& s) { return s.walls.lateral; }},
       {"wall_stress_axial_mean_Pa", [](const S& s) { return s.wall_axial_mean; }},
       {"wall_stress_lateral_mean_Pa", [](const S& s) { return s.wall_lateral_mean; }},
       {"wall_volumetric_strain",
        [](const S& s) { return s.wall_volume0 > 0 ? (s.wall_volume0 - s.walls.volume) / s.wall_volume0 : 0.0; }},
       {"fluid_velocity_mean_m_s", [](const S& s) { return s.vp_sum > 0 ? s.speed / s.vp_sum : 0.0; }},
       {"re_max", [](const S& s) { return s.model.stats().re_max; }},
       {"re_mean", [](const S& s) { return s.model.stats().re_mean; }},
       {"re_pore_mean", [](const S& s) { return s.re_p_mean; }},
       {"re_pore_max", [](const S& s) { return s.re_p_max; }},
       {"fluid_force_coarse_N", [](const S& s) { return s.dir * s.model.stats().force_coarse.z; }},
       {"fluid_force_fines_N", [](const S& s) { return s.dir * s.model.stats().force_fines.z; }},
       {"seepage_force_N", [](const S& s) { return s.dp * s.area; }},
       {"flow_iterations", [](const S& s) { return static_cast<double>(s.model.stats().last_solve.flow_iterations); }},
       {"mesh_cells", [](const S& s) { return static_cast<double>(s.cells); }},
       {"mesh_rebuilds", [](const S& s) { return static_cast<double>(s.model.stats().rebuilds); }},
       {"mesh_clipped_cells", [](const S& s) { return static_cast<double>(s.model.fluid().cells().clipped_count); }},
       {"mesh_floored_cells", [](const S& s) { return static_cast<double>(s.model.fluid().medium().floored); }},
       {"transfer_mass_change_kg", [](const S& s) { return s.model.fluid().last_transfer().mass_change(); }},
       {"mass_balance_error", [](const S& s) { return s.model.stats().last_solve.balance_error; }},
       {"wall_s", [](const S& s) { return s.wall_s; }}},
  });
  return kTable;
}

const std::vector<std::string>& region_columns() {
  static const std::vector<std::string> kColumns = {
      "time_s", "region", "fines", "fines_density_1_m3", "porosity", "fluid_speed_m_s", "fluid_velocity_z_m_s"};
  return kColumns;
}

void region_rows(CsvWriter& out, const SuffusionSample& s) {
  const ParticleStore& P = s.e.particles;
  const fluid::DfmFluid& f = s.model.fluid();
  const auto& cen = f.cells().centroid;
  const auto& vp = f.medium().pore_volume;
  const auto& vol = f.cells().volume;
  const auto& vel = s.model.cell_velocities().interstitial;
  int k = 0;
  for (const auto& r : s.spec.run.regions) {
    ++k;
    auto inside = [&](const Vec3& x) {
      return x.x >= r.lo.x && x.x <= r.hi.x && x.y >= r.lo.y && x.y <= r.hi.y && x.z >= r.lo.z && x.z <= r.hi.z;
    };
    std::size_t fines = 0;
    for (std::size_t p = 0; p < P.size(); ++p) fines += P.kind[p] == Kind::Fine && inside(P.x[p]);
    double rvp = 0, rv = 0, rs = 0;
    Vec3 ru;
    for (std::size_t c = 0; c < s.cells; ++c)
      if (inside(cen[c])) {
        rvp += vp[c];
        rv += vol[c];
        if (c < vel.size()) {
          rs += vp[c] * norm(vel[c]);
          ru += vp[c] * vel[c];
        }
      }
    const double box_v = (r.hi.x - r.lo.x) * (r.hi.y - r.lo.y) * (r.hi.z - r.lo.z);
    out.row({s.e.time(), static_cast<double>(k), static_cast<double>(fines), fines / box_v,
             rv > 0 ? rvp / rv : kNaN, rvp > 0 ? rs / rvp : kNaN, rvp > 0 ? ru.z / rvp : kNaN});
  }
}

}  // namespace dfmdem
