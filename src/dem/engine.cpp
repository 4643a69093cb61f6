#include "dem/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <omp.h>

#include "dem/contact_law.hpp"

namespace dfmdem {

// ---------------------------------------------------------------- set-up

void DemEngine::prepare() {
  if (materials.empty()) throw std::invalid_argument("DemEngine: no materials defined");
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.mat[i] >= materials.size())
      throw std::invalid_argument(fmt::format("particle {} uses material {}, but only {} are defined",
                                              particles.id[i], particles.mat[i], materials.size()));
  for (const auto& w : walls)
    if (w.material >= materials.size())
      throw std::invalid_argument(fmt::format("wall '{}' uses material {}, but only {} are defined",
                                              w.name, w.material, materials.size()));
  if (settings.threads < 1) throw std::invalid_argument("threads must be >= 1");
  if (!(settings.skin >= 0)) throw std::invalid_argument("neighbour skin must be >= 0 m (0: automatic)");
  if (settings.skin == 0 && particles.size() > 0)  // automatic: 20 % of the smallest radius
    settings.skin = 0.2 * *std::min_element(particles.r.begin(), particles.r.end());
  table_ = ContactTable(materials);

  // Global viscous damping, eta = zeta_g (d / V^(1/3)) sqrt(8 m k) (SPEC §3.5).
  double V = settings.model_volume;
  if (V <= 0 && particles.size() > 0) {
    Vec3 lo = particles.x[0], hi = particles.x[0];
    for (std::size_t i = 0; i < particles.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], particles.x[i][k] - particles.r[i]);
        hi[k] = std::max(hi[k], particles.x[i][k] + particles.r[i]);
      }
    V = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  }
  const double cbrtV = V > 0 ? std::cbrt(V) : 1.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double k = materials[particles.mat[i]].kn;
    const double d = 2 * particles.r[i];
    particles.eta[i] = settings.damping_fraction * (d / cbrtV) * std::sqrt(8.0 * particles.m[i] * k);
  }
  prepared_ = true;
  needs_rebuild_ = true;
  refresh_time_step();
}

TimeStepLimit DemEngine::time_step_limit() const {
  // Lightest particle of each (material, kind) class.
  std::map<std::pair<int, int>, double> lightest;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const auto key = std::make_pair<int, int>(particles.mat[i], static_cast<int>(particles.kind[i]));
    auto [it, fresh] = lightest.try_emplace(key, particles.m[i]);
    if (!fresh) it->second = std::min(it->second, particles.m[i]);
  }
  auto name = [&](const std::pair<int, int>& c) {
    return fmt::format("{} {}", materials[c.first].name, kind_name(static_cast<Kind>(c.second)));
  };
  auto limit = [](double m, const ContactParams& p) {
    if (!(p.kn > 0)) return std::numeric_limits<double>::infinity();
    // Central differences on a damped oscillator: dt < 2/w (sqrt(1 + z^2) - z).
    return 2.0 * std::sqrt(m / p.kn) * (std::sqrt(1.0 + p.zeta * p.zeta) - p.zeta);
  };
  TimeStepLimit best{std::numeric_limits<double>::infinity(), "none"};
  for (auto a = lightest.begin(); a != lightest.end(); ++a) {
    for (auto b = a; b != lightest.end(); ++b) {
      const double dt = limit(std::min(a->second, b->second), table_(a->first.first, b->first.first));
      if (dt < best.dt_crit) best = {dt, name(a->first) + " - " + name(b->first)};
    }
    for (const auto& w : walls) {
      const double dt = limit(a->second, table_(a->first.first, w.material));
      if (dt < best.dt_crit) best = {dt, name(a->first) + " - wall '" + w.name + "'"};
    }
  }
  return best;
}

void DemEngine::refresh_time_step() {
  const TimeStepLimit lim = time_step_limit();
  if (settings.dt <= 0) {
    if (!std::isfinite(lim.dt_crit))
      throw std::invalid_argument("dt = auto needs at least one particle with a stiffness > 0");
    settings.dt = 0.1 * lim.dt_crit;
  } else if (settings.dt > lim.dt_crit) {
    throw std::invalid_argument(fmt::format(
        "time step dt = {:.4g} s exceeds the stability limit {:.4g} s of the pair {} "
        "(2 sqrt(m_light / k_n)); use dt <= {:.4g} s or dt = auto",
        settings.dt, lim.dt_crit, lim.pair, lim.dt_crit));
  }
}

