#include "sim/specimen_generate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "fluid/options.hpp"
#include "core/packing.hpp"
#include "dem/servo.hpp"
#include "specimen/grading.hpp"
#include "sim/monitors.hpp"
#include "sim/stop_signal.hpp"
#include "specimen/force_biased.hpp"
#include "specimen/placement.hpp"
#include "sim/specimen_landing.hpp"
#include "sim/specimen_report.hpp"

namespace dfmdem {

SpecimenMaterials specimen_materials(const SpecimenScenario& sc) {
  SpecimenMaterials out;
  double d_wall = 0;
  for (std::size_t c = 0; c < sc.grading.classes.size(); ++c) {
    const GradingClass& k = sc.grading.classes[c];
    const double d = class_mean_diameter(k);
    d_wall = std::max(d_wall, d);
    Material m = sc.materials.at(k.material).resolve(d);
    m.name = fmt::format("{} (class {}, {})", m.name, c + 1, kind_name(k.kind));
    out.materials.push_back(m);
  }
  Material w = sc.materials.at(sc.specimen.wall_material).resolve(d_wall);
  w.name = fmt::format("{} (walls)", w.name);
  out.wall = static_cast<std::uint16_t>(out.materials.size());
  out.materials.push_back(w);
  return out;
}

namespace {

constexpr double kVolumeFactor = 4.0 / 3.0 * std::numbers::pi;
constexpr double kDtFactor = 0.25;  // generation step: this share of the stability limit
constexpr double kFullSize = 0.999;  // a growth jammed above this radius scale completes
constexpr double kFinesPlacedScale = 0.8;  // skeleton-first: fines placed at this share of their radius
constexpr double kForceBiasedHandover = 0.99;  // force-biased: the DEM growth takes over at this radius scale
constexpr double kMaxRestShrink = 0.01;        // rest stage: the radii shrink by at most 1 %
constexpr double kRestLoadTolerance = 0.03;    // rest stage: the walls carry the buoyant weight within 3 %

class Generator {
 public:
  Generator(const SpecimenScenario& sc, const ProgressFn& progress)
      : sc_(sc), sp_(sc.specimen), progress_(progress), mats_(specimen_materials(sc)),
        t0_(std::chrono::steady_clock::now()) {}

  Specimen run();

 private:
  using Clock = std::chrono::steady_clock;
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  void say(const std::string& line) {
    if (progress_) progress_(line);
  }
  void maybe_progress(const std::string& phase, const std::string& detail) {
    if (!progress_lines() || sp_.progress_s <= 0 || elapsed() - last_progress_ < sp_.progress_s) return;
    last_progress_ = elapsed();
    say(fmt::format("specimen: {} step {} ({:.0f} s): {}", phase, steps_, elapsed(), detail));
  }
  void step(std::uint64_t n) {
    if (const int sig = stop_signal(); sig != 0) throw SpecimenStopped(sig);
    e_.run(n);
    steps_ += n;
    if (steps_ - st_.steps_consolidation > sp_.max_steps)  // the consolidation has its own budget
      throw std::runtime_error(fmt::format(
          "specimen generation used its step budget ([specimen] max_steps = {}) without finishing; "
          "raise max_steps or grow_rate", sp_.max_steps));
  }

  std::vector<PackingRecord> sample_records(double porosity);
  void build_engine(const std::vector<PackingRecord>& recs, double scale, bool scaled_masses);
  void set_materials(double friction_override, bool generation_dashpot);
  void prepare_generation(double zeta);
  void set_damping(double zeta);
  double grow(int kind, double rate, std::uint64_t window = 20000);  // returns the radius scale reached (1: done)
  double porosity_now(int kind) const;
  void grow_attempt(double n0);
  double settle_overlaps();
  double pack_skeleton_force_biased(std::vector<PackingRecord>& coarse);
  // skeleton-first and force-biased: the coarse skeleton forms alone, the
  // fines are placed in its pores afterwards.
  bool skeleton_first() const {
    return sp_.grow_order == SpecimenSpec::GrowOrder::SkeletonFirst ||
           sp_.grow_order == SpecimenSpec::GrowOrder::ForceBiased;
  }
  void insert_fines(std::vector<PackingRecord> fines);
  // Steps until the unbalanced force ratio is below the limit for three
  // checks, at least min_steps, at most max_steps (0: no limit).
  void relax(const std::string& phase, std::uint64_t min_steps, bool quenched = false, std::uint64_t max_steps = 0);
  // returns the free particles without contact; free_fall: those carry no damping
  std::size_t set_damping_touching(double zeta, bool free_fall = kFreeFall);
  std::vector<std::uint8_t> touching() const;  // by particle: 1 if it touches a particle or wall
  void quench();
  static constexpr std::uint64_t kQuench = 20;
  static constexpr std::uint64_t kRelandChecks = 10;  // rest stage: loose fines land again every 10 checks
  static constexpr bool kFreeFall = false;  // no global damping on particles without contact
  std::string balance_breakdown() const;
  void to_true_masses();
  void settle_at_rest();
  void consolidate();
  // Buoyancy of the scenario's water (none in a dry scenario) on every
  // particle at its current radius, as the external force; the balance is
  // then judged with it (GenerationStats::balance_fluid_density).
  void apply_buoyancy();
  std::vector<double> z_lowest_;  // rest stage: lowest centre height of a landing, by id [m]
  std::optional<Material> plate_material_;  // set by settle_at_rest when the plate replaced the base
  void finish_engine();
  void use_run_contact_law(bool dashpots);
  Specimen grow_method();
  Specimen deposit_method();
  Specimen file_method();
  Specimen result();

