#include "coupling/coupled.hpp"

#include <algorithm>
#include <chrono>
#include <numbers>

namespace dfmdem {

namespace {
// Resistance drag: the regional ratio lambda of the cells' exchange to their
// Kozeny-Carman/Ergun law (CoupledModel::cell_exchange) is capped at this
// (cells where the reconstructed velocity is tiny or skewed); the rest of
// the exchange stays a held part, so the total is unchanged.
constexpr double kMaxResistanceRatio = 10.0;
// Face-neighbour steps over which a cell without grains hands its exchange
// on (a pass moves it one step; the wall cells of S4 need up to ~20).
constexpr int kHandOver = 100;

// Fine k's parts as (cell, wetted surface) pairs: its booked parts, or its
// whole surface in its centre's cell.
template <class Fn>
void for_each_part(const fluid::FinesBooking& fb, const std::vector<int>& cell, const std::vector<double>& fr,
                   std::size_t k, Fn&& fn) {
  if (fb.part_start.size() == fr.size() + 1) {
    for (int q = fb.part_start[k]; q < fb.part_start[k + 1]; ++q) fn(fb.part_cell[q], fb.part_surface[q]);
  } else if (cell[k] >= 0) {
    fn(cell[k], 4.0 * std::numbers::pi * fr[k] * fr[k]);
  }
}

// Cells without a grain (between the virtual wall vertices only, along
// the cylinder's hull: S4 168 of 3,817 cells, 27 % of the exchange as
// they sit in the fast wall layer) pass their exchange to the grains of
// their face neighbours, equally (towards cells with grains when it has
// such neighbours), until it reaches grains.
std::vector<Vec3> hand_over(const fluid::TetMesh& m, const std::vector<double>& S, const std::vector<Vec3>& D) {
  const int nc = m.cell_count();
  std::vector<Vec3> pending(nc);
  for (int c = 0; c < nc; ++c)
    if (!(S[c] > 0)) pending[c] = D[c];
  std::vector<Vec3> next(nc);
  for (int pass = 0; pass < kHandOver; ++pass) {
    bool moved = false;
    std::fill(next.begin(), next.end(), Vec3{});
    for (int c = 0; c < nc; ++c) {
      if (S[c] > 0 || !(dot(pending[c], pending[c]) > 0)) {
        next[c] += pending[c];
        continue;
      }
      int with = 0, any = 0;
      for (int i = 0; i < 4; ++i)
        if (const int nb = m.neighbour[c][i]; nb >= 0) {
          ++any;
          with += S[nb] > 0;
        }
      if (any == 0) {
        next[c] += pending[c];
        continue;
      }
      for (int i = 0; i < 4; ++i)
        if (const int nb = m.neighbour[c][i]; nb >= 0 && (with == 0 || S[nb] > 0))
          next[nb] += pending[c] / static_cast<double>(with > 0 ? with : any);
      moved = true;
    }
    std::swap(pending, next);
    if (!moved) break;
  }
  return pending;
}
}  // namespace

CoupledModel::CoupledModel(DemEngine& dem, fluid::DfmSetup setup, CouplingOptions opt)
    : dem_(dem), dfm_(std::move(setup)), opt_(opt) {
  if (opt_.fluid_every < 1 || opt_.remesh_every < 1)
    throw std::invalid_argument("coupling: fluid_every and remesh_every must be >= 1");
}

// The grains of a fluid update in id order (the order is stable across the
// engine's re-sorting, so a moved mesh keeps its vertex numbering): mesh
// vertex k is coarse[k]; (id, slot) pairs, positions and radii.
CoupledModel::Grains CoupledModel::grains_in_id_order(const ParticleStore& P) {
  Grains g;
  for (std::size_t i = 0; i < P.size(); ++i)
    (P.kind[i] == Kind::Fine ? g.fines : g.coarse).push_back({P.id[i], static_cast<std::uint32_t>(i)});
  std::sort(g.coarse.begin(), g.coarse.end());
  std::sort(g.fines.begin(), g.fines.end());
  for (const auto& [id, i] : g.coarse) {
    g.vx.push_back(P.x[i]);
    g.vr.push_back(P.r[i]);
  }
  for (const auto& [id, i] : g.fines) {
    g.fx.push_back(P.x[i]);
    g.fr.push_back(P.r[i]);
  }
  return g;
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

FluidProfile CoupledModel::profile() const {
  FluidProfile p = profile_;
  const auto& t = dfm_.solver().total_times();
  p.analyze = t.analyze;
  p.assemble = t.assemble;
  p.factorize = t.factorize;
  p.linear = t.solve;
  return p;
}

void CoupledModel::fluid_update(bool rebuild) {
  const auto t0 = std::chrono::steady_clock::now();
  const ParticleStore& P = dem_.particles;
  const Grains g = grains_in_id_order(P);
  profile_.grains += seconds_since(t0);
  const auto& coarse = g.coarse;
  const auto& fines = g.fines;
  const std::vector<Vec3>& vx = g.vx;
  const std::vector<double>& vr = g.vr;
  const std::vector<Vec3>& fx = g.fx;
  const std::vector<double>& fr = g.fr;
  const bool same_vertices = dfm_.mesh().particle_vertices == static_cast<int>(vx.size());
  if (rebuild || !same_vertices || dfm_.mesh().cell_count() == 0) {
    if (container_of_) dfm_.set_container(container_of_());
    dfm_.rebuild(vx, vr, fx, fr);
    ++stats_.rebuilds;
  } else {
    dfm_.move(vx, fx, fr);
  }
  {
    const fluid::UpdateTimings& ut = dfm_.timings();
    profile_.triangulate += ut.triangulate;
    profile_.geometry += ut.geometry;
    profile_.fines += ut.fines;
    profile_.network += ut.network;
  }
  const bool resistance = opt_.drag == DragModel::Resistance;
  const fluid::FinesBooking& fb = dfm_.fines();
  const bool parts = fb.part_start.size() == fines.size() + 1;
  const std::vector<int>& cell = dfm_.fine_cells();
  // The cells' resistance (the medium's; the solve leaves it unchanged).
  auto tp = std::chrono::steady_clock::now();
  const fluid::DfmFluid::Resistance res = resistance ? dfm_.resistance() : fluid::DfmFluid::Resistance{};
  profile_.exchange += seconds_since(tp);
  const double dt_f = opt_.fluid_every * dem_.dt();
  stats_.last_solve = dfm_.solve(bc_, dt_f);
  profile_.solve += dfm_.timings().solve;
  tp = std::chrono::steady_clock::now();
  stats_.flow_iterations += stats_.last_solve.flow_iterations;
  stats_.flow_iterations_max = std::max(stats_.flow_iterations_max, stats_.last_solve.flow_iterations);
  cv_ = dfm_.velocities(bc_);
  const fluid::CellVelocities& cv = cv_;
  const bool need_grad = resistance || opt_.fines_pressure_force || dfm_.setup().options.force != fluid::ForceModel::Plain;
  const std::vector<Vec3> grad = need_grad ? dfm_.cell_gradients(bc_) : std::vector<Vec3>{};
  std::vector<Vec3> by_cell;
  std::vector<Vec3> fp = dfm_.coarse_forces(bc_, grad, resistance ? &by_cell : nullptr);
  const std::size_t nid = static_cast<std::size_t>(P.next_id());
  u_by_id_.assign(nid, Vec3{});
  fp_by_id_.assign(nid, Vec3{});
  phi_by_id_.assign(nid, 1.0);
  a_by_id_.assign(resistance ? nid : 0, 0.0);
  b_by_id_.assign(resistance ? nid : 0, 0.0);
  const std::vector<double>& phi = dfm_.medium().porosity;
  profile_.fields += seconds_since(tp);
  tp = std::chrono::steady_clock::now();
  if (resistance) share_exchange(g, res, grad, by_cell, fp);
  profile_.exchange += seconds_since(tp);
  tp = std::chrono::steady_clock::now();
  Vec3 fc{};
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    fp_by_id_[coarse[k].first] = fp[k];
    fc += fp[k];
  }
  stats_.force_coarse = fc;
  for (std::size_t k = 0; k < fines.size(); ++k) {
    const int c = cell[k];
    if (c < 0) continue;
    const std::size_t id = static_cast<std::size_t>(fines[k].first);
    const bool spread = resistance && parts && fb.part_start[k + 1] - fb.part_start[k] > 1;
    u_by_id_[id] = spread && a_by_id_[id] > 0 ? fine_u_[id] : cv.interstitial[c];
    phi_by_id_[id] = std::clamp(phi[c], 1e-3, 1.0);
    if ((opt_.fines_pressure_force || resistance) && !grad.empty()) {
      if (resistance && parts) {  // -V grad p over the parts inside the hull
        Vec3 f{};
        for (int q = fb.part_start[k]; q < fb.part_start[k + 1]; ++q) f -= fb.part_volume[q] * grad[fb.part_cell[q]];
        fp_by_id_[id] = f;
      } else {
        const double r = fr[k];
        fp_by_id_[id] = (-4.0 / 3.0 * std::numbers::pi * r * r * r) * grad[c];
      }
    }
    if (resistance) fp_by_id_[id] += fine_rest_[id];
  }
  refresh_particle_terms();
  profile_.particles += seconds_since(tp);
  updated_at_ = dem_steps_;
  ++stats_.fluid_steps;
  stats_.last_update_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats_.fluid_wall_s += stats_.last_update_s;
}

// Per cell, from the exchange D_c the network realizes: the grains' share of
// its solid surface, the coefficient kappa_c of their velocity-dependent
// parts and the held rest (docs/theory/coupling.md §3).
CoupledModel::CellExchange CoupledModel::cell_exchange(const Grains& g, const fluid::DfmFluid::Resistance& res,
                                                      const std::vector<Vec3>& D) const {
  const ParticleStore& P = dem_.particles;
  const auto& coarse = g.coarse;
  const auto& fines = g.fines;
  const fluid::TetMesh& m = dfm_.mesh();
  const int nc = m.cell_count();
  const fluid::CellVelocities& cv = cv_;
  const auto& vs = dfm_.cells().vertex_surface;
  CellExchange x;
  std::vector<Vec3> W(nc);
  std::vector<double>& S = x.share;
  std::vector<double>& S_coarse = x.share_coarse;
  S.assign(nc, 0.0);
  S_coarse.assign(nc, 0.0);
  const auto add = [&](int c, double surface, const Vec3& velocity, bool is_coarse) {
    if (!(surface > 0) || !(res.surface[c] > 0)) return;
    const double share = surface / res.surface[c];
    const Vec3 w = cv.interstitial[c] - velocity;
    W[c] += (share * (1.0 + res.inertial[c] * norm(w))) * w;
    S[c] += share;
    if (is_coarse) S_coarse[c] += share;
  };
  for (int c = 0; c < nc; ++c)
    for (int k = 0; k < 4; ++k) {
      const int v = m.cells[c][k];
      if (v < m.particle_vertices) add(c, vs[c][k], P.v[coarse[v].second], true);
    }
  for (const auto& f : dfm_.cells().foreign)
    if (f.vertex < m.particle_vertices) add(f.cell, f.surface, P.v[coarse[f.vertex].second], true);
  for (std::size_t k = 0; k < fines.size(); ++k) {
    const Vec3& vk = P.v[fines[k].second];
    for_each_part(dfm_.fines(), dfm_.fine_cells(), g.fr, k, [&](int c, double surface) { add(c, surface, vk, false); });
  }
  // kappa_c = lambda_c k_c (k_c = res.linear, the cell's Kozeny-Carman or
  // Ergun coefficient), lambda_c the least-squares ratio of the exchange to
  // the law over the cell and its face neighbours,
  //   lambda_c = max(0, sum D . W) / sum k |W|^2.
  // Cell by cell, D_c scatters about the law (the pressure force on the
  // coarse sectors of a cell may exceed the drop across it) and a
  // projection clamped at zero overstated kappa: on ch3 the fines' part
  // was 3.5x their net force, held back by an opposite rest.
  std::vector<double> num(nc, 0.0), den(nc, 0.0);
  for (int c = 0; c < nc; ++c) {
    num[c] = dot(D[c], W[c]);
    den[c] = res.linear[c] * dot(W[c], W[c]);
  }
  std::vector<double>& kappa = x.kappa;
  std::vector<Vec3>& rest = x.rest;
  kappa.assign(nc, 0.0);
  rest.assign(nc, Vec3{});
  for (int c = 0; c < nc; ++c) {
    double sn = num[c], sd = den[c];
    for (int i = 0; i < 4; ++i)
      if (const int nb = m.neighbour[c][i]; nb >= 0) {
        sn += num[nb];
        sd += den[nb];
      }
    // Still water: the Kozeny-Carman/Ergun coefficient of the cell itself.
    const double lambda = sd > 0 ? std::clamp(sn / sd, 0.0, kMaxResistanceRatio) : 1.0;
    kappa[c] = lambda * res.linear[c];
    // What the grains' velocity-dependent parts leave of S_c D_c (the
    // share of the cell's solid surface that belongs to grains): held for
    // the fluid step and given to the cell's coarse grains, the skeleton
    // whose shape makes the pressure field scatter; to its fines only
    // where no grain of the skeleton touches the cell. A drifting fine
    // thus feels its relative velocity alone and moves with the water
    // when nothing else acts on it.
    rest[c] = S[c] * D[c] - kappa[c] * W[c];
  }
  const std::vector<Vec3> pending = hand_over(m, S, D);
  for (int c = 0; c < nc; ++c)
    if (S[c] > 0) rest[c] += pending[c];
  return x;
}

// One momentum exchange (drag = "resistance", docs/theory/coupling.md):
// each grain takes its wetted-surface share s_k of its cell's exchange at
// its own velocity relative to the cell's water, w_k = v - V_k, as
// s_k kappa_c (1 + b |w_k|) w_k, evaluated at every DEM step (a fine in
// one cell) or linearized about its velocity now (coarse grains and fines
// spread over cells); the cells' held rest goes to their coarse grains. At
// the fluid step the grains of a cell receive exactly its exchange.
void CoupledModel::share_exchange(const Grains& g, const fluid::DfmFluid::Resistance& res,
                                  const std::vector<Vec3>& grad, const std::vector<Vec3>& by_cell,
                                  std::vector<Vec3>& fp) {
  const ParticleStore& P = dem_.particles;
  const auto& coarse = g.coarse;
  const auto& fines = g.fines;
  const std::vector<double>& fr = g.fr;
  const fluid::TetMesh& m = dfm_.mesh();
  const int nc = m.cell_count();
  const fluid::FinesBooking& fb = dfm_.fines();
  const bool parts = fb.part_start.size() == fines.size() + 1;
  const std::vector<int>& cell = dfm_.fine_cells();
  const fluid::CellVelocities& cv = cv_;
  const std::size_t nid = static_cast<std::size_t>(P.next_id());
  const auto& vs = dfm_.cells().vertex_surface;
  const CellExchange x = cell_exchange(g, res, dfm_.drag_exchange(bc_, grad, by_cell));
  const std::vector<double>& kappa = x.kappa;
  const std::vector<double>& S = x.share;
  const std::vector<double>& S_coarse = x.share_coarse;
  const std::vector<Vec3>& rest = x.rest;
  // A coarse grain spans many cells: its velocity-dependent part,
  // sum_c s_c kappa_c (1 + b_c |w_c|) (v_c - v), is linearized about its
  // velocity now into A (U - v), A = sum_c s_c kappa_c (1 + b_c |w_c|),
  // U = sum_c s_c kappa_c (1 + b_c |w_c|) v_c / A, and evaluated at every
  // DEM step with the grain's current velocity, capped like the fines' at
  // m / dt (a velocity-proportional force held for a whole fluid step is
  // unstable where A dt_f > 2 m: grains against the walls, in cells of
  // small permeability); the rest of the exchange is held.
  const std::size_t nv = coarse.size();
  std::vector<double> a_coarse(nv, 0.0);
  std::vector<Vec3> au_coarse(nv);
  const auto take = [&](int c, int v, double surface) {
    if (v >= m.particle_vertices || !(surface > 0) || !(res.surface[c] > 0)) return;
    const double share = surface / res.surface[c];
    const Vec3 w = cv.interstitial[c] - P.v[coarse[v].second];
    const double a = share * kappa[c] * (1.0 + res.inertial[c] * norm(w));
    a_coarse[v] += a;
    au_coarse[v] += a * cv.interstitial[c];
    if (S_coarse[c] > 0) fp[v] += (share / S_coarse[c]) * rest[c];
  };
  for (int c = 0; c < nc; ++c)
    for (int k = 0; k < 4; ++k) take(c, m.cells[c][k], vs[c][k]);  // the cell's own vertex spheres
  for (const auto& f : dfm_.cells().foreign) take(f.cell, f.vertex, f.surface);  // spheres reaching in
  for (std::size_t v = 0; v < nv; ++v) {
    const auto id = static_cast<std::size_t>(coarse[v].first);
    a_by_id_[id] = a_coarse[v];
    b_by_id_[id] = 0.0;  // the inertial factor is in a
    if (a_coarse[v] > 0) u_by_id_[id] = au_coarse[v] / a_coarse[v];
  }
  // A fine's share of each cell it overlaps is its surface booked there
  // (fluid::FinesBooking), so that the shares of every cell's solids add
  // up to one. Within one cell its inertial factor is evaluated at every
  // DEM step (b); across several, as for the coarse, at its velocity now.
  fine_rest_.assign(nid, Vec3{});
  fine_u_.assign(nid, Vec3{});
  for (std::size_t k = 0; k < fines.size(); ++k) {
    const std::size_t id = static_cast<std::size_t>(fines[k].first);
    const int c = cell[k];
    const int p0 = parts ? fb.part_start[k] : 0, p1 = parts ? fb.part_start[k + 1] : 0;
    if (p1 - p0 > 1) {
      const Vec3& vk = P.v[fines[k].second];
      double a = 0;
      Vec3 au{}, fr_rest{};
      for (int q = p0; q < p1; ++q) {
        const int cq = fb.part_cell[q];
        if (!(res.surface[cq] > 0)) continue;
        const double share = fb.part_surface[q] / res.surface[cq];
        const double aq = share * kappa[cq] * (1.0 + res.inertial[cq] * norm(cv.interstitial[cq] - vk));
        a += aq;
        au += aq * cv.interstitial[cq];
        if (!(S_coarse[cq] > 0) && S[cq] > 0) fr_rest += (share / S[cq]) * rest[cq];
      }
      a_by_id_[id] = a;
      b_by_id_[id] = 0.0;
      fine_rest_[id] = fr_rest;
      if (a > 0) fine_u_[id] = au / a;
      continue;
    }
    if (c < 0 || !(res.surface[c] > 0) || (parts && p1 == p0)) continue;  // no cell, or wholly outside the hull
    const double r = fr[k];
    const double surface = parts ? fb.part_surface[p0] : 4.0 * std::numbers::pi * r * r;
    const double share = surface / res.surface[c];
    a_by_id_[id] = share * kappa[c];
    b_by_id_[id] = res.inertial[c];
    if (!(S_coarse[c] > 0) && S[c] > 0) fine_rest_[id] = (share / S[c]) * rest[c];
  }
}

void CoupledModel::refresh_particle_terms() {
  const ParticleStore& P = dem_.particles;
  const Vec3 g = dem_.settings.gravity;
  const std::size_t nid = u_by_id_.size();
  f_base_by_id_.assign(nid, Vec3{});
  FineArrays& F = fines_;
  F = FineArrays{};
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto id = static_cast<std::size_t>(P.id[i]);
    if (id >= nid) continue;
    const double r = P.r[i];
    Vec3 f = opt_.buoyancy ? buoyancy(opt_.fluid.density, 4.0 / 3.0 * std::numbers::pi * r * r * r, g) : Vec3{};
    const bool coarse_resistance = P.kind[i] != Kind::Fine && opt_.drag == DragModel::Resistance &&
                                   id < a_by_id_.size() && a_by_id_[id] > 0;
    if (P.kind[i] == Kind::Fine || coarse_resistance) {
      f += fp_by_id_[id];  // pressure-gradient force (0 unless fines_pressure_force)
      const DragModel law = opt_.drag == DragModel::Resistance ? DragModel::DiFelice : opt_.drag;
      const DragCoefficients c = drag_coefficients(law, opt_.fluid, 2 * r, phi_by_id_[id]);
      F.id.push_back(P.id[i]);
      F.k.push_back(c.k);
      F.c0.push_back(c.c0);
      F.coef.push_back(c.coef);
      F.ln_phi.push_back(c.ln_phi);
      F.phi_37.push_back(c.phi_37);
      F.s_max.push_back(P.m[i] / dem_.dt());  // stability cap of the explicit drag (drag.hpp)
      F.ux.push_back(u_by_id_[id].x);
      F.uy.push_back(u_by_id_[id].y);
      F.uz.push_back(u_by_id_[id].z);
      F.a.push_back(id < a_by_id_.size() ? a_by_id_[id] : 0.0);
      F.b.push_back(id < b_by_id_.size() ? b_by_id_[id] : 0.0);
      F.coarse.push_back(coarse_resistance ? 1 : 0);
    } else {
      f += fp_by_id_[id];
    }
    f_base_by_id_[id] = f;
  }
  const std::size_t n = F.id.size();
  for (auto* v : {&F.wx, &F.wy, &F.wz, &F.fx, &F.fy, &F.fz, &F.re}) v->assign(n, 0.0);
  mapped_permutations_ = ~std::uint64_t{0};  // map_slots() at the next step
}

