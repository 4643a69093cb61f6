#include "sim/dem_run.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "analysis/layers.hpp"
#include "sim/monitors.hpp"
#include "sim/snapshots.hpp"
#include "dem/engine.hpp"
#include "dfmdem/version.hpp"
#include "core/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "scenario/run_scenario.hpp"
#include "scenario/scenario_common.hpp"
#include "io/json_writer.hpp"
#include "io/vtk_writer.hpp"
#include "specimen/placement.hpp"

#ifndef DFMDEM_PYTHON_EXE
#define DFMDEM_PYTHON_EXE "/usr/bin/python3"
#endif

namespace dfmdem {

namespace {

const std::vector<std::string> kColumns = {"time_s",
                                           "step",
                                           "kinetic_energy_J",
                                           "contacts",
                                           "wall_contacts",
                                           "contacts_strong",
                                           "strong_cc",
                                           "strong_cf",
                                           "strong_ff",
                                           "weak_cc",
                                           "weak_cf",
                                           "weak_ff",
                                           "fines_in_strong_share",
                                           "coordination",
                                           "anisotropy",
                                           "strain_energy_n_J",
                                           "strain_energy_t_J",
                                           "unbalanced_force_ratio",
                                           "height_m",
                                           "mean_z_m",
                                           "base_force_N",
                                           "list_builds",
                                           "wall_s"};

double top_of(const ParticleStore& p) {
  double h = 0;
  for (std::size_t i = 0; i < p.size(); ++i) h = std::max(h, p.x[i].z + p.r[i]);
  return h;
}

}  // namespace

bool make_plots(const std::string& plot_script, const std::string& run_dir) {
  if (plot_script.empty() || !std::filesystem::exists(plot_script)) {
    fmt::print(stderr, "warning: plot script {} not found; no plots written\n", plot_script);
    return false;
  }
  const std::string cmd = fmt::format("{} '{}' '{}'", DFMDEM_PYTHON_EXE, plot_script, run_dir);
  std::fflush(stdout);  // our lines first, then the script's
  if (std::system(cmd.c_str()) != 0) {
    fmt::print(stderr, "warning: `{}` failed; no plots written (needs python3-matplotlib)\n", cmd);
    return false;
  }
  return true;
}

DemRunSpec read_dem_run(ScenarioReader& reader) {
  Section root = reader.root();
  DemRunSpec spec;
  spec.sim = read_simulation(root.sub("simulation"));
  spec.box = read_container(root.sub("container"));
  spec.materials = read_materials(root);
  spec.cloud = read_cloud(root, spec.materials);
  spec.dem = read_dem_settings(root.sub("dem"), spec.sim.threads);
  spec.run = read_run(root.sub("run"));
  root.finish();
  return spec;
}

RunOutcome run_dem_scenario(ScenarioReader& reader, const std::string& out_dir,
                            const std::string& plot_script) {
  // --- read everything first: bad input fails before any output is written
  const DemRunSpec spec = read_dem_run(reader);
  const SimulationSpec& sim = spec.sim;
  const ContainerSpec& box = spec.box;
  const auto& mats = spec.materials;
  const auto& cloud = spec.cloud;
  DemSettings dem = spec.dem;
  const RunSpec& run = spec.run;
  if (cloud.empty())
    throw ScenarioError(reader.file() + ": a \"dem\" run needs at least one [[cloud]] class");

  // --- materials: one engine material per cloud class (modulus mode resolves
  // the springs at the class's mean diameter), plus the walls'.
  DemEngine e;
  std::vector<PlacementClass> classes;
  double d_max = 0;
  for (const auto& c : cloud) {
    e.materials.push_back(mats[c.material].resolve(0.5 * (c.d_min + c.d_max)));
    classes.push_back(
        {c.count, c.d_min, c.d_max, c.kind, static_cast<std::uint16_t>(e.materials.size() - 1)});
    d_max = std::max(d_max, c.d_max);
  }
  const std::uint16_t wall_spec =
      box.wall_material.empty() ? 0
                                : material_index(mats, box.wall_material,
                                                 reader.file() + ": key 'container.wall_material'");
  e.materials.push_back(mats[wall_spec].resolve(d_max));
  const auto wall_mat = static_cast<std::uint16_t>(e.materials.size() - 1);

  const auto spheres = place_random(box, classes, sim.seed);
  for (const auto& s : spheres)
    e.particles.add(s.x, s.r, e.materials[s.material].density, s.material, s.kind);
  e.walls = box.walls(wall_mat);
  dem.model_volume = box.volume();
  e.settings = dem;
  set_process_threads(dem.threads);
  e.prepare();  // checks the time step

  // --- outputs
  make_directories(out_dir);
  make_directories(out_dir + "/vtk");
  make_directories(out_dir + "/plots");
  CsvWriter ts(out_dir + "/timeseries.csv", kColumns);
  CsvWriter layers(out_dir + "/layers.csv",
                   {"time_s", "layer", "z_min_m", "z_max_m", "fines_mass_kg", "fines_share"});
  PvdSeries pvd(out_dir + "/vtk/particles.pvd"), pvd_walls(out_dir + "/vtk/walls.pvd"),
      pvd_contacts(out_dir + "/vtk/contacts.pvd");
  int snapshot = 0;
  auto write_snapshot = [&] {
    const std::string f = fmt::format("particles_{:05d}.vtu", snapshot),
                      w = fmt::format("walls_{:05d}.vtu", snapshot),
                      c = fmt::format("contacts_{:05d}.vtu", snapshot);
    write_particles_vtu(out_dir + "/vtk/" + f, e.particles);
    write_walls_vtu(out_dir + "/vtk/" + w, e.walls, box.lo(), box.hi());
    write_contacts_vtu(out_dir + "/vtk/" + c, e);
    pvd.add(e.time(), f);
    pvd_walls.add(e.time(), w);
    pvd_contacts.add(e.time(), c);
    ++snapshot;
  };
  Progress progress(sim.name, run.duration);
  auto monitor = [&] {
    const ContactStats st = engine_contact_stats(e);
    double mean_z = 0;
    for (const auto& x : e.particles.x) mean_z += x.z / e.particles.size();
    const Wall* base = nullptr;
    for (const auto& w : e.walls)
      if (w.name == "zmin") base = &w;
    ts.row({e.time(),
            static_cast<double>(e.steps()),
            e.kinetic_energy(),
            static_cast<double>(st.contacts),
            static_cast<double>(st.wall_contacts),
            static_cast<double>(st.strong),
            static_cast<double>(st.strong_cc),
            static_cast<double>(st.strong_cf),
            static_cast<double>(st.strong_ff),
            static_cast<double>(st.weak_cc),
            static_cast<double>(st.weak_cf),
            static_cast<double>(st.weak_ff),
            st.fines_in_strong_share,
            st.coordination,
            st.anisotropy,
            st.strain_energy_n,
            st.strain_energy_t,
            e.unbalanced_force_ratio(),
            top_of(e.particles),
            mean_z,
            base ? -base->force.z : 0.0,
            static_cast<double>(e.list_builds()),
            progress.elapsed()});
    for (const auto& l : fines_by_layer(e.particles.x, e.particles.m, e.particles.kind, box.lo().z,
                                        box.hi().z, run.layers, true))
      layers.row({e.time(), static_cast<double>(l.layer), l.z_min, l.z_max, l.fines_mass, l.share});
    return st;
  };

  fmt::print(
      "{}: {} particles ({} coarse, {} fine), dt = {:.3g} s (limit {:.3g} s, {}), {} threads -> "
      "{}\n",
      sim.name, e.particles.size(),
      spheres.size() - std::count_if(spheres.begin(), spheres.end(),
                                     [](const auto& s) { return s.kind == Kind::Fine; }),
      std::count_if(spheres.begin(), spheres.end(),
                    [](const auto& s) { return s.kind == Kind::Fine; }),
      e.settings.dt, e.time_step_limit().dt_crit, e.time_step_limit().pair, dem.threads, out_dir);
  const double dt = e.settings.dt;
  const auto steps_total = static_cast<std::uint64_t>(std::llround(run.duration / dt));
  const auto every_monitor = std::max<std::uint64_t>(1, std::llround(run.monitor_interval / dt));
  const auto every_vtk =
      run.vtk_interval > 0 ? std::max<std::uint64_t>(1, std::llround(run.vtk_interval / dt)) : 0;
  e.step();  // forces of the initial state, so the first row has contacts
  monitor();
  write_snapshot();
  while (e.steps() < steps_total) {
    e.step();
    if (e.steps() % every_monitor == 0) {
      monitor();
      progress.update(e.time(), e.steps(), fmt::format("KE {:.3g} J", e.kinetic_energy()));
    }
    if (every_vtk && e.steps() % every_vtk == 0) write_snapshot();
  }
  const ContactStats final_stats = monitor();
  if (!every_vtk || e.steps() % every_vtk != 0) write_snapshot();
  progress.update(e.time(), e.steps(), "done", true);

  RunOutcome out{e.time(), progress.elapsed(), e.steps()};
  std::size_t n_fine = 0;
  double m_fine = 0, m_all = 0;
  for (std::size_t i = 0; i < e.particles.size(); ++i) {
    n_fine += e.particles.kind[i] == Kind::Fine;
    m_all += e.particles.m[i];
    if (e.particles.kind[i] == Kind::Fine) m_fine += e.particles.m[i];
  }
  double solid = 0;
  for (double r : e.particles.r) solid += 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
  const double h = top_of(e.particles);
  const double settled_volume =
      box.shape == ContainerSpec::Shape::Box
          ? box.size.x * box.size.y * h
          : 3.14159265358979323846 * 0.25 * box.diameter * box.diameter * h;
  using I = std::int64_t;
  const JsonObject summary = {
      {"dfmdem_version", std::string(kVersion)},
      {"kind", std::string("dem")},
      {"name", sim.name},
      {"porosity", 1.0 - solid / settled_volume},
      {"porosity_note", std::string("DEM run: 1 - solid volume / container cross-section x bed height")},
      {"fines_content", m_all > 0 ? m_fine / m_all : 0.0},
      {"count_coarse", static_cast<I>(e.particles.size() - n_fine)},
      {"count_fine", static_cast<I>(n_fine)},
      {"steps", static_cast<I>(e.steps())},
      {"sim_time", e.time()},
      {"wall_time", out.wall_time},
      {"threads", static_cast<I>(dem.threads)},
      {"seed", static_cast<I>(sim.seed)},
      {"dt", dt},
      {"dt_crit", e.time_step_limit().dt_crit},
      {"bed_height_m", h},
      {"coordination", final_stats.coordination},
      {"unbalanced_force_ratio", e.unbalanced_force_ratio()},
      {"kinetic_energy_J", e.kinetic_energy()},
      {"list_builds", static_cast<I>(e.list_builds())}};
  write_json_atomically(out_dir + "/summary.json", summary);
  write_paraview_state(out_dir);
  if (run.plots) make_plots(plot_script, out_dir);
  fmt::print("{}: done, {} steps in {:.1f} s; results in {}\n", sim.name, e.steps(), out.wall_time,
             out_dir);
  return out;
}

}  // namespace dfmdem