  const SpecimenScenario& sc_;
  const SpecimenSpec& sp_;
  const ProgressFn& progress_;
  SpecimenMaterials mats_;
  Clock::time_point t0_;
  double last_progress_ = 0;
  DemEngine e_;
  GenerationStats st_;
  std::uint64_t steps_ = 0;
  std::vector<double> r_true_;      // true radius by particle id [m]
  std::vector<double> rho_true_;    // true density by material [kg/m^3]
  std::vector<double> rho_factor_;  // inertial density factor by material [-]
};

std::vector<PackingRecord> Generator::sample_records(double porosity) {
  const double vs = (1.0 - porosity) * sc_.container.volume();
  const auto parts = sample_particles(sc_.grading, vs, sc_.simulation.seed);
  std::vector<PackingRecord> recs;
  recs.reserve(parts.size());
  for (const auto& p : parts) {
    PackingRecord r;
    r.r = 0.5 * p.d;
    r.kind = sc_.grading.classes[p.cls].kind;
    r.has_kind = true;
    r.material = p.cls;
    recs.push_back(r);
  }
  if (recs.empty()) throw std::runtime_error("the grading and porosity give no particles");
  return recs;
}

// Density factors: each class's m/k (smallest particle) raised to the largest one.
void Generator::build_engine(const std::vector<PackingRecord>& recs, double scale, bool scaled_masses) {
  const std::size_t nm = mats_.materials.size();
  rho_true_.assign(nm, 0);
  rho_factor_.assign(nm, 1.0);
  std::vector<double> rmin(nm, 1e300);
  for (const auto& r : recs) rmin[r.material] = std::min(rmin[r.material], r.r);
  double q_ref = 0;
  for (std::size_t m = 0; m < nm; ++m) {
    rho_true_[m] = mats_.materials[m].density;
    if (rmin[m] < 1e300) q_ref = std::max(q_ref, rho_true_[m] * kVolumeFactor * std::pow(rmin[m], 3) / mats_.materials[m].kn);
  }
  if (scaled_masses)
    for (std::size_t m = 0; m + 1 < nm; ++m)
      if (rmin[m] < 1e300)
        rho_factor_[m] = std::max(1.0, q_ref / (rho_true_[m] * kVolumeFactor * std::pow(rmin[m], 3) / mats_.materials[m].kn));
  e_ = DemEngine{};
  e_.materials = mats_.materials;
  e_.walls = sc_.container.walls(mats_.wall);
  r_true_.clear();
  double rmin_all = 1e300;
  for (const auto& r : recs) {
    e_.particles.add(r.x, r.r * scale, rho_true_[r.material] * rho_factor_[r.material], r.material, r.kind);
    r_true_.push_back(r.r);
    rmin_all = std::min(rmin_all, r.r);
  }
  e_.settings = sc_.dem;
  e_.settings.threads = sc_.simulation.threads;
  e_.settings.gravity = {0, 0, 0};
  if (e_.settings.skin <= 0) e_.settings.skin = 0.2 * rmin_all;
}

void Generator::set_materials(double friction_override, bool generation_dashpot) {
  for (std::size_t m = 0; m < e_.materials.size(); ++m) {
    e_.materials[m] = mats_.materials[m];
    if (friction_override >= 0) e_.materials[m].friction = friction_override;
    if (generation_dashpot) e_.materials[m].restitution = std::min(e_.materials[m].restitution, sp_.restitution);
  }
}

void Generator::set_damping(double zeta) {
  auto& P = e_.particles;
  for (std::size_t i = 0; i < P.size(); ++i)
    P.eta[i] = 2.0 * zeta * std::sqrt(P.m[i] * e_.materials[P.mat[i]].kn);
}

// Global damping zeta on the particles that touch something; none on those
// without any contact, which fall freely (the contact dashpot damps their
// landing). A viscous drag on a free particle only sets a terminal velocity:
// for a 0.8 mm fine at 0.5 % of its contact's critical damping that is
// g sqrt(m/kn) / (2 zeta) ~ 0.4 mm/s, so a fine floating in a pore after the
// growth would need ~1 s (5e6 steps) to sink 0.4 mm onto the coarse.
std::vector<std::uint8_t> Generator::touching() const {
  std::vector<std::uint8_t> t(e_.particles.size(), 0);
  e_.for_each_contact([&](const ContactView& c) {
    t[c.i] = 1;
    if (c.j >= 0) t[static_cast<std::size_t>(c.j)] = 1;
  });
  return t;
}

std::size_t Generator::set_damping_touching(double zeta, bool free_fall) {
  auto& P = e_.particles;
  const std::vector<std::uint8_t> touching = this->touching();
  std::size_t loose = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.eta[i] = (touching[i] || !free_fall) ? 2.0 * zeta * std::sqrt(P.m[i] * e_.materials[P.mat[i]].kn) : 0.0;
    if (!touching[i] && P.inv_m[i] != 0) ++loose;
  }
  return loose;
}

// Per-particle quench: a particle moving against its net force (contact
// forces plus weight) has passed the bottom of its potential well; its
// velocity (spin: against its torque) is set to zero. Oscillations about the
// rest position lose their energy at each turning point, while particles
// moving with their net force (sinking, sliding down) keep going.
void Generator::quench() {
  auto& P = e_.particles;
  const Vec3 g = e_.settings.gravity;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.inv_m[i] == 0) continue;
    const Vec3 F = P.f[i] + P.f_ext[i] + P.m[i] * g;
    if (dot(F, P.v[i]) < 0) P.v[i] = Vec3{};
    if (dot(P.t[i], P.w[i]) < 0) P.w[i] = Vec3{};
  }
}

void Generator::prepare_generation(double zeta) {
  e_.settings.dt = 0;
  // Damping on (the engine skips the damping terms at 0); the per-particle
  // coefficients are then replaced by the generation's (set_damping).
  e_.settings.damping_fraction = 1.0;
  e_.prepare();
  e_.settings.dt = kDtFactor * e_.time_step_limit().dt_crit;
  e_.refresh_time_step();
  set_damping(zeta);
}


// Porosity with the growing spheres at their current radii and the others at full size.
double Generator::porosity_now(int kind) const {
  const auto& P = e_.particles;
  double v = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const bool growing = kind < 0 || static_cast<int>(P.kind[i]) == kind;
    v += kVolumeFactor * std::pow(growing ? P.r[i] : r_true_[P.id[i]], 3);
  }
  return 1.0 - v / sc_.container.volume();
}

// Radius growth of the spheres of `kind` (-1: all): grow while every overlap
// is below grow_overlap; stop at the true radii or when the packing jams (the
// porosity falls by less than 5e-4 over `window` steps; a jam above kFullSize
// counts as done). Returns the scale reached.
double Generator::grow(int kind, double rate, std::uint64_t window) {
  auto& P = e_.particles;
  std::size_t first = 0;
  while (first < P.size() && kind >= 0 && static_cast<int>(P.kind[first]) != kind) ++first;
  if (first == P.size()) return 1.0;
  double s = P.r[first] / r_true_[P.id[first]];
  const int kCheck = 10;
  std::uint64_t mark_step = steps_;
  double mark_n = porosity_now(kind);
  std::uint64_t since_dt = 0;
  while (s < 1.0) {
    step(kCheck);
    st_.steps_grow += kCheck;
    // skeleton-first: the fines grow in a settled skeleton; only their own contacts pause them.
    const OverlapStats ov = overlap_stats(e_, skeleton_first() ? kind : -1);
    if (ov.max_rel < sp_.grow_overlap) {
      const double s_new = std::min(1.0, s * (1.0 + rate * kCheck));
      e_.scale_radii(s_new / s, kind);
      s = s_new;
    }
    if (++since_dt >= 200) {  // masses grow with the radii: larger stable step
      since_dt = 0;
      e_.settings.dt = kDtFactor * e_.time_step_limit().dt_crit;
      set_damping(sp_.grow_damping);
    }
    if (steps_ - mark_step >= window) {
      const double n = porosity_now(kind);
      if (mark_n - n < 5e-4) {  // jammed
        if (s < kFullSize) return s;
        break;  // within 0.1 % of full size: the settling and the overlap check decide
      }
      mark_step = steps_;
      mark_n = n;
    }
    maybe_progress(kind < 0 ? "growth" : fmt::format("growth ({})", kind_name(static_cast<Kind>(kind))),
                   fmt::format("radius scale {:.4f}, max overlap {:.2e} r, porosity {:.4f}", s, ov.max_rel, porosity_now(-1)));
  }
  // Exact true radii (the products of growth factors drift by round-off).
  for (std::size_t i = 0; i < P.size(); ++i)
    if (kind < 0 || static_cast<int>(P.kind[i]) == kind) P.set_radius(i, r_true_[P.id[i]]);
  e_.invalidate_neighbors();
  return 1.0;
}

// Relaxation to equilibrium: checks the unbalanced force ratio every 200 steps
// and stops after three checks in a row below the limit.
void Generator::relax(const std::string& phase, std::uint64_t min_steps, bool quenched, std::uint64_t max_steps) {
  const std::uint64_t kCheck = 200;
  const std::uint64_t start = steps_;
  int quiet = 0;
  while ((quiet < 3 || steps_ - start < min_steps) && (max_steps == 0 || steps_ - start < max_steps)) {
    double loose_share = 0;
    if (quenched) {
      loose_share = static_cast<double>(set_damping_touching(sp_.damping)) / static_cast<double>(e_.particles.size());
      for (std::uint64_t k = 0; k < kCheck; k += kQuench) {
        step(kQuench);
        quench();
      }
    } else {
      step(kCheck);
    }
    st_.steps_relax += kCheck;
    const double ufr = e_.unbalanced_force_ratio();
    quiet = ufr < sp_.ufr_limit ? quiet + 1 : 0;
    maybe_progress(phase, fmt::format("unbalanced force ratio {:.3e}, without contact {:.4f}, kinetic energy {:.3e} J; {}", ufr, loose_share, e_.kinetic_energy(),
                                      balance_breakdown()));
  }
}

