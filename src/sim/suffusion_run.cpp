#include "sim/suffusion_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "analysis/layers.hpp"
#include "coupling/coupled.hpp"
#include "dfmdem/version.hpp"
#include "io/archive.hpp"
#include "io/checkpoint.hpp"
#include "io/json_writer.hpp"
#include "scenario/suffusion_scenario.hpp"
#include "sim/checkpoint_coupled.hpp"
#include "sim/checkpoint_dem.hpp"
#include "sim/checkpoint_fluid.hpp"
#include "sim/erosion.hpp"
#include "sim/monitors.hpp"
#include "sim/run_outputs.hpp"
#include "sim/snapshots.hpp"
#include "scenario/study_file.hpp"
#include "sim/run_specimen.hpp"
#include "sim/specimen_generate.hpp"
#include "sim/specimen_output.hpp"
#include "sim/suffusion_monitors.hpp"

namespace dfmdem {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

fluid::Container fluid_container(const ContainerSpec& c) {
  if (c.shape == ContainerSpec::Shape::Box) return fluid::Container::box(c.lo(), c.hi());
  return fluid::Container::cylinder(0, 0, 0.5 * c.diameter, 0, c.height);
}

SuffusionScenario read_spec(const std::string& text, const std::string& source) {
  ScenarioReader reader = ScenarioReader::from_string(text, source);
  return read_suffusion_scenario(reader);
}

// Wall seconds spent in the parts of a run (summary.json's profile_*).
struct Profile {
  double monitor = 0, output = 0, step = 0;
};

class SuffusionRun final : public Run {
 public:
  // restart: a checkpoint whose "run.scenario" section has been read (open_restart; null: a fresh run).
  SuffusionRun(const std::string& text, const std::string& source, const std::string& out_dir,
               const RunOptions& opt, std::unique_ptr<BinaryReader> restart = nullptr)
      : text_(text),
        source_(source),
        out_dir_(out_dir),
        opt_(opt),
        spec_(read_spec(text, source)),  // all input checked before anything is written
        restart_(std::move(restart)),
        erosion_(spec_.specimen.container) {
    check_run_budget(spec_.run.run, estimated_particles(spec_.specimen), source_);
  }

  void begin() override;
  bool advance() override;
  bool at_checkpoint_point() const override { return model_->fluid_due(); }
  void checkpoint_now() override { write_checkpoint(); }
  RunOutcome finish() override;

  double time() const override { return e_->time(); }
  std::uint64_t steps() const override { return model_->dem_steps(); }
  const DemEngine& engine() const override { return *e_; }
  const CoupledModel* model() const override { return model_.get(); }
  const std::vector<ErodedRecord>& eroded() const override { return erosion_.log(); }
  double gradient() const override { return gradient_at(time()); }
  void set_gradient(double i) override { gradient_override_ = i; }
  const std::vector<std::string>& monitor_names() const override {
    static const std::vector<std::string> kNames = columns(suffusion_monitors());
    return kNames;
  }

  // The run's own checkpointed state: sections "run.state" and "run.erosion".
  template <class Ar, class S>
    requires state_of<S, SuffusionRun>
  friend void fields(Ar& ar, S& run) {
    ar.begin("run.state");
    fields(ar, run.origin_);
    fields(ar, run.memory_);
    ar.pod(run.prof_);
    double wall = run.wall_now();  // the run's wall seconds so far
    ar.pod(wall);
    if constexpr (Ar::loading) run.wall_offset_ = wall;
    ar.pod(run.run_steps_);
    ar.pod(run.walls_->follow_state());  // the servo's running means (dem/servo.hpp)
    ar.end();
    ar.begin("run.erosion");
    fields(ar, run.erosion_);
    ar.end();
  }

