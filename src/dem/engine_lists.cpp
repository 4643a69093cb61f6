// DemEngine neighbour lists: rebuild with history carried over by stable ids,
// spatial re-sort, per-thread partitions.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "dem/contact_law.hpp"
#include "dem/engine.hpp"

namespace dfmdem {

// ---------------------------------------------------------------- lists

namespace {

// History key of a wall contact: wall index and feature.
constexpr std::int64_t kFeatureKeys = 8;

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
          wh.other.push_back(kFeatureKeys * wl_w_[e] + wl_f_[e]);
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
  wl_f_.clear();
  std::vector<Vec3> wft;
  std::vector<std::uint8_t> wst;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t ai = row_of_id.empty() ? -1 : row_of_id[particles.id[i]];
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const WallPoint p = wall_closest(walls[w], particles.x[i]);
      if (p.dist < particles.r[i] + settings.skin) {
        // Every feature: the centre may pass between a plate's solid part
        // and a hole before the next build.
        const int nf = wall_features(walls[w]);
        for (int f = 0; f < nf; ++f) {
          wl_i_.push_back(static_cast<std::uint32_t>(i));
          wl_w_.push_back(static_cast<std::uint16_t>(w));
          wl_f_.push_back(static_cast<std::uint8_t>(f));
          Vec3 ft;
          std::uint8_t s = 0;
          if (ai >= 0) wh.find(ai, kFeatureKeys * static_cast<std::int64_t>(w) + f, ft, s);
          wft.push_back(ft);
          wst.push_back(s);
        }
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

// ---------------------------------------------------------------- checkpoints

std::vector<ContactHistory> DemEngine::pair_history() const {
  std::vector<ContactHistory> out;
  if (pairs_.start.size() != build_ids_.size() + 1) return out;  // no lists yet
  for (std::size_t a = 0; a < build_ids_.size(); ++a)
    for (std::uint32_t e = pairs_.start[a]; e < pairs_.start[a + 1]; ++e)
      if (state_[e]) out.push_back({build_ids_[a], build_ids_[pairs_.j[e]], ft_[e], state_[e]});
  return out;
}

std::vector<ContactHistory> DemEngine::wall_history() const {
  std::vector<ContactHistory> out;
  if (pairs_.start.size() != build_ids_.size() + 1) return out;
  for (std::size_t e = 0; e < wl_i_.size(); ++e)
    if (wstate_[e]) out.push_back({build_ids_[wl_i_[e]], wl_w_[e], wft_[e], wstate_[e], wl_f_[e]});
  return out;
}

DemRestartState DemEngine::restart_state() const {
  DemRestartState s;
  s.time = time_;
  s.steps = steps_;
  s.list_builds = builds_;
  s.needs_rebuild = needs_rebuild_;
  s.pairs = pairs_;
  s.ft = ft_;
  s.state = state_;
  s.wall_i = wl_i_;
  s.wall_w = wl_w_;
  s.wall_f = wl_f_;
  s.wall_ft = wft_;
  s.wall_state = wstate_;
  s.build_ids = build_ids_;
  s.r_build = r_build_;
  s.walls_build = walls_build_;
  s.max_disp = max_disp_;
  s.list_extra = list_extra_;
  return s;
}

void DemEngine::restore(DemRestartState s) {
  if (!prepared_) throw std::logic_error("DemEngine::restore: call prepare() first");
  auto bad = [](const std::string& what) { throw std::invalid_argument("restart state: " + what); };
  // Consistency, so that no later step indexes out of range.
  const std::size_t nb = s.build_ids.size();
  for (std::int64_t id : s.build_ids)
    if (id < 0 || id >= particles.next_id())
      bad(fmt::format("build-time particle id {} is not below the next id {}", id,
                      particles.next_id()));
  if (s.r_build.size() != nb)
    bad(fmt::format("{} build-time radii for {} particles", s.r_build.size(), nb));
  const PairList& pl = s.pairs;
  if (pl.start.empty()) {
    if (nb != 0 || !pl.j.empty()) bad("pair list without row offsets");
  } else {
    if (pl.start.size() != nb + 1)
      bad(fmt::format("pair list of {} rows for {} particles", pl.start.size() - 1, nb));
    if (pl.start.front() != 0 || pl.start.back() != pl.j.size())
      bad("pair list offsets do not span its entries");
    for (std::size_t a = 0; a < nb; ++a)
      if (pl.start[a] > pl.start[a + 1]) bad("pair list offsets decrease");
  }
  for (std::uint32_t j : pl.j)
    if (j >= nb) bad(fmt::format("pair list names slot {} of {}", j, nb));
  if (s.ft.size() != pl.j.size() || s.state.size() != pl.j.size())
    bad("pair history and pair list differ in length");
  const std::size_t nw = s.wall_i.size();
  if (s.wall_w.size() != nw || s.wall_f.size() != nw || s.wall_ft.size() != nw || s.wall_state.size() != nw)
    bad("wall list arrays of unequal length");
  for (std::size_t e = 0; e < nw; ++e) {
    if (s.wall_i[e] >= nb || (e > 0 && s.wall_i[e] < s.wall_i[e - 1]))
      bad("wall list not sorted by build-time slot");
    if (s.wall_w[e] >= s.walls_build.size())
      bad(fmt::format("wall list names wall {} of {}", s.wall_w[e], s.walls_build.size()));
    // A wall's features are consecutive rows 0, 1, ... of one particle.
    const int nf = wall_features(s.walls_build[s.wall_w[e]]);
    const bool first = e == 0 || s.wall_i[e - 1] != s.wall_i[e] || s.wall_w[e - 1] != s.wall_w[e];
    if (s.wall_f[e] >= nf || s.wall_f[e] != (first ? 0 : s.wall_f[e - 1] + 1))
      bad(fmt::format("wall list entry {} has feature {} of wall {} out of order", e, s.wall_f[e], s.wall_w[e]));
    if (s.wall_f[e] == 0 && (e + static_cast<std::size_t>(nf) > nw || s.wall_i[e + nf - 1] != s.wall_i[e] ||
                             s.wall_w[e + nf - 1] != s.wall_w[e]))
      bad(fmt::format("wall list entry {} lacks features of wall {}", e, s.wall_w[e]));
  }
  if (s.walls_build.size() == walls.size())  // else step() rebuilds first
    for (std::size_t k = 0; k < walls.size(); ++k)
      if (s.walls_build[k].geom.index() != walls[k].geom.index())
        bad(fmt::format("wall {} ('{}') changed its type since the last list build", k,
                        walls[k].name));

  time_ = s.time;
  steps_ = s.steps;
  builds_ = s.list_builds;
  needs_rebuild_ = s.needs_rebuild;
  pairs_ = std::move(s.pairs);
  ft_ = std::move(s.ft);
  state_ = std::move(s.state);
  wl_i_ = std::move(s.wall_i);
  wl_w_ = std::move(s.wall_w);
  wl_f_ = std::move(s.wall_f);
  wft_ = std::move(s.wall_ft);
  wstate_ = std::move(s.wall_state);
  build_ids_ = std::move(s.build_ids);
  r_build_ = std::move(s.r_build);
  walls_build_ = std::move(s.walls_build);
  max_disp_ = s.max_disp;
  list_extra_ = s.list_extra;
  // The row partition rebuild() would have made, for this engine's threads.
  // Lists of another particle count are stale: step() rebuilds them first.
  if (pairs_.start.size() == particles.size() + 1)
    partition_rows();
  else
    needs_rebuild_ = true;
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
        std::lower_bound(wl_i_.begin(), wl_i_.end(), static_cast<std::uint32_t>(row_lo_[t])) -
        wl_i_.begin());
  deferred_.resize(T);
  wall_force_buf_.assign(T, std::vector<Vec3>(walls.size()));
  wall_count_buf_.assign(T, std::vector<std::size_t>(walls.size()));
  wall_normal_buf_.assign(T, std::vector<double>(walls.size()));
  wall_stiff_buf_.assign(T, std::vector<double>(walls.size()));
}

}  // namespace dfmdem