// Progress detail: where the unbalanced force sits (share of the summed net
// force by kind and contact count, and the number of fines without contact).
std::string Generator::balance_breakdown() const {
  const auto& P = e_.particles;
  std::vector<int> nc(P.size(), 0);
  e_.for_each_contact([&](const ContactView& c) {
    ++nc[c.i];
    if (c.j >= 0) ++nc[static_cast<std::size_t>(c.j)];
  });
  double net[3] = {0, 0, 0};  // fines without contact, fines with contact, coarse
  std::size_t cnt[3] = {0, 0, 0};
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.inv_m[i] == 0) continue;
    const int b = P.kind[i] == Kind::Coarse ? 2 : (nc[i] == 0 ? 0 : 1);
    net[b] += norm(P.f[i] + P.f_ext[i] + P.m[i] * e_.settings.gravity);
    ++cnt[b];
  }
  const double tot = std::max(1e-300, net[0] + net[1] + net[2]);
  return fmt::format("net force shares: fines free {:.2f} ({}), fines touching {:.2f} ({}), coarse {:.2f} ({})",
                     net[0] / tot, cnt[0], net[1] / tot, cnt[1], net[2] / tot, cnt[2]);
}

void Generator::to_true_masses() {
  auto& P = e_.particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.m[i] = rho_true_[P.mat[i]] * kVolumeFactor * std::pow(P.r[i], 3);
    P.set_radius(i, P.r[i]);  // refreshes 1/m and 1/I from the new mass
    P.v[i] = Vec3{};
    P.w[i] = Vec3{};
  }
  std::fill(rho_factor_.begin(), rho_factor_.end(), 1.0);
}

// Rest state (issue 13; docs/specimen.md "Rest stage"): the specimen
// settles on the base the run will have (the outlet plate where the
// scenario has one) with the top wall off, under gravity and, in suffusion
// scenarios, buoyancy. Three parts: the growth overlaps are released, every
// grain lands geometrically in a pocket that carries its weight, then the
// dynamics close the contacts (all grains damped, no quench) while fines
// shaken loose land again every kRelandChecks checks. Particles that fall
// through the base are removed and counted. Stops when the unbalanced force
// ratio is below rest_ufr, the share of fines without contact below
// rest_free_fines and the count of those (plus the fallen) has changed by at
// most 0.2 % of the fines over the last five checks of 200 steps, or at
// rest_max_steps.
void Generator::settle_at_rest() {
  auto& P = e_.particles;
  std::vector<Wall> walls;
  double top = sc_.container.hi().z;
  for (const Wall& w : e_.walls) {
    if (w.name == "zmax") continue;
    walls.push_back(w);
  }
  if (sc_.plate.enabled) plate_material_ = install_outlet_plate(sc_, walls, e_.materials);
  e_.walls = walls;
  // The plate's material joins the contact tables, and the step follows
  // the stiffest pair it brings.
  prepare_generation(sp_.damping);
  e_.invalidate_neighbors();
  const std::uint64_t kCheck = 200;
  const double z_base = sc_.container.lo().z;
  // Release: the growth's overlaps hold the locked-in stresses (their
  // contact forces are ~1e3 grain weights, also against the side walls, so
  // friction keeps them when the top wall goes). The radii shrink just
  // enough to open every contact (a porosity change of ~1e-4, reported).
  // Then every grain lands, lowest first, in a pocket where its weight is
  // carried (specimen_landing.hpp):
  // the floating fines come to rest on the skeleton, and the skeleton on
  // the base, without tens of milliseconds of free fall and rolling.
  {
    // Each particle shrinks by the largest overlap share of its own
    // contacts, delta / (r_i + r_j) (delta / r_i for a wall): then
    // s_i r_i + s_j r_j >= delta on every contact, for far less porosity
    // than one shrink by the largest overlap of all (S3: 2.3e-3).
    std::vector<double> shrink(P.size(), 0.0);
    e_.refresh_lists();
    e_.for_each_contact([&](const ContactView& c) {
      const double d = std::max(c.delta, 0.0);
      if (c.j >= 0) {
        const auto j = static_cast<std::size_t>(c.j);
        const double s_ij = d / (P.r[c.i] + P.r[j]);
        shrink[c.i] = std::max(shrink[c.i], s_ij);
        shrink[j] = std::max(shrink[j], s_ij);
      } else {
        shrink[c.i] = std::max(shrink[c.i], d / P.r[c.i]);
      }
    });
    const double V = sc_.container.volume();
    double dvs = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double f = std::min(1.01 * shrink[i], kMaxRestShrink);
      if (f <= 0) continue;
      const double r0 = P.r[i];
      P.set_radius(i, r0 * (1.0 - f));
      dvs += kVolumeFactor * (r0 * r0 * r0 - std::pow(P.r[i], 3));
      st_.rest_radius_shrink = std::max(st_.rest_radius_shrink, f);
    }
    st_.rest_porosity_change = dvs / V;
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.inv_m[i] != 0) all.push_back(i);
    // rest_max_drop > 0: the fines land within their pore, at most that many
    // mean coarse diameters below where the growth left them (a deeper fall
    // passes a constriction: sifting under gravity alone); a fine without a
    // floor there stays unsupported.
    double d_coarse = 0;
    std::size_t n_coarse = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.kind[i] == Kind::Coarse) {
        d_coarse += 2 * P.r[i];
        ++n_coarse;
      }
    d_coarse = n_coarse ? d_coarse / static_cast<double>(n_coarse) : 0.0;
    z_lowest_.assign(static_cast<std::size_t>(P.next_id()), -std::numeric_limits<double>::infinity());
    if (n_coarse && sp_.rest_max_drop > 0)
      for (std::size_t i = 0; i < P.size(); ++i)
        if (P.kind[i] == Kind::Fine) z_lowest_[static_cast<std::size_t>(P.id[i])] = P.x[i].z - sp_.rest_max_drop * d_coarse;
    LandingOptions lo;
    lo.z_lowest_by_id = &z_lowest_;
    const LandingResult land = land_grains(P, walls, all, z_base, lo);
    st_.rest_held = land.held;
    for (auto it = land.fell.rbegin(); it != land.fell.rend(); ++it) e_.remove_particle(*it);
    st_.rest_fell_through += land.fell_through;
    st_.rest_dropped = land.moved;
    e_.invalidate_neighbors();
    say(fmt::format("specimen: radii shrunk by up to {:.2e} (porosity +{:.1e}) to release the growth stresses; {} of {} "
                    "grains landed (mean drop {:.3g} mm, largest {:.3g} mm, {} unfinished, {} fines held within their pore "
                    "unsupported), {} fell through the base",
                    st_.rest_radius_shrink, st_.rest_porosity_change, land.moved, all.size(), 1e3 * land.drop_mean,
                    1e3 * land.drop_max, land.not_converged, land.held, land.fell_through));
  }
  apply_buoyancy();  // with the final radii
  const Vec3 g = e_.settings.gravity;
  std::size_t n_fines = 0;
  for (std::size_t i = 0; i < P.size(); ++i) n_fines += P.kind[i] == Kind::Fine;
  // The free fines without contact, from touching().
  const auto loose_fines = [&](const std::vector<std::uint8_t>& touch) {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.kind[i] == Kind::Fine && !touch[i] && P.inv_m[i] != 0) out.push_back(i);
    return out;
  };
  std::vector<std::size_t> history;
  // Every grain damped (the falls left are ~1e-9 of a radius), and no
  // quench: it zeroes a grain's velocity as soon as its net force opposes
  // it, i.e. while the grain decelerates into the contacts it is loading,
  // and so halts the loading halfway (with it the walls of S4 carried 0.94
  // of the weight after 1e5 steps; without it 0.97 after 69,200).
  set_damping_touching(sp_.damping, false);
  double loose_share = 0;
  while (st_.steps_rest < sp_.rest_max_steps) {
    step(kCheck);
    st_.steps_rest += kCheck;
    for (std::size_t i = P.size(); i-- > 0;) {
      if (P.x[i].z + P.r[i] < z_base) {
        e_.remove_particle(i);
        ++st_.rest_fell_through;
      }
    }
    e_.refresh_lists();
    std::vector<std::uint8_t> touch = touching();
    std::vector<std::size_t> loose = loose_fines(touch);
    // Fines the dynamics shook off their pockets land again geometrically
    // (a pore-scale fall takes ~1e4-1e5 steps of dynamics); a fine that
    // another grain rests on stays, or that grain would drop in turn.
    if (!loose.empty() && (st_.steps_rest / kCheck) % kRelandChecks == 0) {
      LandingOptions lo;
      lo.keep_loaded = true;
      lo.z_lowest_by_id = &z_lowest_;
      const LandingResult again = land_grains(P, e_.walls, loose, z_base, lo);
      for (const std::size_t i : loose) P.v[i] = P.w[i] = Vec3{};
      for (auto it = again.fell.rbegin(); it != again.fell.rend(); ++it) e_.remove_particle(*it);
      st_.rest_fell_through += again.fell_through;
      n_fines -= again.fell_through;
      st_.rest_relanded += again.moved;
      e_.invalidate_neighbors();
      e_.refresh_lists();
      touch = touching();
      loose = loose_fines(touch);
    }
    history.push_back(loose.size() + st_.rest_fell_through);
    const double ufr = e_.unbalanced_force_ratio();
    loose_share = n_fines ? static_cast<double>(loose.size()) / static_cast<double>(n_fines) : 0.0;
    const bool steady = history.size() > 5 &&
                        std::abs(static_cast<double>(history.back()) - static_cast<double>(history[history.size() - 6])) <=
                            std::max(2.0, 0.002 * static_cast<double>(n_fines));
    // The walls carry the buoyant weight once the contacts have loaded (the
    // damped grains creep into them): the specimen's own force balance.
    double weight = 0, carried = 0;
    for (std::size_t i = 0; i < P.size(); ++i) weight -= (P.m[i] * g + P.f_ext[i]).z;
    for (const Wall& w : e_.walls) carried -= w.force.z;
    st_.rest_load_ratio = weight > 0 ? carried / weight : 1.0;
    // Where the weight the walls do not carry goes (the sum of the grains'
    // equations of motion: weight - walls = damping + inertia): on grains
    // without contact, or held by the viscous damping of grains creeping
    // in contact (coarse and fines: the fines of a gap-graded soil sift).
    double w_loose = 0, w_damp = 0, w_damp_c = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (!touch[i]) {
        w_loose -= (P.m[i] * g + P.f_ext[i]).z;
        continue;
      }
      w_damp += P.eta[i] * P.v[i].z;
      if (P.kind[i] == Kind::Coarse) w_damp_c += P.eta[i] * P.v[i].z;
    }
    const double share = weight > 0 ? 1.0 / weight : 0.0;
    st_.rest_loose_weight_share = w_loose * share;
    st_.rest_creep_share = -w_damp * share;
    maybe_progress("settling at rest",
                   fmt::format("fines without contact {:.3f}, fell through {}, unbalanced force ratio {:.3e}, walls "
                               "carry {:.4f} of the weight (grains without contact {:.4f}; damping of creeping grains {:.4f}, coarse "
                               "{:.4f}), kinetic energy {:.3e} J",
                               loose_share, st_.rest_fell_through, ufr, st_.rest_load_ratio,
                               st_.rest_loose_weight_share, st_.rest_creep_share, -w_damp_c * share,
                               e_.kinetic_energy()));
    if (steady && ufr < sp_.rest_ufr && loose_share < sp_.rest_free_fines &&
        std::abs(st_.rest_load_ratio - 1.0) < kRestLoadTolerance) {
      st_.at_rest = true;
      break;
    }
  }
  if (!st_.at_rest)
    say(fmt::format("specimen: warning: the rest stage reached its budget (rest_max_steps = {}) before its criterion "
                    "held: walls carry {:.4f} of the buoyant weight (criterion: within {:.0f} %; without contact "
                    "{:.4f}, damping of creeping grains {:.4f}), fines without contact {:.3f} (rest_free_fines = "
                    "{:.3g}); the run starts from this state (docs/specimen.md \"Rest stage\")",
                    sp_.rest_max_steps, st_.rest_load_ratio, 100 * kRestLoadTolerance, st_.rest_loose_weight_share,
                    st_.rest_creep_share, loose_share, sp_.rest_free_fines));
  // The top wall back, above the highest sphere if the specimen rose.
  for (std::size_t i = 0; i < P.size(); ++i) top = std::max(top, P.x[i].z + P.r[i]);
  const std::vector<Wall> full = sc_.container.walls(mats_.wall);
  for (const Wall& w : full)
    if (w.name == "zmax") {
      Wall t = w;
      if (auto* pl = std::get_if<PlaneGeom>(&t.geom)) pl->point.z = top;
      e_.walls.push_back(t);
    }
  for (auto& f : P.f_ext) f = Vec3{};
  P.external_forces_active = false;
  for (std::size_t i = 0; i < P.size(); ++i) P.v[i] = P.w[i] = Vec3{};
  e_.invalidate_neighbors();
}