 private:
  void start_fresh();
  void resume(BinaryReader& r);
  void build_specimen();
  void make_model();
  fluid::Container walls_container(fluid::Container c) const;
  void open_outputs();
  void monitor();
  void snapshot();
  void write_checkpoint();
  JsonObject summary(const RunOutcome& out, std::size_t fines_left) const;
  double wall_now() const { return wall_offset_ + seconds_since(t0_); }
  const SpecimenScenario& sc() const { return spec_.specimen; }
  double gradient_at(double t) const {
    if (gradient_override_) return *gradient_override_;
    return t < spec_.flow.start ? 0.0 : spec_.flow.schedule.at(t - spec_.flow.start);
  }
  // The length the gradient is over [m]: the container's height, or where
  // servo walls confine the specimen ([confinement]) the platen's height
  // above the base now. A consolidated specimen is shorter than its
  // container (S4 at 100 kPa: 2.5-7 %), and the water above the platen
  // loses almost no head, so dp = i rho g H gave the specimen i H / h. A
  // scenario that gives dp keeps it.
  double flow_length() const {
    if (sc().confinement.enabled && walls_ && !spec_.flow.dp_given) {
      const double h = walls_->measure(*e_).height;
      if (h > 0) return h;
    }
    return spec_.flow.length;
  }
  fluid::BoundaryPressure boundary_at(double t) const {
    return fluid::gradient_pressures(gradient_at(t), flow_length(), spec_.flow.direction,
                                     spec_.fluid.options.density, spec_.fluid.options.gravity);
  }

