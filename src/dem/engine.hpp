#pragma once
// DemEngine: the DEM time loop (docs/theory/dem.md). Owns the particles, materials and
// walls, keeps the Verlet lists with their tangential-spring history, and
// advances everything by one semi-implicit (leapfrog) step at a time.
//
//   DemEngine e;
//   e.materials = {...}; e.particles.add(...); e.walls = make_box(...);
//   e.settings.dt = 1e-7; e.prepare();   // contact table, damping, dt check
//   e.run(1000);
//
// Threads: settings.threads OpenMP threads. A run is bitwise reproducible for
// a given thread count; different thread counts sum forces in a different
// order and agree to round-off only.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/material.hpp"
#include "dem/neighbor.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dfmdem {

struct DemSettings {
  double dt = 0.0;              // time step [s]; 0: automatic (0.1 x dt_crit)
  Vec3 gravity{0, 0, -9.81};    // [m/s^2]
  double skin = 6.5e-5;         // Verlet distance [m]; 0: 20 % of the smallest radius
  int threads = 1;              // OpenMP threads
  double damping_fraction = 0;  // zeta_g: global damping as a fraction of optimal [-]
  // The scenario's choice (`[dem] damping_form = "contacts"`): a front end
  // turns zeta_g into contact dashpots before prepare() (use_contact_damping
  // below). Not read by the engine itself.
  bool damping_on_contacts = false;
  double model_volume = 0;      // V in eta_opt [m^3]; 0: bounding box of the particles
  int sort_every = 8;           // spatially re-sort particles every N list builds (0: never)
};

// `[dem] damping_form = "contacts"` (docs/theory/dem.md "Damping"): global
// viscous damping acts on the absolute velocity, so in water it adds to the
// drag (S3's fines fell at 0.10 m/s against a terminal speed of 0.29 m/s).
// This turns the engine's global damping fraction zeta_g into a normal
// contact dashpot of damping ratio zeta_g on every material (restitution
// exp(-pi zeta / sqrt(1 - zeta^2)), unless the material's own restitution
// damps more) and switches global damping off. Call before prepare();
// returns the dashpot ratio used (0: none).
class DemEngine;
double use_contact_damping(DemEngine& e);

// Stability limit of the time step (docs/theory/dem.md "Integration and time
// step"): min over pairs of particle classes (material x kind) and class-wall
// pairs of 2 sqrt(m_light / k_n), reduced for a normal dashpot. `pair` names the limiting pair.
struct TimeStepLimit {
  double dt_crit = 0;  // [s]
  std::string pair;
};

// dt_crit is the limit of one grain on one contact. Grains whose neighbours
// move against them have stiffer modes: a chain goes unstable at 0.43
// dt_crit with restitution 0.2 (TimeStep.ChainIsUnstableBelowTheOneContactLimit),
// a 3-D packing lower; the embedded default at 0.49 dt_crit blew up within 5 us under
// 100 kPa (docs/theory/dem.md "Integration and time step"). Above this
// share a run warns.
inline constexpr double kTimeStepWarnShare = 0.3;
// The warning line (empty below kTimeStepWarnShare).
std::string time_step_warning(double dt, const TimeStepLimit& lim);

// One touching contact, as seen by analysis code (forces as stored after the
// last step; geometry at the current positions).
struct ContactView {
  std::uint32_t i;  // particle index
  std::int64_t j;   // partner particle index, or -1 - wall index for a wall
  Vec3 n;           // unit normal from i towards the partner
  double delta;     // overlap [m]
  double fn;        // normal force magnitude, compression positive [N]
  Vec3 ft;          // tangential force on the partner [N]
  const ContactParams* params;
};

// Tangential-spring history of one touching (or bonded) list entry, keyed by
// stable ids so that it can leave the engine (checkpoints) and come back.
struct ContactHistory {
  std::int64_t id = 0;     // particle id of the list row
  std::int64_t other = 0;  // partner particle id (pairs) or wall index (walls)
  Vec3 ft;                 // tangential spring as stored: force on the partner [N]
  std::uint8_t state = 0;  // kTouching | kBonded (dem/contact_law.hpp)
  std::uint8_t feature = 0;  // walls: the contact feature (walls.hpp)
};

