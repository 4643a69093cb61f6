#include "sim/suffusion_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "analysis/layers.hpp"
#include "coupling/coupled.hpp"
#include "sim/dem_run.hpp"
#include "sim/monitors.hpp"
#include "sim/snapshots.hpp"
#include "sim/specimen_generate.hpp"
#include "sim/specimen_output.hpp"
#include "dfmdem/version.hpp"
#include "core/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "sim/checkpoint_dem.hpp"
#include "sim/checkpoint_fluid.hpp"
#include "io/csv_writer.hpp"
#include "io/json_writer.hpp"
#include "scenario/suffusion_scenario.hpp"
#include "io/vtk_writer.hpp"

namespace dfmdem {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kColumns = {
    "time_s", "step", "gradient", "dp_Pa", "outlet_flux_m3_s", "inlet_flux_m3_s", "darcy_velocity_m_s",
    "hydraulic_conductivity_m_s", "permeability_m2", "eroded_mass_kg", "m_e_fines", "m_e_total", "fines_left",
    "eroded_count", "coarse_escaped", "porosity_mean_cell", "porosity_volume", "mean_fine_displacement_m",
    "contacts", "wall_contacts", "contacts_strong", "strong_cc", "strong_cf", "strong_ff", "weak_cc", "weak_cf",
    "weak_ff", "fines_in_strong_share", "coordination", "coordination_coarse", "anisotropy", "anisotropy_strong",
    "strain_energy_n_J", "strain_energy_t_J", "strain_energy_rate_W", "kinetic_energy_J", "unbalanced_force_ratio",
    "volumetric_strain", "height_m", "fluid_velocity_mean_m_s", "re_max", "re_mean", "re_pore_mean", "re_pore_max",
    "fluid_force_coarse_N", "fluid_force_fines_N", "seepage_force_N", "flow_iterations", "mesh_cells", "mesh_rebuilds",
    "mesh_clipped_cells", "mesh_floored_cells", "transfer_mass_change_kg", "mass_balance_error", "wall_s"};



// The engine of a run: scenario materials per grading class + walls (+ the
// plate's), [dem] settings, the container walls with the base replaced by the
// outlet plate when [plate] is set.
void configure_engine(DemEngine& e, const SpecimenScenario& sc) {
  const SpecimenMaterials sm = specimen_materials(sc);
  e.materials = sm.materials;
  const double skin = e.settings.skin;
  e.settings = sc.dem;
  e.settings.threads = sc.simulation.threads;
  set_process_threads(e.settings.threads);
  if (e.settings.skin <= 0) e.settings.skin = skin;
  e.settings.model_volume = sc.container.volume();
  e.walls = sc.container.walls(sm.wall);
  if (sc.plate.enabled) install_outlet_plate(sc, e.walls, e.materials);
  e.prepare();
}

fluid::Container fluid_container(const ContainerSpec& c) {
  if (c.shape == ContainerSpec::Shape::Box) return fluid::Container::box(c.lo(), c.hi());
  return fluid::Container::cylinder(0, 0, 0.5 * c.diameter, 0, c.height);
}

class SuffusionRun {
 public:
  SuffusionRun(const std::string& text, const std::string& source, const std::string& out_dir,
               const SuffusionRunOptions& opt)
      : text_(text), source_(source), out_(out_dir), opt_(opt) {
    ScenarioReader reader = ScenarioReader::from_string(text, source);
    spec_ = read_suffusion_scenario(reader);  // all input checked before anything is written
  }

  // A fresh run, or (restart != null) the continuation of a checkpoint whose
  // "run.scenario" section has been read: begin, advance to the scenario's
  // duration, finish.
  SuffusionOutcome run(BinaryReader* restart);

  // The same in pieces (Simulation): begin() builds or restores the model
  // and opens the outputs; advance() takes one DEM step with its erosion
  // check, monitor row, snapshot and checkpoint as due (false: stopped by
  // stop_after_steps); finish() writes the last row, summary.json and plots.
  void begin(BinaryReader* restart);
  bool advance();
  SuffusionOutcome finish();
  std::uint64_t steps_total() const { return steps_total_; }
  double time() const { return run_time(); }
  const DemEngine& engine() const { return *e_; }
  const CoupledModel& model() const { return *model_; }
  // From now on the gradient is i (the schedule no longer applies).
  void set_gradient(double i) { gradient_override_ = i; }
  double gradient() const { return gradient_at(run_time()); }
  const std::vector<std::vector<double>>& monitor_rows() const { return monitor_rows_; }
  static const std::vector<std::string>& monitor_names();
  const std::vector<ErodedRecord>& eroded() const { return eroded_; }