void CoupledModel::map_slots() {
  const ParticleStore& P = dem_.particles;
  FineArrays& F = fines_;
  // Drop removed fines (keeping the order), find the others' slots.
  std::size_t kept = 0;
  F.slot.resize(F.id.size());
  for (std::size_t j = 0; j < F.id.size(); ++j) {
    const std::int64_t i = P.index_of(F.id[j]);
    if (i < 0) continue;
    for (auto* v : {&F.k, &F.c0, &F.coef, &F.ln_phi, &F.phi_37, &F.s_max, &F.ux, &F.uy, &F.uz, &F.a, &F.b})
      (*v)[kept] = (*v)[j];
    F.coarse[kept] = F.coarse[j];
    F.id[kept] = F.id[j];
    F.slot[kept] = static_cast<std::uint32_t>(i);
    ++kept;
  }
  for (auto* v : {&F.k, &F.c0, &F.coef, &F.ln_phi, &F.phi_37, &F.s_max, &F.ux, &F.uy, &F.uz, &F.a, &F.b, &F.wx, &F.wy,
                  &F.wz, &F.fx, &F.fy, &F.fz, &F.re})
    v->resize(kept);
  F.id.resize(kept);
  F.slot.resize(kept);
  F.coarse.resize(kept);
  fines_pressure_sum_ = Vec3{};
  for (std::size_t j = 0; j < F.id.size(); ++j) {
    const auto id = static_cast<std::size_t>(F.id[j]);
    if (!F.coarse[j] && id < fp_by_id_.size()) fines_pressure_sum_ += fp_by_id_[id];
  }
  // The coarse grains' held forces (pressure and the held part of the exchange).
  coarse_held_sum_ = Vec3{};
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto id = static_cast<std::size_t>(P.id[i]);
    if (P.kind[i] != Kind::Fine && id < fp_by_id_.size()) coarse_held_sum_ += fp_by_id_[id];
  }
  f_base_slot_.assign(P.size(), Vec3{});
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto id = static_cast<std::size_t>(P.id[i]);
    if (id < f_base_by_id_.size()) f_base_slot_[i] = f_base_by_id_[id];
  }
  mapped_permutations_ = P.permutation_count();
  mapped_size_ = P.size();
}