void Generator::apply_buoyancy() {
  auto& P = e_.particles;
  const double rho_f = specimen_fluid_density(sc_);
  st_.balance_fluid_density = rho_f;
  for (std::size_t i = 0; i < P.size(); ++i)
    P.f_ext[i] = (-rho_f * kVolumeFactor * P.r[i] * P.r[i] * P.r[i]) * e_.settings.gravity;
  P.external_forces_active = rho_f > 0;
}

// Consolidation ([confinement]; docs/specimen.md "Confinement"): servo walls
// (dem/servo.hpp) load the specimen to p' under gravity and, in suffusion
// scenarios, buoyancy: the top platen and the sides (isotropic) or the top
// alone with the sides fixed (K0). Consolidated when the stress of every
// controlled wall, averaged over the hold window, lies within the tolerance
// of p'. The walls then stay where they are; the run's servo holds the stress.
void Generator::consolidate() {
  auto& P = e_.particles;
  const ConfinementSpec& c = sc_.confinement;
  // The top platen where the specimen's top is (the rest stage put it above
  // the highest sphere; otherwise at the container's top).
  bool has_top = false;
  for (const Wall& w : e_.walls) has_top |= w.name == "zmax";
  if (!has_top)
    for (const Wall& w : sc_.container.walls(mats_.wall))
      if (w.name == "zmax") e_.walls.push_back(w);
  // On the run's base: the outlet plate, where the rest stage has not put it
  // already (a specimen consolidated on the flat base and then put on a
  // 64 %-open plate lost its support at t = 0: the embedded default at
  // 100 kPa fell to 25 % of p' within 20 us).
  if (sc_.plate.enabled && !plate_material_) plate_material_ = install_outlet_plate(sc_, e_.walls, e_.materials);
  // The materials as the relaxation or the rest stage left them (with the
  // generation's dashpots and the plate's material).
  prepare_generation(sp_.damping);
  apply_buoyancy();
  set_damping_touching(sp_.damping, false);
  ServoSettings ss;
  ss.axial_stress = c.stress;
  ss.lateral_stress = c.isotropic ? c.stress : 0.0;
  ss.alpha = c.alpha;
  ss.max_speed = c.max_speed;
  ss.max_strain_rate = c.max_strain_rate;
  ss.lead_guard = true;  // loading: neither the platen nor the sides run ahead (dem/servo.cpp)
  std::optional<WallServo> servo;
  servo.emplace(e_, ss);
  e_.invalidate_neighbors();
  step(1);  // wall forces of the start
  const double V0 = servo->measure(e_).volume;
  say(fmt::format("specimen: consolidating to p' = {:.4g} kPa ({}), servo walls, hold window {:.3g} ms",
                  1e-3 * c.stress, c.isotropic ? "isotropic" : "K0: sides fixed", 1e3 * c.hold));
  // Holds until `need` successive windows lie within the tolerance of p'
  // with the forces balanced at the last, or the budget ends; true:
  // consolidated.
  const auto hold = [&](const char* phase, int need) {
    const auto window = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(c.hold / e_.settings.dt)));
    int on_target = 0;
    while (st_.steps_consolidation < c.max_steps) {
      double axial = 0, lateral = 0;
      for (std::uint64_t k = 0; k < window; ++k) {
        // A stop request ends the consolidation within a step (a window is
        // thousands of them), as it ends every other phase.
        if (const int sig = stop_signal(); sig != 0) throw SpecimenStopped(sig);
        const ServoReading r = servo->update(e_);
        axial += r.axial;
        lateral += r.lateral;
        e_.step();
      }
      steps_ += window;  // in the progress lines; the budget is [confinement] max_steps
      st_.steps_consolidation += window;
      // The force balance of the window's last step, before grains that fell
      // through the base leave (after a removal the contact lists are stale
      // until the next step, and the ratio reads inf: S4 with its caps
      // raised lost fines through the plate every window and never finished).
      const double ufr = e_.unbalanced_force_ratio();
      st_.consolidation_ufr = ufr;
      for (std::size_t i = P.size(); i-- > 0;)
        if (P.x[i].z + P.r[i] < sc_.container.lo().z) {
          e_.remove_particle(i);
          ++st_.rest_fell_through;
        }
      // Valid lists after a removal: the specimen's report reads its
      // contacts from them (the soft S4, which lost fines in its last window,
      // reported no contact at all, against a coordination of 3.75 in the
      // run's first row).
      e_.refresh_lists();
      st_.consolidation_axial = axial / static_cast<double>(window);
      st_.consolidation_lateral = lateral / static_cast<double>(window);
      const bool axial_ok = std::abs(st_.consolidation_axial / c.stress - 1.0) < c.tolerance;
      const bool lateral_ok = !c.isotropic || std::abs(st_.consolidation_lateral / c.stress - 1.0) < c.tolerance;
      on_target = axial_ok && lateral_ok ? on_target + 1 : 0;
      const ServoReading now = servo->measure(e_);
      st_.consolidation_volumetric_strain = V0 > 0 ? (V0 - now.volume) / V0 : 0.0;
      maybe_progress(phase, fmt::format("axial {:.4g} kPa, lateral {:.4g} kPa (target {:.4g}), volumetric "
                                        "strain {:.3e}, unbalanced force ratio {:.3e}, kinetic energy {:.3e} J",
                                        1e-3 * st_.consolidation_axial, 1e-3 * st_.consolidation_lateral,
                                        1e-3 * c.stress, st_.consolidation_volumetric_strain, ufr,
                                        e_.kinetic_energy()));
      if (on_target >= need && ufr < c.ufr) return true;
    }
    return false;
  };
  // Loading under the generation's contact law (its dashpots and its light
  // velocity damping), then holding under the run's (scenario materials,
  // [dem] damping, its time step) until the specimen is at rest there too: a
  // stress reached under the first was lost under the second (S5 at 25 kPa:
  // consolidated in 1.7 ms at a volumetric strain of 1e-4, then in the run
  // the platen fell to 0.03 % of p' within 6 ms and took 90 ms and 10 %
  // volumetric strain to come back; S4 at 100 kPa fell to 7 % within 3 ms).
  if (hold("consolidating", 2)) {
    const std::size_t steps_loading = st_.steps_consolidation;
    use_run_contact_law(true);
    apply_buoyancy();
    ss.lead_guard = false;  // holding, as the run's servo does
    servo.emplace(e_, ss);
    step(1);
    // At least `settle` on target (S4 C100-FC25-1, consolidated after two
    // windows, collapsed 2 ms into its run: the platen fell to 0.2 of p').
    const int need = std::max(2, static_cast<int>(std::ceil(c.settle / c.hold - 1e-9)));
    st_.consolidated = hold("consolidating (the run's contact law)", need);
    say(fmt::format("specimen: loaded to p' in {} steps, held under the run's contact law for {} more", steps_loading,
                    st_.steps_consolidation - steps_loading));
  }
  double vs = 0;
  for (std::size_t i = 0; i < P.size(); ++i) vs += kVolumeFactor * P.r[i] * P.r[i] * P.r[i];
  const ServoReading end = servo->measure(e_);
  st_.consolidation_porosity = end.volume > 0 ? 1.0 - vs / end.volume : 0.0;
  servo->stop(e_);
  say(fmt::format("specimen: {} after {} steps: axial {:.4g} kPa, lateral {:.4g} kPa (K = {:.3f}), volumetric strain "
                  "{:.3e}, porosity {:.4f} in the enclosed volume",
                  st_.consolidated ? "consolidated" : "NOT consolidated (budget [confinement] max_steps)",
                  st_.steps_consolidation, 1e-3 * st_.consolidation_axial, 1e-3 * st_.consolidation_lateral,
                  st_.consolidation_axial > 0 ? st_.consolidation_lateral / st_.consolidation_axial : 0.0,
                  st_.consolidation_volumetric_strain, st_.consolidation_porosity));
  for (auto& f : P.f_ext) f = Vec3{};
  P.external_forces_active = false;
  for (std::size_t i = 0; i < P.size(); ++i) P.v[i] = P.w[i] = Vec3{};
  e_.invalidate_neighbors();
}