 private:
  static constexpr int kSeries = 4;
  static constexpr const char* kSeriesNames[kSeries] = {"particles", "walls", "contacts", "fluid"};
  void start_fresh();
  void resume(BinaryReader& r);
  void make_model();
  void open_outputs(bool append);
  std::vector<std::string> growing_files() const;
  void write_checkpoint();
  double wall_now() const { return wall_offset_ + seconds_since(t0_); }
  const SpecimenScenario& sc() const { return spec_.specimen; }
  double gradient_at(double t) const {
    if (gradient_override_) return *gradient_override_;
    return t < spec_.flow.start ? 0.0 : spec_.flow.schedule.at(t - spec_.flow.start);
  }
  void monitor_row(std::vector<double> values) {
    ts_->row(values);
    monitor_rows_.push_back(std::move(values));
  }
  fluid::BoundaryPressure boundary_at(double t) const {
    return fluid::gradient_pressures(gradient_at(t), spec_.flow.length, spec_.flow.direction,
                                     spec_.fluid.options.density, spec_.fluid.options.gravity);
  }
  void build_fresh();
  void erosion_check();
  void monitor();
  void snapshot();
  double run_time() const { return e_->time(); }

  std::string text_, source_, out_;
  SuffusionRunOptions opt_;
  SuffusionScenario spec_;
  std::unique_ptr<DemEngine> e_;
  std::unique_ptr<CoupledModel> model_;
  Clock::time_point t0_ = Clock::now();

  // Per stable id: initial position, alive flag.
  std::vector<Vec3> x0_by_id_;
  double mass0_total_ = 0, mass0_fines_ = 0;
  std::size_t count0_coarse_ = 0, count0_fine_ = 0;
  double specimen_porosity_ = kNaN, porosity_initial_ = kNaN;
  double height0_ = 0;
  std::vector<ErodedRecord> eroded_;  // fines and coarse, in order of removal
  double eroded_fines_mass_ = 0;
  std::size_t eroded_fines_ = 0, coarse_escaped_ = 0;

  std::unique_ptr<CsvWriter> ts_, layers_, eroded_csv_, regions_;
  std::unique_ptr<PvdSeries> pvd_[kSeries];  // kSeriesNames
  CheckpointSchedule ckpt_;
  double wall_offset_ = 0;  // wall seconds of the run before a restart
  int snapshot_ = 0;
  double last_strain_energy_ = kNaN, last_strain_time_ = 0;
  bool warned_darcy_ = false;  // the Darcy-law warning is printed once
  ContactStats last_stats_;
  double prof_monitor_ = 0, prof_output_ = 0, prof_step_ = 0;
  std::uint64_t run_steps_ = 0;
  // The stepping state (begin/advance/finish).
  std::uint64_t steps_total_ = 0, every_monitor_ = 1, every_vtk_ = 0;
  std::unique_ptr<Progress> progress_;
  std::optional<double> gradient_override_;
  std::vector<std::vector<double>> monitor_rows_;
};

const std::vector<std::string>& SuffusionRun::monitor_names() { return kColumns; }

void SuffusionRun::build_fresh() {
  const SpecimenScenario& s = sc();
  fmt::print("{}: building the specimen ({} method)\n", s.simulation.name,
             s.specimen.method == SpecimenSpec::Method::Grow      ? "grow"
             : s.specimen.method == SpecimenSpec::Method::Deposit ? "deposit"
                                                                  : "file");
  std::fflush(stdout);
  Specimen sp = generate_specimen(s, [](const std::string& line) {
    fmt::print(stderr, "  {}\n", line);
    std::fflush(stderr);
  });
  const SpecimenReport rep = write_specimen(out_ + "/specimen", s, sp);
  specimen_porosity_ = rep.porosity;
  fmt::print("{}: specimen porosity {:.4f}, FC {:.4f}, {} coarse + {} fines, ufr {:.3g} ({:.1f} s) -> {}/specimen\n",
             s.simulation.name, rep.porosity, rep.fines_content, rep.count_coarse, rep.count_fine,
             rep.unbalanced_force_ratio, sp.stats.wall_time, out_);
  e_ = std::make_unique<DemEngine>(std::move(sp.engine));
  configure_engine(*e_, s);
  e_->set_time(0.0);
}

void SuffusionRun::erosion_check() {
  ParticleStore& P = e_->particles;
  const Vec3 lo = sc().container.lo(), hi = sc().container.hi();
  const bool box = sc().container.shape == ContainerSpec::Shape::Box;
  const double r_cyl = 0.5 * sc().container.diameter;
  for (std::size_t i = P.size(); i-- > 0;) {
    const Vec3& x = P.x[i];
    const double r = P.r[i];
    if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z)))
      throw std::runtime_error(fmt::format(
          "t = {:.6g} s: {} particle id {} has a non-finite position: the run became unstable (reduce [dem] dt, "
          "or check the fluid forces); the last checkpoint in {}/checkpoints is before this",
          run_time(), kind_name(P.kind[i]), P.id[i], out_));
    // Fully through the outlet plate, or (a numerical escape) outside the container.
    const bool through = x.z + r < lo.z;
    const bool outside = x.z - r > hi.z ||
                         (box ? (x.x + r < lo.x || x.x - r > hi.x || x.y + r < lo.y || x.y - r > hi.y)
                              : std::hypot(x.x, x.y) - r > r_cyl);
    if (!through && !outside) continue;
    const ErodedRecord rec{P.id[i], run_time(), 2 * r, P.m[i], x0_by_id_[P.id[i]], P.kind[i]};
    eroded_.push_back(rec);
    eroded_csv_->row({static_cast<double>(rec.id), rec.time, rec.diameter, rec.mass, rec.x0.x, rec.x0.y, rec.x0.z,
                      static_cast<double>(static_cast<int>(rec.kind))});
    if (P.kind[i] == Kind::Fine && through) {
      eroded_fines_mass_ += P.m[i];
      ++eroded_fines_;
    } else {
      ++coarse_escaped_;
      fmt::print(stderr, "warning: t = {:.6g} s: {} particle id {} (d = {:.4g} mm) left the container at "
                 "({:.4g}, {:.4g}, {:.4g}) mm; logged in eroded.csv, not counted as eroded fines\n",
                 run_time(), kind_name(P.kind[i]), P.id[i], 2e3 * r, 1e3 * x.x, 1e3 * x.y, 1e3 * x.z);
    }
    e_->remove_particle(i);
  }
}