  std::string text_, source_, out_dir_;
  RunOptions opt_;
  SuffusionScenario spec_;
  std::unique_ptr<BinaryReader> restart_;
  std::unique_ptr<DemEngine> e_;
  std::unique_ptr<CoupledModel> model_;
  std::unique_ptr<RunOutputs> out_;
  CsvWriter *ts_ = nullptr, *layers_ = nullptr, *regions_ = nullptr;  // owned by out_
  Erosion erosion_;
  SpecimenOrigin origin_;
  MonitorMemory memory_;
  std::unique_ptr<WallServo> walls_;  // wall stresses; with [confinement] also their control
  ContactStats last_contacts_;  // of the last monitor row
  Profile prof_;
  CheckpointSchedule ckpt_;
  Clock::time_point t0_ = Clock::now();
  double wall_offset_ = 0;  // wall seconds of the run before a restart
  std::uint64_t run_steps_ = 0, every_monitor_ = 1, every_vtk_ = 0;
  std::unique_ptr<Progress> progress_;
  std::optional<double> gradient_override_;
};

void SuffusionRun::build_specimen() {
  RunSpecimen r = build_run_specimen(sc(), text_, source_, out_dir_, opt_.specimen_cache);
  e_ = std::move(r.engine);
  origin_.specimen_porosity = r.porosity;
}

void SuffusionRun::make_model() {
  ServoSettings ss;  // targets 0: the walls measured, not moved
  if (const ConfinementSpec& c = sc().confinement; c.enabled) {
    ss.axial_stress = c.stress;
    ss.lateral_stress = c.isotropic ? c.stress : 0.0;
    ss.alpha = c.alpha;
    ss.max_speed = c.max_speed;
    ss.max_strain_rate = c.max_strain_rate;
    // The walls move with the grains they touch (dem/servo.hpp): the
    // proportional law alone lags a specimen that settles or slips while its
    // fines wash out by u / G. S4 at 25 kPa, 10 ms at i = 10: the platen's
    // worst 0.5 ms mean 7.4 % below p' with the running mean of its own
    // speed instead (ServoSettings::follow), 0.1 % with the feed-forward.
    ss.feed_forward = true;
  }
  walls_ = std::make_unique<WallServo>(*e_, ss);
  fluid::DfmSetup setup;
  setup.container = fluid_container(sc().container);
  if (sc().confinement.enabled) setup.container = walls_container(setup.container);
  setup.options = spec_.fluid.options;
  CouplingOptions co;
  co.fluid_every = spec_.fluid.steps_per_update;
  co.remesh_every = spec_.fluid.remesh_every;
  co.drag = spec_.fluid.drag == "thesis"       ? DragModel::Thesis
            : spec_.fluid.drag == "difelice"   ? DragModel::DiFelice
                                               : DragModel::Resistance;
  co.fines_pressure_force = spec_.fluid.fines_pressure_force;
  co.fluid = {spec_.fluid.options.density, spec_.fluid.options.viscosity};
  co.buoyancy = spec_.fluid.buoyancy;
  model_ = std::make_unique<CoupledModel>(*e_, setup, co);
  // Under servo walls the fluid's boundary is theirs, rebuild by rebuild:
  // with the container's, a gap of water between the specimen and a mantle
  // drawn in by the consolidation carried the flow past it (S4 C100-FC25-1,
  // mantle 0.19 mm in: a steady Darcy solve through the specimen gave 5.6x
  // its permeability).
  if (sc().confinement.enabled) {
    const fluid::Container base = setup.container;
    model_->follow_container([this, base] { return walls_container(base); });
  }
}

// The container `c` with its top at the platen and its sides at the servo's
// side walls (the mantle's radius, or the four box planes); the base stays.
fluid::Container SuffusionRun::walls_container(fluid::Container c) const {
  for (const Wall& w : e_->walls) {
    if (const auto* p = std::get_if<PlaneGeom>(&w.geom)) {
      if (w.name == "zmax") c.hi.z = p->point.z;
      if (c.shape == fluid::Container::Shape::Box) {
        if (w.name == "xmin") c.lo.x = p->point.x;
        if (w.name == "xmax") c.hi.x = p->point.x;
        if (w.name == "ymin") c.lo.y = p->point.y;
        if (w.name == "ymax") c.hi.y = p->point.y;
      }
    } else if (const auto* m = std::get_if<CylinderGeom>(&w.geom); m && w.name == "mantle" &&
                                                                   c.shape == fluid::Container::Shape::Cylinder) {
      c = fluid::Container::cylinder(c.axis_xy.x, c.axis_xy.y, m->radius, c.lo.z, c.hi.z);
    }
  }
  return c;
}

// The growing series (after out_->resume() on a restart: continued).
void SuffusionRun::open_outputs() {
  ts_ = &out_->series("timeseries.csv", monitor_names());
  layers_ = &out_->series("layers.csv", layer_columns());
  erosion_.log_to(&out_->series("eroded.csv", Erosion::columns()));
  if (!spec_.run.regions.empty()) regions_ = &out_->series("regions.csv", region_columns());
  write_paraview_state(out_dir_);
}

void SuffusionRun::monitor() {
  const auto t0 = Clock::now();
  SuffusionSample s(*e_, *model_, spec_, erosion_, origin_, gradient_at(time()));
  s.walls = walls_->measure(*e_);
  // The walls' stresses averaged over the steps since the last row (the
  // first row: this step's).
  const double n = static_cast<double>(memory_.wall_samples);
  s.wall_axial_mean = n > 0 ? memory_.wall_axial_sum / n : s.walls.axial;
  s.wall_lateral_mean = n > 0 ? memory_.wall_lateral_sum / n : s.walls.lateral;
  if (const ServoSettings& t = walls_->settings(); n > 0) {
    if (t.axial_stress > 0)
      memory_.wall_axial_worst = std::max(memory_.wall_axial_worst, std::abs(s.wall_axial_mean / t.axial_stress - 1));
    if (t.lateral_stress > 0)
      memory_.wall_lateral_worst =
          std::max(memory_.wall_lateral_worst, std::abs(s.wall_lateral_mean / t.lateral_stress - 1));
  }
  memory_.wall_axial_sum = memory_.wall_lateral_sum = 0;
  memory_.wall_samples = 0;
  s.length = flow_length();
  measure(s, memory_);
  s.wall_s = wall_now();
  last_contacts_ = s.contacts;
  const std::vector<double> values = row(suffusion_monitors(), s);
  ts_->row(values);
  keep_row(values);
  layer_rows(*layers_, time(), e_->particles, sc().container, spec_.run.run.layers, spec_.run.layers_top_down);
  if (regions_) region_rows(*regions_, s);
  prof_.monitor += seconds_since(t0);
}

void SuffusionRun::snapshot() {
  const auto t0 = Clock::now();
  const ParticleStore& P = e_->particles;
  VtkArray disp{"displacement_m", 3, {}}, fext{"fluid_force_N", 3, {}};
  disp.values.reserve(3 * P.size());
  fext.values.reserve(3 * P.size());
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec3 d = P.x[i] - origin_.x0_by_id[P.id[i]];
    disp.values.insert(disp.values.end(), {d.x, d.y, d.z});
    const Vec3& g = P.f_ext[i];
    fext.values.insert(fext.values.end(), {g.x, g.y, g.z});
  }
  const ContainerSpec& box = sc().container;
  out_->snapshot(time(), {[&](const std::string& p) { write_particles_vtu(p, P, {disp, fext}); },
                          [&](const std::string& p) { write_walls_vtu(p, e_->walls, box.lo(), box.hi()); },
                          [&](const std::string& p) { write_contacts_vtu(p, *e_); },
                          [&](const std::string& p) { write_fluid_vtu(p, model_->fluid(), model_->boundary()); }});
  prof_.output += seconds_since(t0);
}