// The run's contact law: scenario materials (and the plate's), [dem]
// settings, contact dashpots where the run has them (as the run configures
// its engine, sim/run_specimen.hpp configure_engine; `dashpots` false: not yet).
void Generator::use_run_contact_law(bool dashpots) {
  e_.materials = mats_.materials;
  if (plate_material_) {
    e_.materials.push_back(*plate_material_);
    for (auto& w : e_.walls)
      if (w.name == "plate") w.material = static_cast<std::uint16_t>(e_.materials.size() - 1);
  }
  const double skin = e_.settings.skin;
  e_.settings = sc_.dem;
  e_.settings.threads = sc_.simulation.threads;
  if (e_.settings.skin <= 0) e_.settings.skin = skin;
  if (!sp_.gravity) e_.settings.gravity = {0, 0, 0};
  if (dashpots && e_.settings.damping_on_contacts) use_contact_damping(e_);
  e_.prepare();
}

// The engine a run starts from: scenario materials and [dem] settings (the
// run adds its contact dashpots when it configures the engine).
void Generator::finish_engine() {
  use_run_contact_law(false);
  // After the rest stage the contact forces are gravity-level: its own limit
  // applies (see settle_at_rest), and the balance is the one it reached, with
  // buoyancy (without it every grain of a submerged specimen lacks rho_f /
  // rho_s of its weight: the embedded default read 0.126 for 0.09).
  const bool rested = sp_.rest && st_.method == "grow";
  double ufr = e_.unbalanced_force_ratio(st_.balance_fluid_density);
  if (!std::isfinite(ufr) && std::isfinite(st_.consolidation_ufr)) ufr = st_.consolidation_ufr;  // stale lists
  st_.final_ufr = ufr;
  st_.equilibrium = ufr < (rested ? sp_.rest_ufr : sp_.ufr_limit);
}

Specimen Generator::result() {
  st_.wall_time = elapsed();
  Specimen s;
  s.engine = std::move(e_);
  s.stats = st_;
  return s;
}