void SuffusionRun::monitor() {
  const auto t0 = Clock::now();
  DemEngine& e = *e_;
  const ParticleStore& P = e.particles;
  const fluid::DfmFluid& f = model_->fluid();
  const ContactStats st = engine_contact_stats(e);
  last_stats_ = st;
  const double t = run_time();
  const double i_now = gradient_at(t);
  const fluid::BoundaryPressure& bc = model_->boundary();
  const double dp = std::abs(bc.at(fluid::Surface::Top) - bc.at(fluid::Surface::Bottom));
  const double area = sc().container.shape == ContainerSpec::Shape::Box
                          ? sc().container.size.x * sc().container.size.y
                          : 0.25 * std::numbers::pi * sc().container.diameter * sc().container.diameter;
  const fluid::StepResult& sr = model_->stats().last_solve;
  const double q = sr.outflow;
  const double darcy = q / area;
  const double L = spec_.flow.length;
  // Remaining fines, displacement, height of the coarse skeleton.
  double m_fines = 0, disp = 0, height = 0;
  std::size_t n_fines = 0;
  for (std::size_t k = 0; k < P.size(); ++k) {
    if (P.kind[k] == Kind::Fine) {
      m_fines += P.m[k];
      disp += norm(P.x[k] - x0_by_id_[P.id[k]]);
      ++n_fines;
    } else {
      height = std::max(height, P.x[k].z + P.r[k]);
    }
  }
  // Fluid: mean cell porosity (thesis eq. IV.3), pore / cell volume, mean speed.
  const auto& phi = f.medium().porosity;
  const auto& vp = f.medium().pore_volume;
  const auto& vol = f.cells().volume;
  const auto& vel = model_->cell_velocities().interstitial;
  double phi_mean = 0, vp_sum = 0, v_sum = 0, speed = 0;
  for (std::size_t c = 0; c < phi.size(); ++c) {
    phi_mean += phi[c];
    vp_sum += vp[c];
    v_sum += vol[c];
    if (c < vel.size()) speed += vp[c] * norm(vel[c]);
  }
  const std::size_t nc = phi.size();
  if (nc > 0) phi_mean /= nc;
  // Pore (particle) Reynolds number of the flow, rho_f |q| d_m / mu per cell
  // (q the Darcy velocity, d_m the cell's grain diameter): volume-weighted
  // mean and maximum.
  const auto& qd = model_->cell_velocities().darcy;
  const auto& dm = f.medium().grain_diameter;
  const fluid::FluidOptions& fo = spec_.fluid.options;
  double re_p_sum = 0, re_p_max = 0;
  for (std::size_t c = 0; c < nc && c < qd.size(); ++c) {
    const double re = fo.density * norm(qd[c]) * dm[c] / fo.viscosity;
    re_p_sum += std::max(vol[c], 0.0) * re;
    re_p_max = std::max(re_p_max, re);
  }
  const double re_p_mean = v_sum > 0 ? re_p_sum / v_sum : 0.0;
  if (fo.flow_law == fluid::FlowLaw::Darcy && re_p_max > 10 && !warned_darcy_) {
    warned_darcy_ = true;
    fmt::print(stderr, "warning: t = {:.6g} s: flow_law = \"darcy\" at a pore Reynolds number of {:.3g} (mean {:.3g}): "
               "Darcy's law holds below ~10 and overestimates the flow beyond (Ergun); flow_law = \"forchheimer\" "
               "adds the inertial term\n", t, re_p_max, re_p_mean);
  }
  // Fluid forces on the grains along the flow (buoyancy excluded) against
  // the seepage force dp A that the water loses between inlet and outlet.
  const double dir = bc.at(fluid::Surface::Top) >= bc.at(fluid::Surface::Bottom) ? -1.0 : 1.0;
  if (!std::isfinite(porosity_initial_) && nc > 0) porosity_initial_ = phi_mean;
  const double strain_e = st.strain_energy_n + st.strain_energy_t;
  const double rate = std::isfinite(last_strain_energy_) && t > last_strain_time_
                          ? (strain_e - last_strain_energy_) / (t - last_strain_time_)
                          : 0.0;
  last_strain_energy_ = strain_e;
  last_strain_time_ = t;
  const double m_e_fines = eroded_fines_mass_ + m_fines > 0 ? eroded_fines_mass_ / (eroded_fines_mass_ + m_fines) : 0.0;
  const auto& fs = model_->stats();
  monitor_row({t,
            static_cast<double>(model_->dem_steps()),
            i_now,
            dp,
            q,
            sr.inflow,
            darcy,
            i_now != 0 ? darcy / std::abs(i_now) : kNaN,
            dp > 0 ? spec_.fluid.options.viscosity * q * L / (area * dp) : kNaN,
            eroded_fines_mass_,
            m_e_fines,
            eroded_fines_mass_ / mass0_total_,
            static_cast<double>(n_fines),
            static_cast<double>(eroded_fines_),
            static_cast<double>(coarse_escaped_),
            nc ? phi_mean : kNaN,
            v_sum > 0 ? vp_sum / v_sum : kNaN,
            n_fines ? disp / n_fines : 0.0,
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
            st.coordination_coarse,
            st.anisotropy,
            st.anisotropy_strong,
            st.strain_energy_n,
            st.strain_energy_t,
            rate,
            e.kinetic_energy(),
            e.unbalanced_force_ratio(),
            height0_ > 0 ? (height0_ - height) / height0_ : 0.0,
            height,
            vp_sum > 0 ? speed / vp_sum : 0.0,
            fs.re_max,
            fs.re_mean,
            re_p_mean,
            re_p_max,
            dir * fs.force_coarse.z,
            dir * fs.force_fines.z,
            dp * area,
            static_cast<double>(fs.last_solve.flow_iterations),
            static_cast<double>(nc),
            static_cast<double>(fs.rebuilds),
            static_cast<double>(f.cells().clipped_count),
            static_cast<double>(f.medium().floored),
            f.last_transfer().mass_change(),
            sr.balance_error,
            wall_now()});
  const Vec3 lo = sc().container.lo(), hi = sc().container.hi();
  for (const auto& l :
       fines_by_layer(P.x, P.m, P.kind, lo.z, hi.z, spec_.run.run.layers, spec_.run.layers_top_down))
    layers_->row({t, static_cast<double>(l.layer), l.z_min, l.z_max, l.fines_mass, l.share});
  if (regions_) {
    const auto& cen = f.cells().centroid;
    int k = 0;
    for (const auto& r : spec_.run.regions) {
      ++k;
      auto inside = [&](const Vec3& x) {
        return x.x >= r.lo.x && x.x <= r.hi.x && x.y >= r.lo.y && x.y <= r.hi.y && x.z >= r.lo.z && x.z <= r.hi.z;
      };
      std::size_t fines = 0;
      for (std::size_t p = 0; p < P.size(); ++p) fines += P.kind[p] == Kind::Fine && inside(P.x[p]);
      double rvp = 0, rv = 0, rs = 0;
      Vec3 ru;
      for (std::size_t c = 0; c < nc; ++c)
        if (inside(cen[c])) {
          rvp += vp[c];
          rv += vol[c];
          if (c < vel.size()) {
            rs += vp[c] * norm(vel[c]);
            ru += vp[c] * vel[c];
          }
        }
      const double box_v = (r.hi.x - r.lo.x) * (r.hi.y - r.lo.y) * (r.hi.z - r.lo.z);
      regions_->row({t, static_cast<double>(k), static_cast<double>(fines), fines / box_v,
                     rv > 0 ? rvp / rv : kNaN, rvp > 0 ? rs / rvp : kNaN, rvp > 0 ? ru.z / rvp : kNaN});
    }
  }
  prof_monitor_ += seconds_since(t0);
}