// ---------------------------------------------------------------- lists

namespace {

// Touching contacts of one list, regrouped per build-time slot of their first particle.
struct History {
  std::vector<std::uint32_t> start;
  std::vector<std::int64_t> other;  // partner id (pairs) or wall index (walls)
  std::vector<Vec3> ft;
  std::vector<std::uint8_t> state;

  bool find(std::size_t row, std::int64_t key, Vec3& f, std::uint8_t& s) const {
    if (row + 1 >= start.size()) return false;
    for (std::uint32_t q = start[row]; q < start[row + 1]; ++q)
      if (other[q] == key) {
        f = ft[q];
        s = state[q];
        return true;
      }
    return false;
  }
};

}  // namespace

void DemEngine::rebuild() {
  const std::size_t n = particles.size();
  // 1. History of the old lists, keyed by stable ids.
  const std::size_t nold = build_ids_.size();
  std::vector<std::int64_t> row_of_id(particles.next_id(), -1);  // id -> old row
  for (std::size_t a = 0; a < nold; ++a) row_of_id[build_ids_[a]] = static_cast<std::int64_t>(a);
  History ph, wh;
  ph.start.assign(nold + 1, 0);
  wh.start.assign(nold + 1, 0);
  if (nold > 0 && pairs_.start.size() == nold + 1) {
    for (std::size_t a = 0; a < nold; ++a) {
      for (std::uint32_t e = pairs_.start[a]; e < pairs_.start[a + 1]; ++e)
        if (state_[e]) {
          ph.other.push_back(build_ids_[pairs_.j[e]]);
          ph.ft.push_back(ft_[e]);
          ph.state.push_back(state_[e]);
        }
      ph.start[a + 1] = static_cast<std::uint32_t>(ph.other.size());
    }
    // Wall entries are sorted by particle.
    std::size_t e = 0;
    for (std::size_t a = 0; a < nold; ++a) {
      for (; e < wl_i_.size() && wl_i_[e] == a; ++e)
        if (wstate_[e]) {
          wh.other.push_back(wl_w_[e]);
          wh.ft.push_back(wft_[e]);
          wh.state.push_back(wstate_[e]);
        }
      wh.start[a + 1] = static_cast<std::uint32_t>(wh.other.size());
    }
  }

  // 2. Spatial re-sort for memory locality.
  if (settings.sort_every > 0 && builds_ % settings.sort_every == 0 && n > 1) {
    const double rmin = *std::min_element(particles.r.begin(), particles.r.end());
    particles.permute(spatial_order(particles.x, 2.6 * rmin + settings.skin));
  }

  // 3. New pair list, history carried over by id.
  list_extra_ = settings.skin + table_.max_bond_range();
  build_pairs(particles.x, particles.r, list_extra_, settings.threads, pairs_);
  const std::size_t np = pairs_.pairs();
  ft_.assign(np, Vec3{});
  state_.assign(np, 0);
  if (!ph.other.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t ai = row_of_id[particles.id[i]];
      for (std::uint32_t e = pairs_.start[i]; e < pairs_.start[i + 1]; ++e) {
        const std::uint32_t j = pairs_.j[e];
        const std::int64_t aj = row_of_id[particles.id[j]];
        Vec3 f;
        std::uint8_t s = 0;
        if (ai >= 0 && ph.find(ai, particles.id[j], f, s)) {
          ft_[e] = f;
          state_[e] = s;
        } else if (aj >= 0 && ph.find(aj, particles.id[i], f, s)) {
          ft_[e] = -f;  // stored as the force on the other particle
          state_[e] = s;
        }
      }
    }
  }

  // 4. New wall list.
  wl_i_.clear();
  wl_w_.clear();
  std::vector<Vec3> wft;
  std::vector<std::uint8_t> wst;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t ai = row_of_id.empty() ? -1 : row_of_id[particles.id[i]];
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const WallPoint p = wall_closest(walls[w], particles.x[i]);
      if (p.dist < particles.r[i] + settings.skin) {
        wl_i_.push_back(static_cast<std::uint32_t>(i));
        wl_w_.push_back(static_cast<std::uint16_t>(w));
        Vec3 f;
        std::uint8_t s = 0;
        if (ai >= 0) wh.find(ai, static_cast<std::int64_t>(w), f, s);
        wft.push_back(f);
        wst.push_back(s);
      }
    }
  }
  wft_.swap(wft);
  wstate_.swap(wst);

  // 5. Reference state for the rebuild trigger.
  build_ids_ = particles.id;
  r_build_ = particles.r;
  walls_build_ = walls;
  max_disp_ = 0;
  ++builds_;
  needs_rebuild_ = false;
  partition_rows();
}

