#pragma once
// CoupledModel: one DEM engine and one Dynamic Fluid Mesh stepped together
// (docs/theory/coupling.md). The coarse particles are the mesh vertices; the fines are
// booked into the cells holding their centres.
//
// Every DEM step: drag on each fine from the interstitial velocity and
// porosity of its cell at the last fluid step (re-evaluated with the fine's
// current velocity), buoyancy on every particle, the stored pressure force
// on every coarse particle, then the DEM step itself.
// Every `fluid_every` DEM steps: rebuild the mesh (every `remesh_every`
// fluid steps, or when it is missing) or move it with the coarse particles,
// re-book the fines, solve the pressure, refresh cell velocities and the
// coarse pressure forces.
#include <cstdint>
#include <functional>
#include <vector>

#include "coupling/drag.hpp"
#include "dem/engine.hpp"
#include "fluid/boundary.hpp"
#include "fluid/dfm.hpp"

namespace dfmdem {

struct CouplingOptions {
  int fluid_every = 100;   // DEM steps per fluid step
  int remesh_every = 1;    // fluid steps per mesh rebuild (between: the mesh moves)
  DragModel drag = DragModel::DiFelice;
  FluidProperties fluid;   // rho_f, mu_f for drag and buoyancy
  bool buoyancy = true;
  // Pressure-gradient force -V grad p on the fines (part of the momentum
  // exchange of DragModel::Resistance; off in the thesis).
  bool fines_pressure_force = false;
};

struct FluidStepStats {
  std::uint64_t fluid_steps = 0, rebuilds = 0;
  fluid::StepResult last_solve;  // fluxes and mass balance of the last fluid step
  double re_max = 0;          // largest fine Reynolds number at the last DEM step [-]
  double re_mean = 0;         // mean fine Reynolds number at the last DEM step [-]
  // Fluid forces (buoyancy excluded) summed over the grains [N]: on the
  // coarse at the last fluid step (pressure + drag), on the fines at the last
  // DEM step (drag + pressure gradient).
  Vec3 force_coarse, force_fines;
  std::uint64_t flow_iterations = 0;  // Forchheimer solves summed over the fluid steps
  int flow_iterations_max = 0;        // ... the most in one fluid step
  double last_update_s = 0;   // wall time of the last fluid update [s]
  double fluid_wall_s = 0;    // total wall time in fluid updates [s]
  double drag_wall_s = 0;     // total wall time in the per-step fluid forces (drag, buoyancy) [s]
};

// Where the wall time of the fluid updates goes, summed over this process's
// updates [s] (not checkpointed: after a restart it counts from the restart).
// The mesh phases are DfmFluid's UpdateTimings; the pressure solve's split is
// the solver's (fluid::PressureSolver::total_times).
struct FluidProfile {
  double grains = 0;       // the grains' arrays in id order
  double triangulate = 0;  // Delaunay (or the moved-vertices test) and the cell order
  double geometry = 0;     // cell and face geometry, pressure transfer
  double fines = 0;        // locating and booking the fines
  double network = 0;      // porosity, permeability, conductances
  double solve = 0;        // pressure solve, all Forchheimer iterations
  double analyze = 0, assemble = 0, factorize = 0, linear = 0;  // ... of which
  double fields = 0;       // cell velocities, pressure gradients, coarse pressure forces
  double exchange = 0;     // drag = "resistance": the momentum exchange shared out
  double particles = 0;    // the per-grain terms handed to the DEM
};

class CoupledModel {
 public:
  CoupledModel(DemEngine& dem, fluid::DfmSetup setup, CouplingOptions opt);

  // Pressure boundary conditions used from the next fluid step on.
  void set_boundary(const fluid::BoundaryPressure& bc) { bc_ = bc; }
  // True when the next step() starts with a fluid step.
  bool fluid_due() const { return dem_steps_ % opt_.fluid_every == 0 && updated_at_ != dem_steps_; }
  // One DEM step, with a fluid step first when it is due.
  void step();
  void run(std::uint64_t dem_steps);
  // Fluid update now (mesh, fines, solve, velocities, coarse forces).
  void fluid_update(bool rebuild);
  // Before every rebuild the fluid's container is set to what this returns
  // (unset: the container stays as set up): the run's servo walls.
  void follow_container(std::function<fluid::Container()> f) { container_of_ = std::move(f); }

  const fluid::DfmFluid& fluid() const { return dfm_; }
  fluid::DfmFluid& fluid() { return dfm_; }
  const FluidStepStats& stats() const { return stats_; }
  FluidProfile profile() const;  // phases summed so far (with the solver's)
  const CouplingOptions& options() const { return opt_; }
  const fluid::BoundaryPressure& boundary() const { return bc_; }
  // Cell velocities of the last fluid step.
  const fluid::CellVelocities& cell_velocities() const { return cv_; }
  std::uint64_t dem_steps() const { return dem_steps_; }