void SuffusionRun::snapshot() {
  const auto t0 = Clock::now();
  DemEngine& e = *e_;
  const ParticleStore& P = e.particles;
  const std::string pf = fmt::format("particles_{:05d}.vtu", snapshot_), wf = fmt::format("walls_{:05d}.vtu", snapshot_),
                    cf = fmt::format("contacts_{:05d}.vtu", snapshot_), ff = fmt::format("fluid_{:05d}.vtu", snapshot_);
  VtkArray disp{"displacement_m", 3, {}}, fext{"fluid_force_N", 3, {}};
  disp.values.reserve(3 * P.size());
  fext.values.reserve(3 * P.size());
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec3 d = P.x[i] - x0_by_id_[P.id[i]];
    disp.values.insert(disp.values.end(), {d.x, d.y, d.z});
    const Vec3& g = P.f_ext[i];
    fext.values.insert(fext.values.end(), {g.x, g.y, g.z});
  }
  write_particles_vtu(out_ + "/vtk/" + pf, P, {disp, fext});
  write_walls_vtu(out_ + "/vtk/" + wf, e.walls, sc().container.lo(), sc().container.hi());
  write_contacts_vtu(out_ + "/vtk/" + cf, e);
  write_fluid_vtu(out_ + "/vtk/" + ff, model_->fluid(), model_->boundary());
  pvd_[0]->add(run_time(), pf);
  pvd_[1]->add(run_time(), wf);
  pvd_[2]->add(run_time(), cf);
  pvd_[3]->add(run_time(), ff);
  ++snapshot_;
  prof_output_ += seconds_since(t0);
}