void DemEngine::partition_rows() {
  const int T = settings.threads;
  const std::size_t n = particles.size();
  row_lo_.assign(T + 1, n);
  row_lo_[0] = 0;
  // Balance threads by work: one unit per particle plus one per list entry.
  const double total = static_cast<double>(n + pairs_.pairs());
  std::size_t i = 0;
  for (int t = 1; t < T; ++t) {
    const double target = total * t / T;
    while (i < n && static_cast<double>(i + pairs_.start[i]) < target) ++i;
    row_lo_[t] = i;
  }
  // Wall entries are sorted by particle: each thread takes those of its rows.
  wall_lo_.assign(T + 1, wl_i_.size());
  for (int t = 0; t < T; ++t)
    wall_lo_[t] = static_cast<std::size_t>(
        std::lower_bound(wl_i_.begin(), wl_i_.end(), static_cast<std::uint32_t>(row_lo_[t])) - wl_i_.begin());
  deferred_.resize(T);
  wall_force_buf_.assign(T, std::vector<Vec3>(walls.size()));
  wall_count_buf_.assign(T, std::vector<std::size_t>(walls.size()));
}

// ---------------------------------------------------------------- forces

template <bool kDashpot, bool kDefer>
void DemEngine::pair_kernel(std::size_t lo, std::size_t hi, std::vector<DeferredForce>* deferred) {
  const Vec3* x = particles.x.data();
  const Vec3* v = particles.v.data();
  const Vec3* w = particles.w.data();
  const double* r = particles.r.data();
  const double* m = particles.m.data();
  const std::uint16_t* mat = particles.mat.data();
  const std::uint32_t* J = pairs_.j.data();
  const std::uint32_t* S = pairs_.start.data();
  Vec3* F = particles.f.data();
  Vec3* Tq = particles.t.data();
  Vec3* ft = ft_.data();
  std::uint8_t* st = state_.data();
  const double dt = settings.dt;
  for (std::size_t i = lo; i < hi; ++i) {
    const Vec3 xi = x[i];
    const double ri = r[i];
    Vec3 Fi, Ti;
    for (std::uint32_t e = S[i]; e < S[i + 1]; ++e) {
      const std::uint32_t j = J[e];
      const Vec3 d = x[j] - xi;
      const double d2 = norm2(d);
      const double rs = ri + r[j];
      if (d2 >= rs * rs && !(st[e] & kBonded)) {
        if (st[e]) {
          st[e] = 0;
          ft[e] = Vec3{};
        }
        continue;
      }
      const double dist = std::sqrt(d2);
      const Vec3 nrm = d * (1.0 / dist);
      const Vec3 vrel = v[j] - v[i] - cross(ri * w[i] + r[j] * w[j], nrm);
      const double meff = kDashpot ? m[i] * m[j] / (m[i] + m[j]) : 0.0;
      Vec3 fb;
      if (!linear_contact(table_(mat[i], mat[j]), nrm, rs - dist, vrel, meff, dt, ft[e], st[e], fb))
        continue;
      const Vec3 tq = -cross(nrm, ft[e]);
      if (kDefer && (j < lo || j >= hi)) {
        deferred->push_back({j, fb, r[j] * tq});  // another thread owns j
      } else {
        F[j] += fb;
        Tq[j] += r[j] * tq;
      }
      Fi -= fb;
      Ti += ri * tq;
    }
    F[i] += Fi;
    Tq[i] += Ti;
  }
}