void CoupledModel::apply_fluid_forces() {
  const auto t0 = std::chrono::steady_clock::now();
  ParticleStore& P = dem_.particles;
  P.external_forces_active = true;
  if (P.permutation_count() != mapped_permutations_ || P.size() != mapped_size_) map_slots();
  std::copy(f_base_slot_.begin(), f_base_slot_.end(), P.f_ext.begin());
  FineArrays& F = fines_;
  const std::size_t n = F.slot.size();
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3& v = P.v[F.slot[j]];
    F.wx[j] = F.ux[j] - v.x;
    F.wy[j] = F.uy[j] - v.y;
    F.wz[j] = F.uz[j] - v.z;
  }
  if (opt_.drag == DragModel::Resistance) {
    resistance_forces(n, {F.wx.data(), F.wy.data(), F.wz.data(), F.a.data(), F.b.data(), F.k.data(), F.s_max.data()},
                      F.fx.data(), F.fy.data(), F.fz.data(), F.re.data());
  } else {
    drag_forces(n, {F.wx.data(), F.wy.data(), F.wz.data(), F.k.data(), F.c0.data(), F.coef.data(), F.ln_phi.data(),
                    F.phi_37.data(), F.s_max.data()},
                F.fx.data(), F.fy.data(), F.fz.data(), F.re.data());
  }
  double re_max = 0, re_sum = 0;
  Vec3 drag_sum{}, coarse_sum{};
  std::size_t n_fines = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3 fd{F.fx[j], F.fy[j], F.fz[j]};
    P.f_ext[F.slot[j]] += fd;
    if (F.coarse[j]) {
      coarse_sum += fd;
      continue;
    }
    drag_sum += fd;
    re_max = std::max(re_max, F.re[j]);
    re_sum += F.re[j];
    ++n_fines;
  }
  stats_.force_fines = drag_sum + fines_pressure_sum_;
  stats_.force_coarse = coarse_held_sum_ + coarse_sum;
  stats_.re_max = re_max;
  stats_.re_mean = n_fines ? re_sum / n_fines : 0.0;
  stats_.drag_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

CoupledModel::State CoupledModel::state() const {
  return {dem_steps_, updated_at_, stats_, bc_, u_by_id_, fp_by_id_, phi_by_id_, a_by_id_, b_by_id_};
}

void CoupledModel::restore(const State& s) {
  dem_steps_ = s.dem_steps;
  updated_at_ = s.updated_at;
  stats_ = s.stats;
  bc_ = s.bc;
  u_by_id_ = s.u_by_id;
  fp_by_id_ = s.fp_by_id;
  phi_by_id_ = s.phi_by_id;
  a_by_id_ = s.a_by_id;
  b_by_id_ = s.b_by_id;
  refresh_particle_terms();
  if (dfm_.mesh().cell_count() > 0) cv_ = dfm_.velocities(bc_);
}

void CoupledModel::step() {
  if (fluid_due()) {
    const std::uint64_t fluid_step = dem_steps_ / opt_.fluid_every;
    fluid_update(fluid_step % opt_.remesh_every == 0);
  }
  apply_fluid_forces();
  dem_.step();
  ++dem_steps_;
}

void CoupledModel::run(std::uint64_t dem_steps) {
  for (std::uint64_t s = 0; s < dem_steps; ++s) step();
}

}  // namespace dfmdem