// Sections: run.scenario, dem, fluid, coupled, run.state, run.erosion, run.outputs (RunOutputs writes the
// first and the last).
void SuffusionRun::write_checkpoint() {
  const auto t0 = Clock::now();
  const std::uint64_t step = model_->dem_steps();
  out_->checkpoint(step, spec_.run.run.checkpoint_keep, {text_, source_}, [&](BinaryWriter& w) {
    save_engine(w, *e_);
    save_fluid(w, model_->fluid());
    save_coupled(w, *model_);
    SaveArchive ar(w);
    fields(ar, std::as_const(*this));
  });
  ckpt_.written(step, wall_now(), time());
  prof_.output += seconds_since(t0);
}

void SuffusionRun::resume(BinaryReader& r) {
  // The engine and model as a fresh run builds them, then their state.
  e_ = std::make_unique<DemEngine>();
  configure_engine(*e_, sc());
  load_engine(r, *e_);
  make_model();
  load_fluid(r, model_->fluid(), sc().confinement.enabled);
  load_coupled(r, *model_);
  LoadArchive ar(r);
  fields(ar, *this);
  // Outputs: cut back to the checkpoint's moment, then continued.
  out_->resume(r);
  open_outputs();
  ckpt_.written(model_->dem_steps(), wall_offset_, time());
  fmt::print("{}: restarting from {} at t = {:.6g} s (step {})\n", sc().simulation.name, r.path(), time(),
             model_->dem_steps());
}

void SuffusionRun::start_fresh() {
  open_outputs();
  out_->write_text("scenario.toml", text_);
  build_specimen();
  origin_.record(e_->particles);
  make_model();
  // First fluid step and the initial row.
  t0_ = Clock::now();
  model_->set_boundary(boundary_at(0.0));
  model_->fluid_update(true);
  monitor();
  snapshot();
}