// One growth attempt at porosity n0: sampling, placement, growth to full size
// and a settling of the overlaps without gravity. Throws UnreachablePorosity
// when the packing jams first.
void Generator::grow_attempt(double n0) {
  const double V = sc_.container.volume();
  auto recs = sample_records(n0);
  double vs = 0;
  for (const auto& r : recs) vs += kVolumeFactor * r.r * r.r * r.r;
  const double phi = vs / V;
  // skeleton-first, force-biased: the fines wait outside the engine until the skeleton has formed.
  const bool force_biased = sp_.grow_order == SpecimenSpec::GrowOrder::ForceBiased;
  const bool skeleton = skeleton_first();
  std::vector<PackingRecord> fines;
  if (skeleton) {
    std::vector<PackingRecord> coarse;
    for (auto& r : recs) (r.kind == Kind::Fine ? fines : coarse).push_back(r);
    if (coarse.empty()) throw std::runtime_error("grow_order = \"skeleton-first\" needs coarse particles");
    recs = std::move(coarse);
  }
  double vs_engine = 0;
  for (const auto& r : recs) vs_engine += kVolumeFactor * r.r * r.r * r.r;
  const double v_waiting = vs - vs_engine;  // the fines outside the engine, at full size
  double s0 = std::min(1.0, std::cbrt(sp_.place_solid_fraction / (vs_engine / V)));
  PlacementOptions po;
  po.max_tries_per_sphere = 5000;
  for (;;) {  // small containers (strong wall exclusion) may need a smaller start
    po.radius_scale = s0;
    try {
      recs = place_spheres(sc_.container, recs, sc_.simulation.seed + 1, po);
      break;
    } catch (const std::runtime_error& ex) {
      if (s0 < 0.3) throw;
      say(fmt::format("specimen: {}; retrying at radius scale {:.3f}", ex.what(), 0.9 * s0));
      s0 *= 0.9;
    }
  }
  st_.radius_scale_start = s0;
  st_.porosity_placed = 1.0 - vs_engine / V * s0 * s0 * s0;
  st_.porosity_target = 1.0 - phi;
  say(fmt::format("specimen: {} spheres sampled for porosity {:.4f}, {}placed at radius scale {:.3f}", recs.size() + fines.size(),
                  1.0 - phi, skeleton ? fmt::format("the {} coarse ", recs.size()) : "", s0));
  build_engine(recs, force_biased ? pack_skeleton_force_biased(recs) : s0, true);
  set_materials(sp_.grow_friction, true);
  prepare_generation(sp_.grow_damping);
  st_.dt_generation = e_.settings.dt;
  const int coarse_kind = static_cast<int>(Kind::Coarse), fine_kind = static_cast<int>(Kind::Fine);
  double s = 1.0;
  int jam_kind = -1;
  if (sp_.grow_order == SpecimenSpec::GrowOrder::CoarseFirst) {
    e_.scale_radii(0.5, fine_kind);  // fines at half their placed size while the skeleton forms
    s = grow(coarse_kind, sp_.grow_rate);
    // Fines grow in the skeleton's pores: most have room, so a faster cap
    // (the overlap pause still holds them back where they touch).
    if (s >= 1.0) s = grow(fine_kind, 5 * sp_.grow_rate);
    else jam_kind = coarse_kind;
    if (s < 1.0 && jam_kind < 0) jam_kind = fine_kind;
  } else if (skeleton) {
    // The coarse alone are cheap to step: wait 3x longer before calling it a jam.
    s = grow(coarse_kind, sp_.grow_rate, 60000);
    if (s < 1.0) {
      jam_kind = coarse_kind;
    } else if (!fines.empty()) {
      settle_overlaps();
      insert_fines(std::move(fines));
      s = grow(fine_kind, 5 * sp_.grow_rate);
      if (s < 1.0) jam_kind = fine_kind;
    }
  } else {
    s = grow(-1, sp_.grow_rate);
  }
  double densest = porosity_now(jam_kind) - (jam_kind == coarse_kind ? v_waiting / V : 0.0);
  const bool near_miss = s >= 1.0 || jam_kind == fine_kind;
  if (s >= 1.0) {
    const double ov = settle_overlaps();
    if (ov <= sp_.overlap_limit) return;
    s = 1.0 / (1.0 + 0.5 * ov);  // jammed at full size: credit the overlap as missing room
    densest = 1.0 - (1.0 - n0) * s * s * s;
  }
  throw UnreachablePorosity(
      fmt::format("{}: [specimen] porosity = {:.4f} is not reachable: the radius growth jammed at radius scale {:.4f} "
                  "({}), i.e. at porosity {:.4f} (spheres not grown yet counted at full size), the densest this generator reached for this grading and container. "
                  "Hint: set porosity >= {:.3f}, or porosity = \"densest\"; a lower grow_friction (now {}) or "
                  "grow_rate (now {:.2g}) packs slightly denser.",
                  sc_.file, n0, s, jam_kind < 0 ? "all spheres" : kind_name(static_cast<Kind>(jam_kind)), densest,
                  densest + 0.005, sp_.grow_friction, sp_.grow_rate),
      densest, near_miss);
}

// grow_order = "force-biased": rearranges the coarse (placed at a reduced
// radius) by the force-biased algorithm until they fit at kForceBiasedHandover
// of their size or jam below it, and returns the radius scale reached. The DEM
// growth takes over from there, as for skeleton-first: it builds the contact
// network (a geometric packing has gaps, not contacts) and, within the overlap
// cap, packs slightly denser than hard spheres jam.
double Generator::pack_skeleton_force_biased(std::vector<PackingRecord>& coarse) {
  ForceBiasedOptions fo;
  fo.shrink_step = sp_.force_biased_step;
  fo.target_scale = kForceBiasedHandover;
  fo.progress_every = 20000;
  const auto fb = pack_force_biased(sc_.container, coarse, fo, [&](const ForceBiasedResult& r) {
    maybe_progress("force-biased skeleton", fmt::format("iteration {}, outer radius scale {:.5f}, inner {:.5f}",
                                                        r.iterations, r.outer_scale, r.inner_scale));
  });
  say(fmt::format("specimen: force-biased skeleton of {} coarse after {} iterations (at {:.1f} s): {} at radius scale "
                  "{:.5f}; the DEM growth goes on from there",
                  coarse.size(), fb.iterations, elapsed(), fb.reached ? "fits" : "jammed", fb.inner_scale));
  if (!(fb.inner_scale > 0))
    throw std::runtime_error(fmt::format("{}: [specimen] the force-biased packing left two coarse spheres at one point "
                                         "(radius scale {}); try another seed", sc_.file, fb.inner_scale));
  // A loose skeleton may fit above full size: the engine starts at most at it.
  return std::min(1.0, fb.inner_scale);
}

// At full size: lets the growth overlaps settle (no gravity, growth friction)
// until the largest is below min(grow_overlap, overlap_limit), for at most
// 20,000 steps. Returns the largest overlap left (share of the smaller radius).
double Generator::settle_overlaps() {
  const std::uint64_t start = steps_;
  const double target = std::min(sp_.grow_overlap, sp_.overlap_limit);
  double ov = overlap_stats(e_).max_rel;
  while (ov > target && steps_ - start < 20000) {
    step(100);
    st_.steps_grow += 100;
    ov = overlap_stats(e_).max_rel;
  }
  return ov;
}

// skeleton-first: places the fines at random in the pore space of the grown
// skeleton at kFinesPlacedScale of their size, but only where they fit at full
// size (clear of the skeleton and the walls at full radius, of each other at
// the reduced one; their number per pore then follows the pore volume), and
// rebuilds the engine with both. At half size two fines could share a pocket
// that holds one, and jam there: their growth needs the coarse to give way.
void Generator::insert_fines(std::vector<PackingRecord> fines) {
  const auto& P = e_.particles;
  std::vector<PackingRecord> all(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) {
    PackingRecord& r = all[i];
    r.x = P.x[i];
    r.r = r_true_[P.id[i]];
    r.kind = P.kind[i];
    r.has_kind = true;
    r.material = P.mat[i];
  }
  PlacementOptions po;
  po.radius_scale = kFinesPlacedScale;
  po.max_tries_per_sphere = 20000;
  po.obstacles = &all;
  po.obstacles_at_full_radius = true;  // only where a fine fits at full size
  fines = place_spheres(sc_.container, std::move(fines), sc_.simulation.seed + 2, po);
  say(fmt::format("specimen: skeleton grown after {} steps ({:.0f} s); {} fines placed in its pores at {} of their size",
                  st_.steps_grow, elapsed(), fines.size(), kFinesPlacedScale));
  all.insert(all.end(), fines.begin(), fines.end());
  build_engine(all, 1.0, true);
  e_.scale_radii(kFinesPlacedScale, static_cast<int>(Kind::Fine));
  set_materials(sp_.grow_friction, true);
  prepare_generation(sp_.grow_damping);
}

