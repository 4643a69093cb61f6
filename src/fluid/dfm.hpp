#pragma once
// DfmFluid: one Dynamic Fluid Mesh and its hydraulic state, the sequence of
// a coupled run's fluid step (docs/theory/coupling.md §8) in one place:
// (re)build or move the mesh, locate the fines, porosity, permeability,
// conductances, pressure solve, velocities and coarse pressure forces. Works
// on plain arrays; no DEM type is seen here.
#include <functional>
#include <memory>
#include <vector>

#include "fluid/geometry.hpp"
#include "fluid/medium.hpp"
#include "fluid/network.hpp"
#include "fluid/options.hpp"
#include "fluid/remesh.hpp"
#include "fluid/solver.hpp"
#include "fluid/velocity.hpp"

namespace dfmdem::fluid {

struct DfmSetup {
  Container container;
  FluidOptions options;
  VirtualVertexOptions virtuals;  // 0: derived from the mean vertex radius
};

struct UpdateTimings {  // wall seconds of the last update, by stage
  double triangulate = 0, geometry = 0, fines = 0, network = 0, solve = 0;
  double total() const { return triangulate + geometry + fines + network + solve; }
};

// What a checkpoint keeps of a DfmFluid: the inputs that rebuild the same
// mesh and medium (the last rebuild's, then the last move's if it moved
// since), the hydraulic state on top of them and the pressure solver's state
// (pattern and factorized values), so that the restored object continues
// bitwise like the running one without any action of the latter.
struct DfmState {
  std::vector<Vec3> rebuild_vx, rebuild_fx;  // last rebuild(vx, vr, fx, fr) [m]
  std::vector<double> rebuild_vr, rebuild_fr;
  bool moved = false;  // move() called since the last rebuild
  std::vector<Vec3> move_vx, move_fx;  // last move(vx, fx, fr) [m]
  std::vector<double> move_fr;
  std::vector<int> move_hints;   // fine cells the last move's walks started from
  std::vector<int> fine_cells;   // fine cells after it (checked on restore)
  int cells = 0;                 // cell count (checked on restore)
  // The cell order of the mesh when it is not the fresh triangulation's of
  // the rebuild inputs (a rebuild that found the topology unchanged kept the
  // older order): cells and neighbours, installed on restore. Empty: fresh.
  std::vector<std::array<int, 4>> kept_cells, kept_neighbour;
  // The cells the last rebuild's fines booking walked from (a kept order: the
  // fines' cells of the step before; a transfer: the new cells of their old
  // cells' centroids). Empty: booked from scratch.
  std::vector<int> kept_hints;
  int rebuilds_kept = 0;  // the counter rebuilds_kept()
  std::vector<double> p;                         // cell pressures [Pa]
  std::vector<double> vp_previous, vc_previous;  // pore volumes at the last solve [m^3]
  // Forchheimer: the conductances the last solve used (the network's g, bg;
  // empty for a Darcy network) [m^3/(Pa s)].
  std::vector<double> g_solved, bg_solved;
  TransferReport transfer;
  // The pressure solver. When its pattern is the network's (the usual case)
  // solver.face_a/face_b are left empty and solver_pattern_is_network is set:
  // restore() takes them from the replayed network.
  SolverState solver;
  bool solver_pattern_is_network = false;
};

class DfmFluid {
 public:
  explicit DfmFluid(DfmSetup setup);

  // Triangulates the vertex spheres (x [m], r [m]) plus the virtual boundary
  // vertices and books the fines (x [m], r [m]); when a mesh existed, its
  // pressure is transferred to the new cells (last_transfer() reports the
  // mass change). Mesh vertex i < mesh().particle_vertices is vx[i]; fine
  // hints are reset (pass the fines in the same order in later move calls).
  // When the new triangulation has the current cells (same vertices, same
  // vertex sets), the current cell order, pressures and fine hints are kept
  // instead (rebuilds_kept()), which the pressure solver sees as a moved mesh.
  void rebuild(const std::vector<Vec3>& vx, const std::vector<double>& vr, const std::vector<Vec3>& fx,
               const std::vector<double>& fr);
  // Moves the particle vertices (same topology) and re-books the fines.
  void move(const std::vector<Vec3>& vx, const std::vector<Vec3>& fx, const std::vector<double>& fr);

  // One fluid step of dt [s] with the scheme of the options (Steady ignores dt).
  StepResult solve(const BoundaryPressure& bc, double dt);

  CellVelocities velocities(const BoundaryPressure& bc) const;
  std::vector<Vec3> coarse_forces(const BoundaryPressure& bc) const;  // per mesh vertex [N]
  // The same with the cell gradients given (cell_gradients(bc); unused by the
  // plain force); by_cell: see fluid::pressure_forces.
  std::vector<Vec3> coarse_forces(const BoundaryPressure& bc, const std::vector<Vec3>& grad,
                                  std::vector<Vec3>* by_cell = nullptr) const;
  // Least-squares pressure gradient of every cell [Pa/m] (fluid/forces.hpp).
  std::vector<Vec3> cell_gradients(const BoundaryPressure& bc) const;