void SuffusionRun::begin() {
  out_ = std::make_unique<RunOutputs>(out_dir_, std::vector<std::string>{"particles", "walls", "contacts", "fluid"},
                                      true, run_directory_mode(restart_ != nullptr, opt_));
  const bool restarting = restart_ != nullptr;
  if (restarting) {
    resume(*restart_);
    restart_.reset();
  } else {
    start_fresh();
  }
  const SpecimenScenario& s = sc();
  const DemEngine& e = *e_;
  const CouplingOptions& co = model_->options();
  ckpt_.every_steps = spec_.run.run.checkpoint_steps;
  ckpt_.every_seconds = spec_.run.run.checkpoint_wall;
  ckpt_.every_sim = spec_.run.run.checkpoint_interval;
  const RunSpec& run = spec_.run.run;
  const double dt = e.dt();
  steps_total_ = static_cast<std::uint64_t>(std::llround(run.duration / dt));
  every_monitor_ = std::max<std::uint64_t>(1, std::llround(run.monitor_interval / dt));
  every_vtk_ = run.vtk_interval > 0 ? std::max<std::uint64_t>(1, std::llround(run.vtk_interval / dt)) : 0;
  fmt::print("{}: {} particles ({} coarse, {} fines), dt = {:.3g} s (limit {:.3g} s, {}), fluid step every {} DEM "
             "steps (dt_f = {:.3g} s), mesh rebuilt every {} fluid steps, {} threads, {} steps -> {}\n",
             s.simulation.name, e.particles.size(), origin_.count_coarse, origin_.count_fine, dt,
             e.time_step_limit().dt_crit, e.time_step_limit().pair, co.fluid_every, co.fluid_every * dt,
             co.remesh_every, e.settings.threads, steps_total_, out_dir_);
  if (const std::string w = time_step_warning(dt, e.time_step_limit()); !w.empty()) fmt::print("{}: {}\n", s.simulation.name, w);
  std::fflush(stdout);
  progress_ = std::make_unique<Progress>(s.simulation.name, run.duration);
  if (restarting) t0_ = Clock::now();
}

bool SuffusionRun::advance() {
  if (model_->fluid_due()) {
    if (ckpt_.due(model_->dem_steps(), wall_now(), time())) write_checkpoint();
    model_->set_boundary(boundary_at(time()));
  }
  const auto ts0 = Clock::now();
  if (sc().confinement.enabled) walls_->update(*e_);
  model_->step();
  const ServoReading w = walls_->measure(*e_);  // for the rows' mean wall stresses
  memory_.wall_axial_sum += w.axial;
  memory_.wall_lateral_sum += w.lateral;
  ++memory_.wall_samples;
  prof_.step += seconds_since(ts0);
  const std::uint64_t k = model_->dem_steps();
  ++run_steps_;
  // Erosion before a fluid step (the mesh then leaves the removed out) and
  // before this step's monitor row (which then counts them).
  if (model_->fluid_due()) erosion_.check(*e_, origin_.x0_by_id, out_dir_);
  if (k % every_monitor_ == 0) {
    monitor();
    progress_->update(time(), k,
                      fmt::format("i = {:.3g}, m_e {:.4g} ({} fines out), Re max {:.3g}", gradient_at(time()),
                                  erosion_.fines_mass() / std::max(1e-300, origin_.mass_fines), erosion_.fines(),
                                  model_->stats().re_max));
  }
  if (every_vtk_ && k % every_vtk_ == 0) snapshot();
  if (opt_.stop_after_steps && run_steps_ >= opt_.stop_after_steps) {
    fmt::print(stderr, "{}: stopped after {} steps (--stop-after-steps), as if interrupted\n", sc().simulation.name,
               run_steps_);
    return false;
  }
  return true;
}