  // Everything beyond the DEM engine and the fluid mesh that the next steps
  // depend on (for checkpoints): restore() on a model built from the same
  // scenario continues the same trajectory.
  struct State {
    std::uint64_t dem_steps = 0, updated_at = 0;
    FluidStepStats stats;
    fluid::BoundaryPressure bc;
    std::vector<Vec3> u_by_id, fp_by_id;
    std::vector<double> phi_by_id;
    std::vector<double> a_by_id, b_by_id;  // DragModel::Resistance coefficients of the fines
  };
  State state() const;
  void restore(const State& s);
  // Fluid state seen by particle `id` at the last fluid step (fines: their
  // cell's interstitial velocity and porosity; coarse: the pressure force).
  Vec3 cell_velocity_of(std::int64_t id) const { return u_by_id_.at(id); }
  double porosity_of(std::int64_t id) const { return phi_by_id_.at(id); }
  Vec3 pressure_force_of(std::int64_t id) const { return fp_by_id_.at(id); }

 private:
  // The grains of a fluid update in id order (coupled.cpp).
  struct Grains {
    std::vector<std::pair<std::int64_t, std::uint32_t>> coarse, fines;  // (id, slot)
    std::vector<Vec3> vx, fx;                                           // positions [m]
    std::vector<double> vr, fr;                                         // radii [m]
  };
  // Per cell: the grains' share of its solid surface (all, coarse), the
  // coefficient of their velocity-dependent part and the held rest.
  struct CellExchange {
    std::vector<double> share, share_coarse, kappa;
    std::vector<Vec3> rest;
  };
  static Grains grains_in_id_order(const ParticleStore& P);
  CellExchange cell_exchange(const Grains& g, const fluid::DfmFluid::Resistance& res,
                             const std::vector<Vec3>& D) const;
  // drag = "resistance": the cells' exchange shared out to the grains
  // (a_by_id_, b_by_id_, u_by_id_ of the coarse, fine_rest_, fine_u_; fp
  // gains the coarse grains' held parts).
  void share_exchange(const Grains& g, const fluid::DfmFluid::Resistance& res, const std::vector<Vec3>& grad,
                      const std::vector<Vec3>& by_cell, std::vector<Vec3>& fp);
  void apply_fluid_forces();
  void refresh_particle_terms();  // per-id constant forces and drag coefficients
  void map_slots();               // slots of the fines and per-slot base forces after a re-sort or removal

  DemEngine& dem_;
  fluid::DfmFluid dfm_;
  std::function<fluid::Container()> container_of_;
  CouplingOptions opt_;
  fluid::BoundaryPressure bc_;
  std::uint64_t dem_steps_ = 0;
  std::uint64_t updated_at_ = ~std::uint64_t{0};  // dem_steps_ of the last fluid update
  FluidStepStats stats_;
  FluidProfile profile_;  // the solver's split is added by profile()
  // Per stable particle id (sized to next_id()).
  // fp_by_id_: the fluid force held for a fluid step, buoyancy excluded: on
  // a coarse particle pressure (+ drag), on a fine the pressure gradient force.
  std::vector<Vec3> u_by_id_, fp_by_id_;
  std::vector<double> phi_by_id_;
  std::vector<double> a_by_id_, b_by_id_;  // resistance drag of the fines: a [kg/s], b [s/m]
  std::vector<Vec3> fine_rest_;            // scratch: velocity-independent part of a fine's exchange [N]
  std::vector<Vec3> fine_u_;               // scratch: water velocity of a fine spread over cells (resistance) [m/s]
  // Derived from the above at each fluid step: buoyancy + pressure force,
  // drag coefficients of the fines (k = 0: no cell, no drag).
  std::vector<Vec3> f_base_by_id_;
  // The fines as arrays for the vectorised drag (DragBatch): id, current
  // slot, coefficients, cell velocity; scratch for w and the forces.
  struct FineArrays {
    std::vector<std::int64_t> id;
    std::vector<std::uint32_t> slot;
    std::vector<double> k, c0, coef, ln_phi, phi_37, s_max, ux, uy, uz, a, b;
    std::vector<double> wx, wy, wz, fx, fy, fz, re;
    std::vector<std::uint8_t> coarse;  // 1: a coarse grain's resistance (drag = "resistance")
  } fines_;
  Vec3 coarse_held_sum_;           // held fluid force on the mapped coarse grains [N]
  std::vector<Vec3> f_base_slot_;  // f_base_by_id_ in slot order
  Vec3 fines_pressure_sum_;        // pressure-gradient force on the mapped fines [N]
  std::uint64_t mapped_permutations_ = ~std::uint64_t{0};
  std::size_t mapped_size_ = 0;
  fluid::CellVelocities cv_;
};

}  // namespace dfmdem