  // The flow resistance of each cell as the pressure solve sees it, for the
  // momentum exchange with the grains (docs/theory/coupling.md): the force
  // of the water on the cell's solids at a relative interstitial velocity w
  // is linear (1 + inertial |w|) w, shared among them by wetted surface.
  struct Resistance {
    std::vector<double> linear;    // phi^2 V mu / K [kg/s]
    std::vector<double> inertial;  // B K phi / mu (0 for the Darcy law) [s/m]
    std::vector<double> surface;   // wetted solid surface: coarse sectors + fines [m^2]
  };
  Resistance resistance() const;
  // The force of the water on the solids of each cell beyond the pressure
  // force on their surfaces [N]: the drop of pressure over the cell's half of
  // every face path (the network's own series split: mu/K + B |q| of each
  // half) times the face area along its normal, summed over the cell's faces,
  // minus the pressure force on the cell's solids (coarse_by_cell, from
  // fluid::pressure_forces, and -V_fines grad p). Summed over the mesh the
  // first part is exactly the boundary pressure force (dp A along the flow
  // between vertical walls), so grains that take these forces (plus their
  // pressure forces) receive what the water loses (docs/theory/coupling.md).
  std::vector<Vec3> drag_exchange(const BoundaryPressure& bc, const std::vector<Vec3>& grad,
                                  const std::vector<Vec3>& coarse_by_cell) const;

  const TetMesh& mesh() const { return mesh_; }
  // Rebuilds so far that found the Delaunay topology unchanged and kept the
  // cell order (the pressure solver then keeps its analysis and factor).
  int rebuilds_kept() const { return rebuilds_kept_; }
  // Kept rebuilds found by moving the last triangulation's vertices (no new
  // triangulation) in this object's life.
  int rebuilds_untriangulated() const { return rebuilds_untriangulated_; }
  const CellGeometry& cells() const { return cells_; }
  const FaceGeometry& faces() const { return faces_; }
  const Medium& medium() const { return medium_; }
  const FlowNetwork& network() const { return net_; }
  const FinesBooking& fines() const { return fines_; }
  // Cell of each fine (index as passed to rebuild/move), for drag lookups.
  const std::vector<int>& fine_cells() const { return fine_hint_; }
  const std::vector<double>& pressure() const { return p_; }
  std::vector<double>& pressure() { return p_; }
  const TransferReport& last_transfer() const { return transfer_; }
  const UpdateTimings& timings() const { return timings_; }
  PressureSolver& solver() { return solver_; }
  const PressureSolver& solver() const { return solver_; }
  const DfmSetup& setup() const { return setup_; }
  // The container of the next rebuild on (its virtual boundary vertices and
  // boundary faces): walls that move, such as a servo-controlled platen and
  // mantle, take the fluid's boundary with them. The current mesh keeps the
  // container it was built with until then.
  void set_container(const Container& c) { setup_.container = c; }

  // Checkpoints. export_state() is valid after the first rebuild and changes
  // nothing. restore() replays that rebuild (and move) on this object, which
  // must have the exporter's setup, then sets the hydraulic state and the
  // pressure solver's (one symbolic analysis and numeric factorization of the
  // exporter's factorized matrix); later updates and solves are bitwise the
  // exporter's. Throws std::runtime_error if the replayed mesh differs (cell
  // count, fine cells) or the solver state does not fit (backend, pattern).
  DfmState export_state() const;
  void restore(const DfmState& s);
  // Drops the solver's symbolic analysis and factor (the next solve redoes
  // both); not needed for checkpoints.
  void reset_solver();

 private:
  // solve_once with the network's conductances; for Forchheimer faces,
  // Newton iterations on the face fluxes until they obey the face law
  // (FluidOptions::forchheimer_tolerance).
  // solve_once(p, source): one linear solve from warm start p (the result),
  // source a per-cell outflow added to the balance [m^3/s] (null: none).
  using SolveOnce = std::function<StepResult(std::vector<double>&, const std::vector<double>*)>;
  StepResult nonlinear_solve(const BoundaryPressure& bc, const SolveOnce& solve_once);
  // new_topology: cell arrays changed (network built anew; the fines are
  // located from scratch unless keep_hints: walks from fine_hint_, valid for
  // a kept cell order). pores_only: cell geometry, fines and medium only (the
  // faces and the network are left as they were). reuse: an earlier booking
  // of the same fines the new one may take parts from (book_fines).
  void refresh_medium(const std::vector<Vec3>& fx, const std::vector<double>& fr, bool new_topology,
                      bool keep_hints = false, bool pores_only = false, const BookingReuse* reuse = nullptr);
  // True when `fresh` has the vertices of mesh_ (same particles, in order) and
  // the same cells, each positively oriented in mesh_'s vertex order at
  // fresh's positions.
  bool same_topology(const TetMesh& fresh) const;
  // Takes fresh's vertex positions and radii into mesh_, keeping its cells,
  // neighbours and their order; rebuilds the faces.
  void keep_topology(TetMesh&& fresh);

  DfmSetup setup_;
  TetMesh mesh_;
  CellGeometry cells_;
  FaceGeometry faces_;
  FinesBooking fines_;
  Medium medium_;
  FlowNetwork net_;
  std::vector<double> p_;
  std::vector<double> vp_previous_;  // pore volumes at the last solve (dV_p/dt)
  std::vector<double> vc_previous_;  // the same without the fines (fines_in_storage_change = false)
  std::vector<double> coarse_pore_volume() const;  // max(V_tet - V_coarse, porosity_min V_tet)
  std::vector<int> fine_hint_;
  PressureSolver solver_;
  TransferReport transfer_;
  UpdateTimings timings_;
  // Inputs of the last rebuild and move (for checkpoints).
  DfmState inputs_;
  bool order_kept_ = false;  // mesh_'s cell order is not the last rebuild's fresh one
  int rebuilds_kept_ = 0;
  int rebuilds_untriangulated_ = 0;  // kept rebuilds decided without CGAL (not checkpointed)
  DelaunayCache delaunay_;  // the last triangulation, for the moved-vertices test
};

}  // namespace dfmdem::fluid