RunOutcome SuffusionRun::finish() {
  const std::size_t logged = erosion_.log().size();
  erosion_.check(*e_, origin_.x0_by_id, out_dir_);
  if (model_->dem_steps() % every_monitor_ != 0 || erosion_.log().size() != logged) monitor();
  if (!every_vtk_ || model_->dem_steps() % every_vtk_ != 0) snapshot();
  progress_->update(time(), model_->dem_steps(), "done", true);

  RunOutcome out;
  out.sim_time = time();
  out.wall_time = wall_now();
  out.steps = model_->dem_steps();
  out.eroded_mass = erosion_.fines_mass();
  out.eroded = erosion_.fines();
  out.coarse_escaped = erosion_.escaped();
  const ParticleStore& P = e_->particles;
  double m_fines = 0;
  std::size_t n_fines = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.kind[i] == Kind::Fine) {
      m_fines += P.m[i];
      ++n_fines;
    }
  const double m_eroded = erosion_.fines_mass();
  out.m_e_fines = m_eroded + m_fines > 0 ? m_eroded / (m_eroded + m_fines) : 0;
  out.m_e_total = m_eroded / origin_.mass_total;
  out_->write_summary(summary(out, n_fines));
  const auto& fs = model_->stats();
  fmt::print("{}: {} steps in {:.1f} s (DEM {:.1f} s, fluid {:.1f} s, drag {:.1f} s, monitors {:.1f} s, output "
             "{:.1f} s); m_e = {:.4g} of the fines ({} out), {:.4g} of the solids\n",
             sc().simulation.name, out.steps, out.wall_time, std::max(0.0, prof_.step - fs.fluid_wall_s - fs.drag_wall_s),
             fs.fluid_wall_s, fs.drag_wall_s, prof_.monitor, prof_.output, out.m_e_fines, erosion_.fines(),
             out.m_e_total);
  if (spec_.run.run.plots && !opt_.plot_script.empty()) out_->plot(opt_.plot_script);
  fmt::print("{}: results in {}\n", sc().simulation.name, out_dir_);
  return out;
}