// Everything DemEngine::restart_state() captures (see there). Pair and wall
// lists index particle slots of the last list build, whose ids build_ids holds.
struct DemRestartState {
  double time = 0;
  std::uint64_t steps = 0, list_builds = 0;
  bool needs_rebuild = true;
  PairList pairs;                     // half Verlet list (CSR over build-time slots)
  std::vector<Vec3> ft;               // tangential spring per pair entry
  std::vector<std::uint8_t> state;    // kTouching | kBonded per pair entry
  std::vector<std::uint32_t> wall_i;  // wall candidate list, sorted by particle slot
  std::vector<std::uint16_t> wall_w;
  std::vector<std::uint8_t> wall_f;   // contact feature of the wall (walls.hpp), consecutive 0.. per (particle, wall)
  std::vector<Vec3> wall_ft;
  std::vector<std::uint8_t> wall_state;
  std::vector<std::int64_t> build_ids;  // particle id per slot at the last build
  std::vector<double> r_build;          // radii at the last build
  std::vector<Wall> walls_build;        // walls at the last build (rebuild trigger)
  double max_disp = 0;                  // displacement bound since the last build [m]
  double list_extra = 0;                // pair-list reach beyond contact [m]
};

// Makes `threads` the default team size of every OpenMP region of the process
// without one of its own (Eigen's sparse-dense products, an OpenMP BLAS), so
// that a run asked for N threads uses N throughout, not the machine's core
// count. The engine's own regions name their team size.
void set_process_threads(int threads);

class DemEngine {
 public:
  ParticleStore particles;
  std::vector<Material> materials;
  std::vector<Wall> walls;
  DemSettings settings;

  // Builds the contact table from `materials`, the damping coefficients, and
  // checks/sets the time step. Throws std::invalid_argument with a message
  // naming the limiting pair if settings.dt exceeds the stability limit.
  void prepare();
  // The per-pair contact parameters; editable after prepare() (e.g. the
  // benchmark's "same stiffness everywhere" rule). Call refresh_time_step()
  // after changing stiffnesses.
  ContactTable& contact_table() { return table_; }
  const ContactTable& contact_table() const { return table_; }
  void refresh_time_step();
  bool prepared() const { return prepared_; }
  TimeStepLimit time_step_limit() const;

  void step();
  void run(std::uint64_t nsteps);
  // Creates cohesive bonds on every currently touching pair whose materials
  // have cohesion (call after prepare(), once the specimen is assembled).
  std::size_t bond_touching_contacts();

  // Call after adding, removing, resizing or moving particles by hand.
  void invalidate_neighbors() { needs_rebuild_ = true; }
  void remove_particle(std::size_t i);
  // Multiplies every radius (only_kind >= 0: of that Kind only) by `factor`
  // (mass and inertia follow, density kept). A growth counts like motion
  // towards the neighbour-list trigger, so the Verlet list stays valid without
  // a rebuild per call (specimen generation by radius growth).
  void scale_radii(double factor, int only_kind = -1);