void SuffusionRun::make_model() {
  fluid::DfmSetup setup;
  setup.container = fluid_container(sc().container);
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
}

void SuffusionRun::open_outputs(bool append) {
  make_directories(out_);
  make_directories(out_ + "/vtk");
  make_directories(out_ + "/plots");
  make_directories(out_ + "/checkpoints");
  ts_ = std::make_unique<CsvWriter>(out_ + "/timeseries.csv", kColumns, append);
  layers_ = std::make_unique<CsvWriter>(out_ + "/layers.csv", std::vector<std::string>{"time_s", "layer", "z_min_m",
                                                                                     "z_max_m", "fines_mass_kg",
                                                                                     "fines_share"},
                                        append);
  eroded_csv_ = std::make_unique<CsvWriter>(
      out_ + "/eroded.csv",
      std::vector<std::string>{"id", "time_s", "diameter_m", "mass_kg", "x0_m", "y0_m", "z0_m", "kind"}, append);
  if (!spec_.run.regions.empty())
    regions_ = std::make_unique<CsvWriter>(out_ + "/regions.csv",
                                           std::vector<std::string>{"time_s", "region", "fines", "fines_density_1_m3",
                                                                    "porosity", "fluid_speed_m_s",
                                                                    "fluid_velocity_z_m_s"},
                                           append);
  for (int k = 0; k < kSeries; ++k)
    pvd_[k] = std::make_unique<PvdSeries>(out_ + "/vtk/" + kSeriesNames[k] + ".pvd");
  write_paraview_state(out_);
}

// Every output file that grows during the run, in checkpoint order.
std::vector<std::string> SuffusionRun::growing_files() const {
  std::vector<std::string> f = {out_ + "/timeseries.csv", out_ + "/layers.csv", out_ + "/eroded.csv"};
  if (!spec_.run.regions.empty()) f.push_back(out_ + "/regions.csv");
  return f;
}

void SuffusionRun::write_checkpoint() {
  const auto t0 = Clock::now();
  const std::uint64_t step = model_->dem_steps();
  BinaryWriter w(checkpoint_path(out_, step));
  w.begin_section("run.scenario");
  w.str(text_);
  w.str(source_);
  w.end_section();
  save_engine(w, *e_);
  save_fluid(w, model_->fluid());
  const CoupledModel::State cs = model_->state();
  w.begin_section("coupled");
  w.pod(cs.dem_steps);
  w.pod(cs.updated_at);
  w.pod(cs.stats);
  w.pod(cs.bc);
  w.vec(cs.u_by_id);
  w.vec(cs.fp_by_id);
  w.vec(cs.phi_by_id);
  w.vec(cs.a_by_id);
  w.vec(cs.b_by_id);
  w.end_section();
  w.begin_section("run.state");
  w.vec(x0_by_id_);
  for (double v : {mass0_total_, mass0_fines_, specimen_porosity_, porosity_initial_, height0_, eroded_fines_mass_,
                   last_strain_energy_, last_strain_time_, prof_monitor_, prof_output_, prof_step_, wall_now()})
    w.pod(v);
  for (std::uint64_t v : {std::uint64_t(count0_coarse_), std::uint64_t(count0_fine_), std::uint64_t(eroded_fines_),
                          std::uint64_t(coarse_escaped_), std::uint64_t(snapshot_), run_steps_})
    w.pod(v);
  w.vec(eroded_);
  w.end_section();
  w.begin_section("run.outputs");
  const auto files = growing_files();
  w.pod(static_cast<std::uint64_t>(files.size()));
  for (const auto& f : files) w.pod(static_cast<std::uint64_t>(std::filesystem::file_size(f)));
  for (const auto& series : pvd_) {
    w.pod(static_cast<std::uint64_t>(series->entries().size()));
    for (const auto& [t, name] : series->entries()) {
      w.pod(t);
      w.str(name);
    }
  }
  w.end_section();
  w.commit();
  ckpt_.written(step, wall_now());
  // Keep the newest checkpoint_keep files.
  std::vector<std::string> all;
  for (const auto& entry : std::filesystem::directory_iterator(out_ + "/checkpoints"))
    if (entry.path().extension() == ".ckpt") all.push_back(entry.path().string());
  std::sort(all.begin(), all.end());  // zero-padded step numbers
  for (std::size_t k = 0; k + spec_.run.checkpoint_keep < all.size(); ++k) std::filesystem::remove(all[k]);
  prof_output_ += seconds_since(t0);
}