JsonObject SuffusionRun::summary(const RunOutcome& out, std::size_t fines_left) const {
  const SpecimenScenario& s = sc();
  const DemEngine& e = *e_;
  const CouplingOptions& co = model_->options();
  const double dt = e.dt();
  const auto& phi = model_->fluid().medium().porosity;
  double phi_mean = 0;
  for (double v : phi) phi_mean += v;
  if (!phi.empty()) phi_mean /= phi.size();
  const auto& fs = model_->stats();
  const double fluid_s = fs.fluid_wall_s, drag_s = fs.drag_wall_s;
  const FluidProfile fp = model_->profile();
  const fluid::DfmFluid& f = model_->fluid();
  using I = std::int64_t;
  JsonObject summary = {
      {"dfmdem_version", std::string(kVersion)},
      {"kind", std::string("suffusion")},
      {"name", s.simulation.name},
      {"scenario", source_},
      {"complete", out.steps >= steps_total_},
      {"stop_reason", stop_reason_},
      {"porosity", phi_mean},
      {"porosity_note", std::string("run: final mean cell porosity (thesis eq. IV.3); porosity_initial: the same at t = 0; "
                                    "specimen_porosity: 1 - solid / container volume of the specimen")},
      {"porosity_initial", memory_.porosity_initial},
      {"specimen_porosity", origin_.specimen_porosity},
      {"fines_content", origin_.mass_total > 0 ? origin_.mass_fines / origin_.mass_total : 0.0},
      {"count_coarse", static_cast<I>(origin_.count_coarse)},
      {"count_fine", static_cast<I>(origin_.count_fine)},
      {"fines_left", static_cast<I>(fines_left)},
      {"eroded_count", static_cast<I>(erosion_.fines())},
      {"coarse_escaped", static_cast<I>(erosion_.escaped())},
      {"m_e_fines", out.m_e_fines},
      {"m_e_total", out.m_e_total},
      {"eroded_mass", erosion_.fines_mass()},
      {"mass_initial_total", origin_.mass_total},
      {"mass_initial_fines", origin_.mass_fines},
      {"steps", static_cast<I>(out.steps)},
      {"sim_time", out.sim_time},
      {"wall_time", out.wall_time},
      {"threads", static_cast<I>(e.settings.threads)},
      {"seed", static_cast<I>(s.simulation.seed)},
      {"dt", dt},
      {"dt_crit", e.time_step_limit().dt_crit},
      {"dt_fluid", co.fluid_every * dt},
      {"remesh_every", static_cast<I>(co.remesh_every)},
      {"fluid_model", spec_.fluid.model},
      {"drag", spec_.fluid.drag},
      {"viscosity", spec_.fluid.options.viscosity},
      {"fluid_density", spec_.fluid.options.density},
      {"gradient_final", gradient_at(out.sim_time)},
      {"specimen_length", flow_length()},
      {"flow_start", spec_.flow.start},
      {"mesh_cells", static_cast<I>(f.mesh().cell_count())},
      {"mesh_rebuilds", static_cast<I>(fs.rebuilds)},
      {"fluid_steps", static_cast<I>(fs.fluid_steps)},
      {"mesh_rebuilds_kept", static_cast<I>(f.rebuilds_kept())},
      {"mesh_rebuilds_untriangulated", static_cast<I>(f.rebuilds_untriangulated())},
      {"fluid_analyses", static_cast<I>(model_->fluid().solver().analyses())},
      {"fluid_factorizations", static_cast<I>(model_->fluid().solver().factorizations())},
      {"re_max_final", fs.re_max},
      {"flow_law", std::string(spec_.fluid.options.flow_law == fluid::FlowLaw::Darcy ? "darcy" : "forchheimer")},
      {"flow_iterations", static_cast<I>(fs.flow_iterations)},
      {"flow_iterations_max", static_cast<I>(fs.flow_iterations_max)},
      {"flow_iterations_mean", fs.fluid_steps ? static_cast<double>(fs.flow_iterations) / fs.fluid_steps : 0.0},
      {"coordination", last_contacts_.coordination},
      {"unbalanced_force_ratio", e.unbalanced_force_ratio()},
      {"profile_dem_s", std::max(0.0, prof_.step - fluid_s - drag_s)},
      {"profile_fluid_s", fluid_s},
      {"profile_fluid_grains_s", fp.grains},
      {"profile_fluid_triangulate_s", fp.triangulate},
      {"profile_fluid_geometry_s", fp.geometry},
      {"profile_fluid_fines_s", fp.fines},
      {"profile_fluid_network_s", fp.network},
      {"profile_fluid_solve_s", fp.solve},
      {"profile_fluid_solve_analyze_s", fp.analyze},
      {"profile_fluid_solve_assemble_s", fp.assemble},
      {"profile_fluid_solve_factorize_s", fp.factorize},
      {"profile_fluid_solve_linear_s", fp.linear},
      {"profile_fluid_fields_s", fp.fields},
      {"profile_fluid_exchange_s", fp.exchange},
      {"profile_fluid_particles_s", fp.particles},
      {"profile_drag_s", drag_s},
      {"profile_monitors_s", prof_.monitor},
      {"profile_output_s", prof_.output}};
  // V12 on the run: how far the rows' mean wall stresses strayed from p'.
  if (const ServoSettings& t = walls_->settings(); s.confinement.enabled) {
    summary.push_back({"confinement_stress_Pa", t.axial_stress});
    summary.push_back({"wall_stress_axial_max_error", memory_.wall_axial_worst});
    if (t.lateral_stress > 0) summary.push_back({"wall_stress_lateral_max_error", memory_.wall_lateral_worst});
  }
  const ParticleStore& P = e.particles;
  for (const auto& l : fines_by_layer(P.x, P.m, P.kind, s.container.lo().z, s.container.hi().z, spec_.run.run.layers,
                                      spec_.run.layers_top_down))
    summary.push_back({fmt::format("layer_{}_fines_share", l.layer), l.share});
  return summary;
}

}  // namespace

std::unique_ptr<Run> make_suffusion_run(const std::string& toml_text, const std::string& source,
                                        const std::string& out_dir, const RunOptions& opt) {
  return std::make_unique<SuffusionRun>(toml_text, source, out_dir, opt);
}

std::unique_ptr<Run> make_suffusion_restart(Restart restart, const std::string& out_dir, const RunOptions& opt) {
  return std::make_unique<SuffusionRun>(restart.scenario.text, restart.scenario.source, out_dir, opt,
                                        std::move(restart.reader));
}

}  // namespace dfmdem