  double time() const { return time_; }
  void set_time(double t) { time_ = t; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t list_builds() const { return builds_; }
  std::size_t list_pairs() const { return pairs_.pairs(); }
  std::size_t wall_list_entries() const { return wl_i_.size(); }
  double dt() const { return settings.dt; }

  // The tangential-spring history of every list entry with a non-zero state,
  // in list order (pairs: row particle id, partner id; walls: particle id,
  // wall index). Analysis and tests; checkpoints use restart_state().
  std::vector<ContactHistory> pair_history() const;
  std::vector<ContactHistory> wall_history() const;
  // Checkpoints: the engine's bookkeeping beyond particles, walls and
  // settings (counters, neighbour lists with their history, the rebuild
  // trigger's reference state), exactly as it is, stale lists included.
  DemRestartState restart_state() const;
  // Restart: on a prepared engine whose particles, walls and settings hold the
  // checkpoint's state, installs `s` as it was taken; the next steps are those
  // of the engine that took it (a rebuild exactly when that one would have
  // rebuilt). The per-thread row partition is recomputed for this engine's
  // settings.threads (bitwise continuation needs the same thread count).
  // Throws std::invalid_argument if `s` is inconsistent with itself, the
  // particles (ids not below next_id) or the walls (count, kinds),
  // std::logic_error if not prepared.
  void restore(DemRestartState s);

  // Analysis over touching contacts (pairs and walls).
  // Rebuilds the neighbour lists now (history carried) when particles or
  // walls were added or removed since they were built, so that
  // for_each_contact sees every contact; the next step would do the same.
  void refresh_lists();
  // The contacts at the current positions: every listed pair or wall entry
  // that overlaps, or holds an intact bond; nothing while the lists are stale
  // (see refresh_lists).
  void for_each_contact(const std::function<void(const ContactView&)>& f) const;
  std::size_t pair_contacts() const;
  std::size_t wall_contacts() const;
  double kinetic_energy() const;  // translational + rotational [J]
  // For each wall with wanted[w] != 0: the mean speed towards it of the
  // grains touching it now, each weighted by its contact's k_n + c_n / dt
  // (the servo's stiffness, dem/servo.hpp) [m/s]; 0 without contacts and for
  // the walls not wanted. A wall moving at this speed keeps its contact
  // forces: the servo's feed-forward. One pass over the wall list for all of
  // them.
  std::vector<double> wall_contact_speeds(const std::vector<std::uint8_t>& wanted) const;
  // Mean |net force| on free particles over mean |contact force| [-]. With
  // buoyant_density > 0 each particle's weight is reduced by that of the
  // fluid it displaces (Archimedes), for a specimen that settled in water.
  double unbalanced_force_ratio(double buoyant_density = 0) const;

 private:
  void rebuild();
  void partition_rows();
  // Force on a particle another thread owns, applied after the barrier.
  struct DeferredForce {
    std::uint32_t j;
    Vec3 f, t;
  };
  void forces_and_motion();
  template <bool kDashpot, bool kDefer>
  void pair_kernel(std::size_t lo, std::size_t hi, std::vector<DeferredForce>* deferred);
  void hand_over_plate_spring(std::size_t e, const Vec3& x);
  void wall_kernel(std::size_t lo, std::size_t hi, Vec3* wall_force, std::size_t* wall_contacts, double* wall_normal,
                   double* wall_stiff);
  void sum_wall_forces();

  ContactTable table_;
  bool prepared_ = false;
  bool needs_rebuild_ = true;
  double time_ = 0;
  std::uint64_t steps_ = 0, builds_ = 0;

  // Pair list and history aligned with it.
  PairList pairs_;
  std::vector<Vec3> ft_;
  std::vector<std::uint8_t> state_;
  // Wall candidate list: (particle, wall) entries and their history.
  std::vector<std::uint32_t> wl_i_;
  std::vector<std::uint16_t> wl_w_;
  std::vector<std::uint8_t> wl_f_;  // feature of the wall; a plate's five rows are consecutive
  std::vector<Vec3> wft_;
  std::vector<std::uint8_t> wstate_;
  // State at the last list build.
  std::vector<std::int64_t> build_ids_;
  std::vector<double> r_build_;
  std::vector<Wall> walls_build_;
  double max_disp_ = 0;  // bound on the largest displacement since the last build [m]
  double list_extra_ = 0;
  // Threading: the particles (rows) each thread owns, its wall entries, the
  // forces it defers to other owners, its wall-force sums.
  std::vector<std::size_t> row_lo_, wall_lo_;
  std::vector<std::vector<DeferredForce>> deferred_;
  std::vector<std::vector<Vec3>> wall_force_buf_;
  std::vector<std::vector<std::size_t>> wall_count_buf_;
  std::vector<std::vector<double>> wall_normal_buf_;  // per thread: normal force sums per wall [N]
  std::vector<std::vector<double>> wall_stiff_buf_;   // per thread: contact stiffness sums per wall [N/m]
};

}  // namespace dfmdem