Specimen Generator::grow_method() {
  st_.method = "grow";
  // Densest: start dense, and after each jam retry just above the porosity
  // it jammed at. A porosity_tolerance allows the same retries up to
  // porosity + tolerance; without one the first jam is the answer.
  const bool retry = sp_.densest || sp_.porosity_tolerance > 0;
  const double n_max = sp_.densest ? 1.0 : sp_.porosity + sp_.porosity_tolerance;
  double n0 = sp_.densest ? 0.30 : sp_.porosity;
  for (int attempt = 1;; ++attempt) {
    try {
      grow_attempt(n0);
      break;
    } catch (const UnreachablePorosity& u) {
      // A force-biased skeleton jams within seconds and close to where its
      // DEM growth stops: retry in finer steps (0.001), and more often.
      const bool fine_steps = sp_.grow_order == SpecimenSpec::GrowOrder::ForceBiased && !u.near_miss;
      if (!retry || attempt >= (fine_steps ? 10 : 6) || n0 >= n_max) throw;
      // A near miss (complete skeleton) says little about the porosity
      // within reach (half-grown fines or an overlap estimate): step on from n0.
      const double margin = fine_steps ? 0.001 : 0.005;
      n0 = std::min(n_max, (u.near_miss ? n0 : std::max(u.densest, n0)) + margin);
      ++st_.attempts;
      say(fmt::format("specimen: jammed at porosity {:.4f}; {} retries at {:.4f}", u.densest,
                      sp_.densest ? "densest mode" : "porosity_tolerance", n0));
    }
  }
  say(fmt::format("specimen: radii at full size after {} steps ({:.0f} s); relaxing with friction", st_.steps_grow, elapsed()));

  // True masses, real friction and gravity, to equilibrium.
  to_true_masses();
  set_materials(-1, true);
  e_.settings.gravity = sp_.gravity ? sc_.dem.gravity : Vec3{0, 0, 0};
  prepare_generation(sp_.damping);
  st_.dt_relax = e_.settings.dt;
  // Where the rest stage follows, it releases every contact of the growth
  // and lands each grain, so this relaxation only takes the growth's
  // largest overlaps down (S4: the radii then shrink by 3e-4 at most) and
  // stops after its minimum: its equilibrium would be discarded, and with
  // the soft S4 material (contact forces 1/170 of the hard's) it never came,
  // the fines falling through their pores keeping the ratio at 0.02 for
  // 1,200 s.
  constexpr std::uint64_t kRelaxSteps = 2000;
  relax("relaxation", kRelaxSteps, true, sp_.rest ? kRelaxSteps : 0);
  if (sp_.rest) settle_at_rest();
  if (sc_.confinement.enabled) consolidate();
  finish_engine();
  return result();
}

Specimen Generator::deposit_method() {
  st_.method = "deposit";
  if (sp_.densest) throw std::runtime_error("porosity = \"densest\" needs method = \"grow\"");
  const double V = sc_.container.volume();
  auto recs = sample_records(sp_.porosity);
  double vs = 0;
  for (const auto& r : recs) vs += kVolumeFactor * r.r * r.r * r.r;
  const double H = sc_.container.hi().z;
  ContainerSpec cloud = sc_.container;
  const double Hc = std::max(H, H * (vs / V) / sp_.cloud_solid_fraction);
  if (cloud.shape == ContainerSpec::Shape::Box) cloud.size.z = Hc;
  else cloud.height = Hc;
  recs = place_spheres(cloud, recs, sc_.simulation.seed + 1, PlacementOptions{});
  st_.porosity_placed = 1.0 - vs / V;
  build_engine(recs, 1.0, false);
  e_.walls = cloud.walls(mats_.wall);
  set_materials(-1, true);
  e_.settings.gravity = sc_.dem.gravity;
  prepare_generation(0.0);  // free fall: only the contact dashpot dissipates
  st_.dt_generation = st_.dt_relax = e_.settings.dt;
  say(fmt::format("specimen: {} spheres falling from a cloud {:.4g} m high", recs.size(), Hc));
  // Free fall of the cloud (1.5 x the fall time from its top), then damped relaxation.
  const double t_fall = 1.5 * std::sqrt(2.0 * Hc / std::max(norm(sc_.dem.gravity), 1e-9));
  while (e_.time() < t_fall) {
    step(200);
    st_.steps_relax += 200;
    maybe_progress("deposition", fmt::format("t = {:.4g} of {:.4g} s", e_.time(), t_fall));
  }
  set_damping(std::max(sp_.damping, 0.05));
  relax("deposition", 2000);
  set_damping(sp_.damping);
  double top = 0;
  for (std::size_t i = 0; i < e_.particles.size(); ++i) top = std::max(top, e_.particles.x[i].z + e_.particles.r[i]);
  Wall& lid = e_.walls[cloud.shape == ContainerSpec::Shape::Box ? 5 : 1];
  std::get<PlaneGeom>(lid.geom).point.z = std::max(top, H);
  e_.invalidate_neighbors();
  if (top > H) {
    if (!sp_.compact)
      throw UnreachablePorosity(fmt::format("{}: the deposit stands {:.4g} m high, above the container ({:.4g} m): porosity {:.4f} "
                                            "is not reached without compaction (densest by deposition: {:.4f}). Hint: set compact = true",
                                            sc_.file, top, H, sp_.porosity, 1.0 - vs / (V * top / H)), 1.0 - vs / (V * top / H));
    double dmin = 1e300;
    for (double r : r_true_) dmin = std::min(dmin, 2 * r);
    const double speed = 0.02 * dmin / (100 * e_.settings.dt);
    lid.velocity = {0, 0, -speed};
    while (std::get<PlaneGeom>(lid.geom).point.z > H) {
      const double left = std::get<PlaneGeom>(lid.geom).point.z - H;
      step(std::max<std::uint64_t>(1, std::min<std::uint64_t>(100, static_cast<std::uint64_t>(left / (speed * e_.settings.dt)))));
      st_.steps_relax += 100;
      const OverlapStats ov = overlap_stats(e_);
      if (ov.max_rel > 2 * sp_.overlap_limit) {
        const double z = std::get<PlaneGeom>(lid.geom).point.z;
        throw UnreachablePorosity(fmt::format("{}: compaction jammed with the lid at {:.4g} m (container {:.4g} m): porosity {:.4f} "
                                              "is not reachable this way; densest reached {:.4f}. Hint: method = \"grow\"",
                                              sc_.file, z, H, sp_.porosity, 1.0 - vs / (V * z / H)), 1.0 - vs / (V * z / H));
      }
      maybe_progress("compaction", fmt::format("lid at {:.5g} m, max overlap {:.2e} r", std::get<PlaneGeom>(lid.geom).point.z, ov.max_rel));
    }
    lid.velocity = {};
    std::get<PlaneGeom>(lid.geom).point.z = H;
    e_.invalidate_neighbors();
    relax("relaxation", 2000);
  }
  st_.porosity_target = sp_.porosity;
  e_.walls = sc_.container.walls(mats_.wall);
  e_.invalidate_neighbors();
  if (sc_.confinement.enabled) consolidate();
  finish_engine();
  return result();
}