void SuffusionRun::resume(BinaryReader& r) {
  // The engine and model as a fresh run builds them, then their state.
  e_ = std::make_unique<DemEngine>();
  configure_engine(*e_, sc());
  load_engine(r, *e_);
  make_model();
  load_fluid(r, model_->fluid());
  CoupledModel::State cs;
  r.begin_section("coupled");
  r.pod(cs.dem_steps);
  r.pod(cs.updated_at);
  r.pod(cs.stats);
  r.pod(cs.bc);
  r.vec(cs.u_by_id);
  r.vec(cs.fp_by_id);
  r.vec(cs.phi_by_id);
  r.vec(cs.a_by_id);
  r.vec(cs.b_by_id);
  r.end_section();
  model_->restore(cs);
  r.begin_section("run.state");
  r.vec(x0_by_id_);
  for (double* v : {&mass0_total_, &mass0_fines_, &specimen_porosity_, &porosity_initial_, &height0_,
                    &eroded_fines_mass_, &last_strain_energy_, &last_strain_time_, &prof_monitor_, &prof_output_,
                    &prof_step_, &wall_offset_})
    r.pod(*v);
  std::uint64_t u[6];
  for (auto& v : u) r.pod(v);
  count0_coarse_ = u[0];
  count0_fine_ = u[1];
  eroded_fines_ = u[2];
  coarse_escaped_ = u[3];
  snapshot_ = static_cast<int>(u[4]);
  run_steps_ = u[5];
  r.vec(eroded_);
  r.end_section();
  // Outputs: cut back to the checkpoint's moment, then continued.
  r.begin_section("run.outputs");
  const auto files = growing_files();
  if (r.get<std::uint64_t>() != files.size()) r.fail("the run's output files differ from the checkpoint's");
  for (const auto& f : files) {
    const auto size = r.get<std::uint64_t>();
    if (!std::filesystem::exists(f) || std::filesystem::file_size(f) < size)
      r.fail(fmt::format("{} is missing or shorter than when the checkpoint was written ({} bytes): restart in the "
                         "run directory the checkpoint belongs to",
                         f, size));
    std::filesystem::resize_file(f, size);
  }
  open_outputs(true);
  for (auto& series : pvd_) {
    std::vector<std::pair<double, std::string>> entries(r.get<std::uint64_t>());
    for (auto& [t, name] : entries) {
      r.pod(t);
      name = r.str();
    }
    series->restore(std::move(entries));
  }
  r.end_section();
  ckpt_.written(model_->dem_steps(), wall_offset_);
  fmt::print("{}: restarting from {} at t = {:.6g} s (step {})\n", sc().simulation.name, r.path(), run_time(),
             model_->dem_steps());
}

void SuffusionRun::start_fresh() {
  open_outputs(false);
  write_atomically(out_ + "/scenario.toml", [&](std::ostream& o) { o << text_; });
  build_fresh();
  const ParticleStore& P = e_->particles;
  x0_by_id_.assign(P.next_id(), Vec3{});
  for (std::size_t i = 0; i < P.size(); ++i) {
    x0_by_id_[P.id[i]] = P.x[i];
    mass0_total_ += P.m[i];
    if (P.kind[i] == Kind::Fine) {
      mass0_fines_ += P.m[i];
      ++count0_fine_;
    } else {
      ++count0_coarse_;
      height0_ = std::max(height0_, P.x[i].z + P.r[i]);
    }
  }
  make_model();
  // First fluid step and the initial row.
  t0_ = Clock::now();
  model_->set_boundary(boundary_at(0.0));
  model_->fluid_update(true);
  monitor();
  snapshot();
}

SuffusionOutcome SuffusionRun::run(BinaryReader* restart) {
  begin(restart);
  while (model_->dem_steps() < steps_total_)
    if (!advance()) {
      SuffusionOutcome cut;
      cut.sim_time = run_time();
      cut.steps = model_->dem_steps();
      return cut;
    }
  return finish();
}

void SuffusionRun::begin(BinaryReader* restart) {
  const SpecimenScenario& s = sc();
  if (restart)
    resume(*restart);
  else
    start_fresh();
  DemEngine& e = *e_;
  const ParticleStore& P = e.particles;
  const CouplingOptions& co = model_->options();
  ckpt_.every_steps = spec_.run.checkpoint_steps;
  ckpt_.every_seconds = spec_.run.checkpoint_wall;
  const RunSpec& run = spec_.run.run;
  const double dt = e.dt();
  steps_total_ = static_cast<std::uint64_t>(std::llround(run.duration / dt));
  every_monitor_ = std::max<std::uint64_t>(1, std::llround(run.monitor_interval / dt));
  every_vtk_ = run.vtk_interval > 0 ? std::max<std::uint64_t>(1, std::llround(run.vtk_interval / dt)) : 0;
  fmt::print("{}: {} particles ({} coarse, {} fines), dt = {:.3g} s (limit {:.3g} s, {}), fluid step every {} DEM "
             "steps (dt_f = {:.3g} s), mesh rebuilt every {} fluid steps, {} threads, {} steps -> {}\n",
             s.simulation.name, P.size(), count0_coarse_, count0_fine_, dt, e.time_step_limit().dt_crit,
             e.time_step_limit().pair, co.fluid_every, co.fluid_every * dt, co.remesh_every, e.settings.threads,
             steps_total_, out_);
  std::fflush(stdout);
  progress_ = std::make_unique<Progress>(s.simulation.name, run.duration);
  if (restart) t0_ = Clock::now();
}

