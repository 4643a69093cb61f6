// DemEngine neighbour lists: rebuild with history carried over by stable ids,
// spatial re-sort, per-thread partitions.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dem/contact_law.hpp"
#include "dem/engine.hpp"

namespace dfmdem {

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
    if (wstate_[e]) out.push_back({build_ids_[wl_i_[e]], wl_w_[e], wft_[e], wstate_[e]});
  return out;
}

void DemEngine::restore(double time, std::uint64_t steps, std::uint64_t list_builds,
                        const std::vector<ContactHistory>& pairs,
                        const std::vector<ContactHistory>& wall_entries) {
  if (!prepared_) throw std::logic_error("DemEngine::restore: call prepare() first");
  const std::size_t n = particles.size();
  auto slot = [&](std::int64_t pid) {
    const std::int64_t i = particles.index_of(pid);
    if (i < 0)
      throw std::invalid_argument(
          fmt::format("contact history names particle id {}, which is not live", pid));
    return static_cast<std::uint32_t>(i);
  };
  // The old lists as rebuild() reads them: rows are the current slots, each
  // row holding its history entries in their original order.
  build_ids_ = particles.id;
  pairs_.start.assign(n + 1, 0);
  for (const ContactHistory& h : pairs) ++pairs_.start[slot(h.id) + 1];
  for (std::size_t i = 0; i < n; ++i) pairs_.start[i + 1] += pairs_.start[i];
  pairs_.j.assign(pairs.size(), 0);
  ft_.assign(pairs.size(), Vec3{});
  state_.assign(pairs.size(), 0);
  std::vector<std::uint32_t> fill(pairs_.start.begin(), pairs_.start.end() - 1);
  for (const ContactHistory& h : pairs) {
    const std::uint32_t e = fill[slot(h.id)]++;
    pairs_.j[e] = slot(h.other);
    ft_[e] = h.ft;
    state_[e] = h.state;
  }
  // Wall entries sorted by particle slot (stable: per particle, original order).
  std::vector<std::size_t> order(wall_entries.size());
  std::vector<std::uint32_t> wslot(wall_entries.size());
  for (std::size_t k = 0; k < wall_entries.size(); ++k) {
    order[k] = k;
    wslot[k] = slot(wall_entries[k].id);
    if (wall_entries[k].other < 0 ||
        wall_entries[k].other >= static_cast<std::int64_t>(walls.size()))
      throw std::invalid_argument(fmt::format("contact history names wall {}, but there are {}",
                                              wall_entries[k].other, walls.size()));
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return wslot[a] < wslot[b]; });
  wl_i_.clear();
  wl_w_.clear();
  wft_.clear();
  wstate_.clear();
  for (std::size_t k : order) {
    wl_i_.push_back(wslot[k]);
    wl_w_.push_back(static_cast<std::uint16_t>(wall_entries[k].other));
    wft_.push_back(wall_entries[k].ft);
    wstate_.push_back(wall_entries[k].state);
  }
  r_build_ = particles.r;
  walls_build_ = walls;
  max_disp_ = 0;
  list_extra_ = settings.skin + table_.max_bond_range();
  time_ = time;
  steps_ = steps;
  builds_ = list_builds;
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
}

}  // namespace dfmdem