void DemEngine::wall_kernel(std::size_t lo, std::size_t hi, Vec3* wall_force, std::size_t* wall_count) {
  const double dt = settings.dt;
  Vec3* F = particles.f.data();
  Vec3* Tq = particles.t.data();
  for (std::size_t e = lo; e < hi; ++e) {
    const std::uint32_t i = wl_i_[e];
    const Wall& wall = walls[wl_w_[e]];
    const double ri = particles.r[i];
    WallPoint p;
    if (const auto* pl = std::get_if<PlaneGeom>(&wall.geom)) {  // the common case, inline
      p.dist = dot(particles.x[i] - pl->point, pl->normal);
      p.n = -pl->normal;
      p.vel = wall.velocity;
    } else {
      p = wall_closest(wall, particles.x[i]);
    }
    if (p.dist >= ri) {  // no contact (walls carry no bonds)
      if (wstate_[e]) {
        wstate_[e] = 0;
        wft_[e] = Vec3{};
      }
      continue;
    }
    const Vec3 vrel = p.vel - particles.v[i] - ri * cross(particles.w[i], p.n);
    Vec3 fb;
    if (!linear_contact(table_(particles.mat[i], wall.material), p.n, ri - p.dist, vrel,
                        particles.m[i], dt, wft_[e], wstate_[e], fb))
      continue;
    F[i] -= fb;
    Tq[i] -= ri * cross(p.n, wft_[e]);
    wall_force[wl_w_[e]] += fb;
    ++wall_count[wl_w_[e]];
  }
}

void DemEngine::sum_wall_forces() {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    walls[w].force = Vec3{};
    walls[w].contacts = 0;
    for (std::size_t t = 0; t < wall_force_buf_.size(); ++t) {
      walls[w].force += wall_force_buf_[t][w];
      walls[w].contacts += wall_count_buf_[t][w];
    }
  }
}

// ---------------------------------------------------------------- integration

namespace {

// Leapfrog update of particles [lo, hi): returns max |v|^2 after the update.
// kDamp: global viscous damping on. kExt: add the external forces f_ext.
template <bool kDamp, bool kExt>
double integrate_range(ParticleStore& P, std::size_t lo, std::size_t hi, double dt, const Vec3& g) {
  Vec3* __restrict x = P.x.data();
  Vec3* __restrict v = P.v.data();
  Vec3* __restrict w = P.w.data();
  Vec3* __restrict F = P.f.data();
  Vec3* __restrict Tq = P.t.data();
  const Vec3* __restrict fext = P.f_ext.data();
  const double* __restrict inv_m = P.inv_m.data();
  const double* __restrict inv_I = P.inv_I.data();
  const double* __restrict eta = P.eta.data();
  const double gx = g.x, gy = g.y, gz = g.z;
  double vmax2a = 0, vmax2b = 0;  // two chains: max is exact in any order
  for (std::size_t i = lo; i < hi; ++i) {
    // Central-difference viscous damping: m dv/dt = F - eta (v_old + v_new) / 2.
    const double im = inv_m[i];
    double k1 = 1.0, k2 = 1.0;
    if constexpr (kDamp) {
      const double c = 0.5 * eta[i] * im * dt;
      k2 = 1.0 / (1.0 + c);
      k1 = (1.0 - c) * k2;
    }
    Vec3 Fi = F[i];
    if constexpr (kExt) Fi += fext[i];
    const double free = im > 0 ? dt * k2 : 0.0;  // fixed particles feel no gravity
    const double a = im * dt * k2;
    const double vx = k1 * v[i].x + a * Fi.x + free * gx;
    const double vy = k1 * v[i].y + a * Fi.y + free * gy;
    const double vz = k1 * v[i].z + a * Fi.z + free * gz;
    v[i] = {vx, vy, vz};
    x[i] = {x[i].x + dt * vx, x[i].y + dt * vy, x[i].z + dt * vz};
    const double b = dt * inv_I[i] * k2;
    w[i] = {k1 * w[i].x + b * Tq[i].x, k1 * w[i].y + b * Tq[i].y, k1 * w[i].z + b * Tq[i].z};
    const double v2 = vx * vx + vy * vy + vz * vz;
    if (i & 1) vmax2a = std::max(vmax2a, v2);
    else vmax2b = std::max(vmax2b, v2);
  }
  const double vmax2 = std::max(vmax2a, vmax2b);
  return vmax2;
}

}  // namespace

using IntegrateFn = double (*)(ParticleStore&, std::size_t, std::size_t, double, const Vec3&);