bool SuffusionRun::advance() {
  if (model_->fluid_due()) {
    if (ckpt_.due(model_->dem_steps(), wall_now())) write_checkpoint();
    model_->set_boundary(boundary_at(run_time()));
  }
  const auto ts0 = Clock::now();
  model_->step();
  prof_step_ += seconds_since(ts0);
  const std::uint64_t k = model_->dem_steps();
  ++run_steps_;
  // Erosion before a fluid step (the mesh then leaves the removed out) and
  // before this step's monitor row (which then counts them).
  if (model_->fluid_due()) erosion_check();
  if (k % every_monitor_ == 0) {
    monitor();
    progress_->update(run_time(), k,
                      fmt::format("i = {:.3g}, m_e {:.4g} ({} fines out), Re max {:.3g}", gradient_at(run_time()),
                                  eroded_fines_mass_ / std::max(1e-300, mass0_fines_), eroded_fines_,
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

SuffusionOutcome SuffusionRun::finish() {
  const SpecimenScenario& s = sc();
  DemEngine& e = *e_;
  const ParticleStore& P = e.particles;
  const CouplingOptions& co = model_->options();
  const RunSpec& run = spec_.run.run;
  const double dt = e.dt();
  const bool complete = model_->dem_steps() >= steps_total_;
  const std::size_t logged = eroded_.size();
  erosion_check();
  if (model_->dem_steps() % every_monitor_ != 0 || eroded_.size() != logged) monitor();
  if (!every_vtk_ || model_->dem_steps() % every_vtk_ != 0) snapshot();
  progress_->update(run_time(), model_->dem_steps(), "done", true);

  // --- summary
  SuffusionOutcome out;
  out.sim_time = run_time();
  out.wall_time = wall_now();
  out.steps = model_->dem_steps();
  out.eroded_mass = eroded_fines_mass_;
  out.eroded = eroded_fines_;
  out.coarse_escaped = coarse_escaped_;
  double m_fines = 0;
  std::size_t n_fines = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.kind[i] == Kind::Fine) {
      m_fines += P.m[i];
      ++n_fines;
    }
  out.m_e_fines = eroded_fines_mass_ + m_fines > 0 ? eroded_fines_mass_ / (eroded_fines_mass_ + m_fines) : 0;
  out.m_e_total = eroded_fines_mass_ / mass0_total_;
  const auto& phi = model_->fluid().medium().porosity;
  double phi_mean = 0;
  for (double v : phi) phi_mean += v;
  if (!phi.empty()) phi_mean /= phi.size();
  const auto& fs = model_->stats();
  const double fluid_s = fs.fluid_wall_s, drag_s = fs.drag_wall_s;
  using I = std::int64_t;
  JsonObject summary = {
      {"dfmdem_version", std::string(kVersion)},
      {"kind", std::string("suffusion")},
      {"name", s.simulation.name},
      {"scenario", source_},
      {"complete", complete},
      {"porosity", phi_mean},
      {"porosity_note", std::string("run: final mean cell porosity (thesis eq. IV.3); porosity_initial: the same at t = 0; "
                                    "specimen_porosity: 1 - solid / container volume of the specimen")},
      {"porosity_initial", porosity_initial_},
      {"specimen_porosity", specimen_porosity_},
      {"fines_content", mass0_total_ > 0 ? mass0_fines_ / mass0_total_ : 0.0},
      {"count_coarse", static_cast<I>(count0_coarse_)},
      {"count_fine", static_cast<I>(count0_fine_)},
      {"fines_left", static_cast<I>(n_fines)},
      {"eroded_count", static_cast<I>(eroded_fines_)},
      {"coarse_escaped", static_cast<I>(coarse_escaped_)},
      {"m_e_fines", out.m_e_fines},
      {"m_e_total", out.m_e_total},
      {"eroded_mass", eroded_fines_mass_},
      {"mass_initial_total", mass0_total_},
      {"mass_initial_fines", mass0_fines_},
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
      {"specimen_length", spec_.flow.length},
      {"flow_start", spec_.flow.start},
      {"mesh_cells", static_cast<I>(model_->fluid().mesh().cell_count())},
      {"mesh_rebuilds", static_cast<I>(fs.rebuilds)},
      {"fluid_steps", static_cast<I>(fs.fluid_steps)},
      {"mesh_rebuilds_kept", static_cast<I>(model_->fluid().rebuilds_kept())},
      {"mesh_rebuilds_untriangulated", static_cast<I>(model_->fluid().rebuilds_untriangulated())},
      {"fluid_analyses", static_cast<I>(model_->fluid().solver().analyses())},
      {"fluid_factorizations", static_cast<I>(model_->fluid().solver().factorizations())},
      {"re_max_final", fs.re_max},
      {"flow_law", std::string(spec_.fluid.options.flow_law == fluid::FlowLaw::Darcy ? "darcy" : "forchheimer")},
      {"flow_iterations", static_cast<I>(fs.flow_iterations)},
      {"flow_iterations_max", static_cast<I>(fs.flow_iterations_max)},
      {"flow_iterations_mean", fs.fluid_steps ? static_cast<double>(fs.flow_iterations) / fs.fluid_steps : 0.0},
      {"coordination", last_stats_.coordination},
      {"unbalanced_force_ratio", e.unbalanced_force_ratio()},
      {"profile_dem_s", std::max(0.0, prof_step_ - fluid_s - drag_s)},
      {"profile_fluid_s", fluid_s},
      {"profile_drag_s", drag_s},
      {"profile_monitors_s", prof_monitor_},
      {"profile_output_s", prof_output_}};
  const auto shares = fines_by_layer(P.x, P.m, P.kind, s.container.lo().z, s.container.hi().z, run.layers,
                                     spec_.run.layers_top_down);
  for (const auto& l : shares) summary.push_back({fmt::format("layer_{}_fines_share", l.layer), l.share});
  write_json_atomically(out_ + "/summary.json", summary);
  fmt::print("{}: {} steps in {:.1f} s (DEM {:.1f} s, fluid {:.1f} s, drag {:.1f} s, monitors {:.1f} s, output "
             "{:.1f} s); m_e = {:.4g} of the fines ({} out), {:.4g} of the solids\n",
             s.simulation.name, out.steps, out.wall_time, std::max(0.0, prof_step_ - fluid_s - drag_s), fluid_s,
             drag_s, prof_monitor_, prof_output_, out.m_e_fines, eroded_fines_, out.m_e_total);
  if (run.plots && !opt_.plot_script.empty()) make_plots(opt_.plot_script, out_);
  fmt::print("{}: results in {}\n", s.simulation.name, out_);
  return out;
}

}  // namespace

SuffusionOutcome run_suffusion_scenario(const std::string& toml_text, const std::string& source,
                                        const std::string& out_dir, const SuffusionRunOptions& opt) {
  SuffusionRun r(toml_text, source, out_dir, opt);
  return r.run(nullptr);
}

struct Simulation::Impl {
  Impl(const std::string& text, const std::string& source, const std::string& out, const SuffusionRunOptions& opt)
      : run(text, source, out, opt), out_dir(out) {}
  SuffusionRun run;
  std::string out_dir;
  bool finished = false;
  SuffusionOutcome outcome;
};

Simulation::Simulation(const std::string& toml_text, const std::string& source, const std::string& out_dir,
                       const SuffusionRunOptions& opt)
    : impl_(std::make_unique<Impl>(toml_text, source, out_dir, opt)) {
  impl_->run.begin(nullptr);
}

Simulation::~Simulation() = default;

void Simulation::step(std::uint64_t n) {
  if (impl_->finished) throw std::logic_error("Simulation::step: the run is finished");
  for (std::uint64_t k = 0; k < n; ++k)
    if (!impl_->run.advance()) break;
}

void Simulation::run_until(double t) {
  if (impl_->finished) throw std::logic_error("Simulation::run_until: the run is finished");
  while (impl_->run.time() < t)
    if (!impl_->run.advance()) break;
}

void Simulation::run() {
  if (impl_->finished) throw std::logic_error("Simulation::run: the run is finished");
  while (impl_->run.model().dem_steps() < impl_->run.steps_total())
    if (!impl_->run.advance()) break;
}

SuffusionOutcome Simulation::finish() {
  if (!impl_->finished) {
    impl_->outcome = impl_->run.finish();
    impl_->finished = true;
  }
  return impl_->outcome;
}

bool Simulation::finished() const { return impl_->finished; }
double Simulation::time() const { return impl_->run.time(); }
std::uint64_t Simulation::steps() const { return impl_->run.model().dem_steps(); }
std::uint64_t Simulation::steps_total() const { return impl_->run.steps_total(); }
const DemEngine& Simulation::engine() const { return impl_->run.engine(); }
const CoupledModel& Simulation::model() const { return impl_->run.model(); }
void Simulation::set_gradient(double i) { impl_->run.set_gradient(i); }
double Simulation::gradient() const { return impl_->run.gradient(); }
const std::vector<std::string>& Simulation::monitor_names() { return SuffusionRun::monitor_names(); }
const std::vector<std::vector<double>>& Simulation::monitor_rows() const { return impl_->run.monitor_rows(); }
const std::vector<ErodedRecord>& Simulation::eroded() const { return impl_->run.eroded(); }
const std::string& Simulation::out_dir() const { return impl_->out_dir; }

SuffusionOutcome restart_suffusion_run(const std::string& checkpoint, const std::string& out_dir,
                                       const SuffusionRunOptions& opt) {
  BinaryReader in(checkpoint);
  in.begin_section("run.scenario");
  const std::string text = in.str();
  const std::string source = in.str();
  in.end_section();
  SuffusionRun r(text, source, out_dir, opt);
  return r.run(&in);
}

}  // namespace dfmdem