// A packing file's spheres against the scenario (issue 18): inside the
// container, radii within half to twice the grading's extremes (a line cut
// mid-number reads as a metre-sized sphere), no two spheres overlapping by
// more than overlap_limit of the smaller radius (duplicates included); over
// an outlet plate a sphere may reach below the base (a fine in a hole).
// Throws std::invalid_argument naming the file, the line and the key.
void check_packing(const Packing& pk, const SpecimenScenario& sc) {
  const SpecimenSpec& sp = sc.specimen;
  const std::string key = "key 'specimen.packing'";
  double d_lo = std::numeric_limits<double>::infinity(), d_hi = 0;
  for (const auto& c : sc.grading.classes) {
    d_lo = std::min(d_lo, c.d_min);
    d_hi = std::max(d_hi, std::max(c.d_max, c.d_min));
  }
  const Vec3 lo = sc.container.lo(), hi = sc.container.hi();
  const auto line = [&](std::size_t k) { return k < pk.lines.size() ? pk.lines[k] : k + 1; };
  double r_max = 0;
  for (std::size_t k = 0; k < pk.spheres.size(); ++k) {
    const PackingRecord& s = pk.spheres[k];
    r_max = std::max(r_max, s.r);
    if (d_hi > 0 && (2 * s.r < 0.5 * d_lo || 2 * s.r > 2.0 * d_hi))
      throw std::invalid_argument(fmt::format(
          "{}:{}: sphere diameter {:.6g} mm lies outside [{:.6g}, {:.6g}] mm (half the smallest to twice the largest "
          "diameter of the grading) ({})",
          sp.packing, line(k), 2e3 * s.r, 0.5e3 * d_lo, 2e3 * d_hi, key));
    // (Over an outlet plate a fine may sit in a hole, below the plate's plane.)
    double gap = sc.plate.enabled ? hi.z - s.x.z : std::min(s.x.z - lo.z, hi.z - s.x.z);
    if (sc.container.shape == ContainerSpec::Shape::Cylinder)
      gap = std::min(gap, 0.5 * sc.container.diameter - std::hypot(s.x.x, s.x.y));
    else
      gap = std::min({gap, s.x.x - lo.x, hi.x - s.x.x, s.x.y - lo.y, hi.y - s.x.y});
    if (gap < s.r * (1.0 - sp.overlap_limit))
      throw std::invalid_argument(fmt::format(
          "{}:{}: sphere at ({:.6g}, {:.6g}, {:.6g}) mm, radius {:.6g} mm, reaches {:.3g} mm beyond the container "
          "(allowed: [specimen] overlap_limit = {} of its radius) ({})",
          sp.packing, line(k), 1e3 * s.x.x, 1e3 * s.x.y, 1e3 * s.x.z, 1e3 * s.r, 1e3 * (s.r - gap), sp.overlap_limit,
          key));
  }
  // Pairs through a grid of cells of the largest diameter.
  const double h = 2 * r_max;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  const auto cell = [&](const Vec3& x, int dx, int dy, int dz) {
    const auto ix = static_cast<std::int64_t>(std::floor((x.x - lo.x) / h)) + dx;
    const auto iy = static_cast<std::int64_t>(std::floor((x.y - lo.y) / h)) + dy;
    const auto iz = static_cast<std::int64_t>(std::floor((x.z - lo.z) / h)) + dz;
    return (ix * 1048576 + iy) * 1048576 + iz;
  };
  for (std::size_t k = 0; k < pk.spheres.size(); ++k) grid[cell(pk.spheres[k].x, 0, 0, 0)].push_back(k);
  for (std::size_t k = 0; k < pk.spheres.size(); ++k) {
    const PackingRecord& a = pk.spheres[k];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(cell(a.x, dx, dy, dz));
          if (it == grid.end()) continue;
          for (const std::size_t j : it->second) {
            if (j <= k) continue;
            const PackingRecord& b = pk.spheres[j];
            const double d = norm(a.x - b.x);
            const double overlap = a.r + b.r - d;
            if (overlap > sp.overlap_limit * std::min(a.r, b.r))
              throw std::invalid_argument(fmt::format(
                  "{}:{}: sphere {} overlaps the sphere of line {} by {:.3g} of the smaller radius{} (allowed: "
                  "[specimen] overlap_limit = {}) ({})",
                  sp.packing, line(j), j + 1, line(k), overlap / std::min(a.r, b.r),
                  d < 1e-12 * (a.r + b.r) ? " (the same centre: a duplicate)" : "", sp.overlap_limit, key));
          }
        }
  }
}

Specimen Generator::file_method() {
  st_.method = "file";
  const Packing pk = read_packing(sp_.packing, 0.0);
  check_packing(pk, sc_);
  const double cut = bimodal_radius_cut(pk.spheres);
  std::vector<PackingRecord> recs = pk.spheres;
  for (auto& r : recs) {
    if (!r.has_kind) r.kind = (cut > 0 && r.r <= cut) ? Kind::Fine : Kind::Coarse;
    if (r.material >= mats_.wall) {
      // Not one of this scenario's classes: the first class of the same kind.
      std::uint16_t m = 0;
      for (std::size_t c = 0; c < sc_.grading.classes.size(); ++c)
        if (sc_.grading.classes[c].kind == r.kind) { m = static_cast<std::uint16_t>(c); break; }
      r.material = m;
    }
  }
  build_engine(recs, 1.0, false);
  st_.porosity_target = sp_.porosity_as_loaded ? measure_specimen(e_, sc_.container, 1).porosity : sp_.porosity;
  e_.settings.gravity = sp_.gravity ? sc_.dem.gravity : Vec3{0, 0, 0};
  if (sp_.relax_loaded) {  // the file holds no tangential springs: relax to equilibrium
    set_materials(-1, true);
    prepare_generation(sp_.damping);
    st_.dt_relax = e_.settings.dt;
    relax("relaxation", 2000);
    if (sc_.confinement.enabled) consolidate();
    finish_engine();
    return result();
  }
  if (sc_.confinement.enabled)
    throw std::invalid_argument(fmt::format("{}: [confinement] needs the packing relaxed (key 'specimen.relax' = true)",
                                            sc_.file));
  // One force evaluation at the loaded positions (for the balance report), positions restored.
  set_materials(-1, false);
  prepare_generation(0);
  std::vector<Vec3> x_by_id(e_.particles.next_id());
  for (std::size_t i = 0; i < e_.particles.size(); ++i) x_by_id[e_.particles.id[i]] = e_.particles.x[i];
  step(1);  // (may re-sort the particles: restore by id)
  for (std::size_t i = 0; i < e_.particles.size(); ++i) e_.particles.x[i] = x_by_id[e_.particles.id[i]];
  for (auto& v : e_.particles.v) v = Vec3{};
  for (auto& w : e_.particles.w) w = Vec3{};
  finish_engine();
  return result();
}

Specimen Generator::run() {
  set_process_threads(sc_.simulation.threads);
  switch (sp_.method) {
    case SpecimenSpec::Method::Grow: return grow_method();
    case SpecimenSpec::Method::Deposit: return deposit_method();
    case SpecimenSpec::Method::File: return file_method();
  }
  return grow_method();
}

}  // namespace

double specimen_fluid_density(const SpecimenScenario& sc) {
  return sc.simulation.kind == "suffusion" ? fluid::kWaterDensity0 : 0.0;
}

Material install_outlet_plate(const SpecimenScenario& sc, std::vector<Wall>& walls, std::vector<Material>& materials) {
  double d_max = 0;
  for (const auto& c : sc.grading.classes) d_max = std::max(d_max, 0.5 * (c.d_min + c.d_max));
  Material pm = sc.materials.at(sc.plate.material).resolve(d_max);
  pm.name += " (plate)";
  materials.push_back(pm);
  const auto mat = static_cast<std::uint16_t>(materials.size() - 1);
  for (auto& w : walls)
    if (w.name == "zmin")
      w = make_plate_z("plate", sc.container.lo().z, sc.plate.offset_x, sc.plate.offset_y, sc.plate.hole,
                       sc.plate.pitch, mat);
  return pm;
}

Specimen generate_specimen(const SpecimenScenario& sc, const ProgressFn& progress) {
  Generator g(sc, progress);
  return g.run();
}

}  // namespace dfmdem