static IntegrateFn integrator(bool damp, bool ext) {
  static constexpr IntegrateFn kTable[4] = {integrate_range<false, false>, integrate_range<false, true>,
                                            integrate_range<true, false>, integrate_range<true, true>};
  return kTable[(damp ? 2 : 0) + (ext ? 1 : 0)];
}

void DemEngine::forces_and_motion() {
  const int T = settings.threads;
  const std::size_t n = particles.size();
  const double dt = settings.dt;
  const Vec3 g = settings.gravity;
  const bool dashpot = table_.any_dashpot();
  const IntegrateFn move = integrator(settings.damping_fraction > 0, particles.external_forces_active);
  double vmax2 = 0;
  if (T == 1) {
    std::fill(particles.f.begin(), particles.f.end(), Vec3{});
    std::fill(particles.t.begin(), particles.t.end(), Vec3{});
    std::fill(wall_force_buf_[0].begin(), wall_force_buf_[0].end(), Vec3{});
    std::fill(wall_count_buf_[0].begin(), wall_count_buf_[0].end(), 0);
    wall_kernel(0, wl_i_.size(), wall_force_buf_[0].data(), wall_count_buf_[0].data());
    if (dashpot) pair_kernel<true, false>(0, n, nullptr);
    else pair_kernel<false, false>(0, n, nullptr);
    vmax2 = move(particles, 0, n, dt, g);
  } else {
    // Thread t owns particles [row_lo_[t], row_lo_[t+1]): it zeroes them,
    // evaluates their rows and walls, writes forces on partners it owns
    // directly and defers the others; after a barrier every thread adds the
    // deferred forces on its particles (threads in order: deterministic) and
    // integrates them.
    std::vector<double> vmax(T, 0.0);
#pragma omp parallel num_threads(T)
    {
      const int t = omp_get_thread_num();
      const std::size_t lo = row_lo_[t], hi = row_lo_[t + 1];
      std::fill(particles.f.begin() + lo, particles.f.begin() + hi, Vec3{});
      std::fill(particles.t.begin() + lo, particles.t.begin() + hi, Vec3{});
      std::fill(wall_force_buf_[t].begin(), wall_force_buf_[t].end(), Vec3{});
      std::fill(wall_count_buf_[t].begin(), wall_count_buf_[t].end(), 0);
      deferred_[t].clear();
      wall_kernel(wall_lo_[t], wall_lo_[t + 1], wall_force_buf_[t].data(), wall_count_buf_[t].data());
      if (dashpot) pair_kernel<true, true>(lo, hi, &deferred_[t]);
      else pair_kernel<false, true>(lo, hi, &deferred_[t]);
#pragma omp barrier
      for (int s = 0; s < T; ++s)
        for (const DeferredForce& d : deferred_[s])
          if (d.j >= lo && d.j < hi) {
            particles.f[d.j] += d.f;
            particles.t[d.j] += d.t;
          }
      vmax[t] = move(particles, lo, hi, dt, g);
    }
    for (int t = 0; t < T; ++t) vmax2 = std::max(vmax2, vmax[t]);
  }
  sum_wall_forces();
  // Bound on any particle's displacement since the last list build.
  max_disp_ += std::sqrt(vmax2) * dt;
}

void DemEngine::step() {
  if (!prepared_) prepare();
  // Particles or walls added or removed without invalidate_neighbors(): the lists are stale.
  if (particles.size() != build_ids_.size() || walls.size() != walls_build_.size()) needs_rebuild_ = true;
  if (needs_rebuild_) rebuild();
  forces_and_motion();
  for (auto& w : walls) advance_wall(w, settings.dt);
  time_ += settings.dt;
  ++steps_;
  // Rebuild when a pair could have closed the skin: two particles each moving
  // half of it, or a particle and a wall together moving all of it.
  const double half = 0.5 * settings.skin;
  double wall_move = 0;
  for (std::size_t k = 0; k < walls.size(); ++k) wall_move = std::max(wall_move, wall_shift(walls[k], walls_build_[k]));
  if (max_disp_ > half || max_disp_ + wall_move > settings.skin) needs_rebuild_ = true;
}

void DemEngine::run(std::uint64_t nsteps) {
  for (std::uint64_t s = 0; s < nsteps; ++s) step();
}

