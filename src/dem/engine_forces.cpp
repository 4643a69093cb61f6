// DemEngine hot loops: pair and wall contact forces, leapfrog integration,
// the threaded step (owner computes, deferred boundary forces).
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dem/contact_law.hpp"
#include "dem/engine.hpp"

namespace dfmdem {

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

// A grain rolling or sliding across a hole's rim passes from the plate's
// face to the hole's nearest edge (or back) at the same overlap: the
// tangential spring goes with it, as it would on a rounded rim, instead of
// being lost at the change of feature. Rows e..e+4 are one (particle, plate).
void DemEngine::hand_over_plate_spring(std::size_t e, const Vec3& x) {
  const Wall& wall = walls[wl_w_[e]];
  if (wall_over_hole(wall, x)) {
    if (!wstate_[e]) return;
    std::size_t best = 0;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < kPlateFeatures; ++k) {
      const double d = wall_feature(wall, x, static_cast<int>(k)).dist;
      if (d < nearest) {
        nearest = d;
        best = k;
      }
    }
    if (best && !wstate_[e + best]) {
      wft_[e + best] = wft_[e];
      wstate_[e + best] = wstate_[e];
    }
    wft_[e] = Vec3{};
    wstate_[e] = 0;
  } else if (!wstate_[e]) {
    std::size_t best = 0;
    double largest = -1;
    for (std::size_t k = 1; k < kPlateFeatures; ++k)
      if (wstate_[e + k] && norm2(wft_[e + k]) > largest) {
        largest = norm2(wft_[e + k]);
        best = k;
      }
    if (best) {
      wft_[e] = wft_[e + best];
      wstate_[e] = wstate_[e + best];
    }
  }
}

void DemEngine::wall_kernel(std::size_t lo, std::size_t hi, Vec3* wall_force,
                            std::size_t* wall_count, double* wall_normal, double* wall_stiff) {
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
      if (wl_f_[e] == 0 && wall_features(wall) > 1) hand_over_plate_spring(e, particles.x[i]);
      p = wall_feature(wall, particles.x[i], wl_f_[e]);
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
    const ContactParams& cp = table_(particles.mat[i], wall.material);
    if (!linear_contact(cp, p.n, ri - p.dist, vrel, particles.m[i], dt, wft_[e], wstate_[e], fb)) continue;
    F[i] -= fb;
    Tq[i] -= ri * cross(p.n, wft_[e]);
    wall_force[wl_w_[e]] += fb;
    wall_normal[wl_w_[e]] += dot(fb, p.n);
    wall_stiff[wl_w_[e]] += cp.kn + 2.0 * cp.zeta * std::sqrt(particles.m[i] * cp.kn) / dt;
    ++wall_count[wl_w_[e]];
  }
}

void DemEngine::sum_wall_forces() {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    walls[w].force = Vec3{};
    walls[w].contacts = 0;
    walls[w].normal_force = 0;
    walls[w].stiffness = 0;
    for (std::size_t t = 0; t < wall_force_buf_.size(); ++t) {
      walls[w].force += wall_force_buf_[t][w];
      walls[w].contacts += wall_count_buf_[t][w];
      walls[w].normal_force += wall_normal_buf_[t][w];
      walls[w].stiffness += wall_stiff_buf_[t][w];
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
    if (i & 1)
      vmax2a = std::max(vmax2a, v2);
    else
      vmax2b = std::max(vmax2b, v2);
  }
  const double vmax2 = std::max(vmax2a, vmax2b);
  return vmax2;
}

}  // namespace

using IntegrateFn = double (*)(ParticleStore&, std::size_t, std::size_t, double, const Vec3&);

static IntegrateFn integrator(bool damp, bool ext) {
  static constexpr IntegrateFn kTable[4] = {
      integrate_range<false, false>, integrate_range<false, true>, integrate_range<true, false>,
      integrate_range<true, true>};
  return kTable[(damp ? 2 : 0) + (ext ? 1 : 0)];
}

void DemEngine::forces_and_motion() {
  const int T = settings.threads;
  const std::size_t n = particles.size();
  const double dt = settings.dt;
  const Vec3 g = settings.gravity;
  const bool dashpot = table_.any_dashpot();
  const IntegrateFn move =
      integrator(settings.damping_fraction > 0, particles.external_forces_active);
  double vmax2 = 0;
  if (T == 1) {
    std::fill(particles.f.begin(), particles.f.end(), Vec3{});
    std::fill(particles.t.begin(), particles.t.end(), Vec3{});
    std::fill(wall_force_buf_[0].begin(), wall_force_buf_[0].end(), Vec3{});
    std::fill(wall_count_buf_[0].begin(), wall_count_buf_[0].end(), 0);
    std::fill(wall_normal_buf_[0].begin(), wall_normal_buf_[0].end(), 0.0);
    std::fill(wall_stiff_buf_[0].begin(), wall_stiff_buf_[0].end(), 0.0);
    wall_kernel(0, wl_i_.size(), wall_force_buf_[0].data(), wall_count_buf_[0].data(), wall_normal_buf_[0].data(),
                wall_stiff_buf_[0].data());
    if (dashpot)
      pair_kernel<true, false>(0, n, nullptr);
    else
      pair_kernel<false, false>(0, n, nullptr);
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
      std::fill(wall_normal_buf_[t].begin(), wall_normal_buf_[t].end(), 0.0);
      std::fill(wall_stiff_buf_[t].begin(), wall_stiff_buf_[t].end(), 0.0);
      deferred_[t].clear();
      wall_kernel(wall_lo_[t], wall_lo_[t + 1], wall_force_buf_[t].data(),
                  wall_count_buf_[t].data(), wall_normal_buf_[t].data(), wall_stiff_buf_[t].data());
      if (dashpot)
        pair_kernel<true, true>(lo, hi, &deferred_[t]);
      else
        pair_kernel<false, true>(lo, hi, &deferred_[t]);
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

}  // namespace dfmdem
