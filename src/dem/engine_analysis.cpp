// DemEngine read-only analysis of the contact state.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dem/contact_law.hpp"
#include "dem/engine.hpp"

namespace dfmdem {

// ---------------------------------------------------------------- analysis

void DemEngine::refresh_lists() {
  if (!prepared_) prepare();
  if (particles.size() != build_ids_.size() || walls.size() != walls_build_.size() ||
      pairs_.start.size() != particles.size() + 1)
    rebuild();
}

void DemEngine::for_each_contact(const std::function<void(const ContactView&)>& f) const {
  if (pairs_.start.size() != particles.size() + 1) return;  // list stale (particles added/removed)
  for (std::size_t i = 0; i < particles.size(); ++i)
    for (std::uint32_t e = pairs_.start[i]; e < pairs_.start[i + 1]; ++e) {
      const std::uint32_t j = pairs_.j[e];
      const Vec3 d = particles.x[j] - particles.x[i];
      const double dist = norm(d);
      const ContactParams& p = table_(particles.mat[i], particles.mat[j]);
      const double delta = particles.r[i] + particles.r[j] - dist;
      // Geometric: an overlap, or a bond in tension (the flags are the last
      // force evaluation's, absent before the first step and stale after a
      // move, a resize or a wall swap).
      if (!(delta > 0) && !(state_[e] & kBonded)) continue;
      f({static_cast<std::uint32_t>(i), j, d / dist, delta, p.kn * delta, ft_[e], &p});
    }
  for (std::size_t e = 0; e < wl_i_.size(); ++e) {
    const std::uint32_t i = wl_i_[e];
    const Wall& w = walls[wl_w_[e]];
    const WallPoint p = wall_feature(w, particles.x[i], wl_f_[e]);
    const ContactParams& cp = table_(particles.mat[i], w.material);
    const double delta = particles.r[i] - p.dist;
    if (!(delta > 0) && !(wstate_[e] & kBonded)) continue;  // e.g. a grain over a plate's hole
    f({i, -1 - static_cast<std::int64_t>(wl_w_[e]), p.n, delta, cp.kn * delta, wft_[e], &cp});
  }
}

std::size_t DemEngine::pair_contacts() const {
  return static_cast<std::size_t>(
      std::count_if(state_.begin(), state_.end(), [](std::uint8_t s) { return s & kTouching; }));
}

std::size_t DemEngine::wall_contacts() const {
  return static_cast<std::size_t>(
      std::count_if(wstate_.begin(), wstate_.end(), [](std::uint8_t s) { return s & kTouching; }));
}

std::vector<double> DemEngine::wall_contact_speeds(const std::vector<std::uint8_t>& wanted) const {
  const double dt = settings.dt;
  std::vector<double> k_sum(walls.size(), 0.0), kv_sum(walls.size(), 0.0);
  for (std::size_t e = 0; e < wl_i_.size(); ++e) {
    const std::size_t w = wl_w_[e];
    if (w >= wanted.size() || !wanted[w]) continue;
    const Wall& wall = walls[w];
    const std::uint32_t i = wl_i_[e];
    const WallPoint p = wall_feature(wall, particles.x[i], wl_f_[e]);
    if (p.dist >= particles.r[i]) continue;
    const ContactParams& cp = table_(particles.mat[i], wall.material);
    const double k = cp.kn + 2.0 * cp.zeta * std::sqrt(particles.m[i] * cp.kn) / dt;
    k_sum[w] += k;
    kv_sum[w] += k * dot(particles.v[i], p.n);
  }
  for (std::size_t w = 0; w < walls.size(); ++w) kv_sum[w] = k_sum[w] > 0 ? kv_sum[w] / k_sum[w] : 0.0;
  return kv_sum;  // now the speeds
}

double DemEngine::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    e += 0.5 * particles.m[i] * norm2(particles.v[i]);
    e += 0.5 * 0.4 * particles.m[i] * particles.r[i] * particles.r[i] * norm2(particles.w[i]);
  }
  return e;
}

double DemEngine::unbalanced_force_ratio(double buoyant_density) const {
  double sum_net = 0, sum_contact = 0;
  std::size_t nfree = 0, ncontact = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.inv_m[i] == 0) continue;
    const double r = particles.r[i], buoyancy = buoyant_density * (4.0 / 3.0) * std::numbers::pi * r * r * r;
    sum_net += norm(particles.f[i] + particles.f_ext[i] + (particles.m[i] - buoyancy) * settings.gravity);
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