void DemEngine::remove_particle(std::size_t i) {
  particles.remove(i);
  needs_rebuild_ = true;
}

void DemEngine::scale_radii(double factor, int only_kind) {
  if (!(factor > 0)) throw std::invalid_argument("scale_radii: factor must be > 0");
  double grow = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (only_kind >= 0 && static_cast<int>(particles.kind[i]) != only_kind) continue;
    const double r = particles.r[i];
    particles.set_radius(i, r * factor);
    grow = std::max(grow, particles.r[i] - r);
  }
  // Two spheres growing by dr each close their gap like two moving by dr.
  max_disp_ += grow;
  const double half = 0.5 * settings.skin;
  if (max_disp_ > half) needs_rebuild_ = true;
}

std::size_t DemEngine::bond_touching_contacts() {
  if (!prepared_) prepare();
  rebuild();
  std::size_t made = 0;
  for (std::size_t i = 0; i < particles.size(); ++i)
    for (std::uint32_t e = pairs_.start[i]; e < pairs_.start[i + 1]; ++e) {
      const std::uint32_t j = pairs_.j[e];
      const ContactParams& p = table_(particles.mat[i], particles.mat[j]);
      if (p.fs0 <= 0 && p.xb <= 0) continue;
      const double rs = particles.r[i] + particles.r[j];
      if (norm2(particles.x[j] - particles.x[i]) < rs * rs) {
        state_[e] |= kBonded | kTouching;
        ++made;
      }
    }
  return made;
}

// ---------------------------------------------------------------- analysis

void DemEngine::for_each_contact(const std::function<void(const ContactView&)>& f) const {
  if (pairs_.start.size() != particles.size() + 1) return;  // list stale (particles added/removed)
  for (std::size_t i = 0; i < particles.size(); ++i)
    for (std::uint32_t e = pairs_.start[i]; e < pairs_.start[i + 1]; ++e) {
      if (!(state_[e] & kTouching)) continue;
      const std::uint32_t j = pairs_.j[e];
      const Vec3 d = particles.x[j] - particles.x[i];
      const double dist = norm(d);
      const ContactParams& p = table_(particles.mat[i], particles.mat[j]);
      const double delta = particles.r[i] + particles.r[j] - dist;
      f({static_cast<std::uint32_t>(i), j, d / dist, delta, p.kn * delta, ft_[e], &p});
    }
  for (std::size_t e = 0; e < wl_i_.size(); ++e) {
    if (!(wstate_[e] & kTouching)) continue;
    const std::uint32_t i = wl_i_[e];
    const Wall& w = walls[wl_w_[e]];
    const WallPoint p = wall_closest(w, particles.x[i]);
    const ContactParams& cp = table_(particles.mat[i], w.material);
    const double delta = particles.r[i] - p.dist;
    f({i, -1 - static_cast<std::int64_t>(wl_w_[e]), p.n, delta, cp.kn * delta, wft_[e], &cp});
  }
}

std::size_t DemEngine::pair_contacts() const {
  return static_cast<std::size_t>(std::count_if(state_.begin(), state_.end(), [](std::uint8_t s) { return s & kTouching; }));
}

std::size_t DemEngine::wall_contacts() const {
  return static_cast<std::size_t>(std::count_if(wstate_.begin(), wstate_.end(), [](std::uint8_t s) { return s & kTouching; }));
}

double DemEngine::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    e += 0.5 * particles.m[i] * norm2(particles.v[i]);
    e += 0.5 * 0.4 * particles.m[i] * particles.r[i] * particles.r[i] * norm2(particles.w[i]);
  }
  return e;
}

double DemEngine::unbalanced_force_ratio() const {
  double sum_net = 0, sum_contact = 0;
  std::size_t nfree = 0, ncontact = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.inv_m[i] == 0) continue;
    sum_net += norm(particles.f[i] + particles.f_ext[i] + particles.m[i] * settings.gravity);
    ++nfree;
  }
  for_each_contact([&](const ContactView& c) {
    sum_contact += norm(c.fn * c.n + c.ft);
    ++ncontact;
  });
  if (nfree == 0) return 0;
  if (ncontact == 0 || sum_contact == 0) return std::numeric_limits<double>::infinity();
  return (sum_net / nfree) / (sum_contact / ncontact);
}

}  // namespace dfmdem
