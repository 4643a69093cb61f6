#include "dem/neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

namespace dfmdem {

namespace {

struct Box {
  Vec3 lo, hi;
};

Box bounds(const std::vector<Vec3>& x) {
  const double inf = std::numeric_limits<double>::infinity();
  Box b{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (const auto& p : x)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], p[k]);
      b.hi[k] = std::max(b.hi[k], p[k]);
    }
  return b;
}

// A uniform grid with its particles counting-sorted by cell.
struct Grid {
  Vec3 lo;
  double h = 1, inv_h = 1;
  int n[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start;  // size cells + 1
  std::vector<std::uint32_t> items;       // particle indices, by cell, ascending within a cell

  int coord(double v, int k) const {
    const int c = static_cast<int>(std::floor((v - lo[k]) * inv_h));
    return std::clamp(c, 0, n[k] - 1);
  }
  std::size_t cell_of(const Vec3& p) const {
    return (static_cast<std::size_t>(coord(p.z, 2)) * n[1] + coord(p.y, 1)) * n[0] + coord(p.x, 0);
  }

  void init(const Box& b, double cell, std::size_t max_cells) {
    lo = b.lo;
    h = cell;
    for (;;) {
      std::size_t total = 1;
      for (int k = 0; k < 3; ++k) {
        n[k] = std::max(1, static_cast<int>(std::floor((b.hi[k] - b.lo[k]) / h)) + 1);
        total *= static_cast<std::size_t>(n[k]);
      }
      if (total <= max_cells) break;
      h *= 1.25;  // sparse level: coarser cells keep memory bounded
    }
    inv_h = 1.0 / h;
  }

  void fill(const std::vector<Vec3>& x, const std::vector<std::uint32_t>& members) {
    const std::size_t cells = static_cast<std::size_t>(n[0]) * n[1] * n[2];
    cell_start.assign(cells + 1, 0);
    std::vector<std::uint32_t> cell(members.size());
    for (std::size_t k = 0; k < members.size(); ++k) {
      cell[k] = static_cast<std::uint32_t>(cell_of(x[members[k]]));
      ++cell_start[cell[k] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
    items.resize(members.size());
    std::vector<std::uint32_t> fillp(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t k = 0; k < members.size(); ++k) items[fillp[cell[k]]++] = members[k];
  }
};

}  // namespace

void build_pairs(const std::vector<Vec3>& x, const std::vector<double>& r, double extra, int threads,
                 PairList& out) {
  const std::size_t n = x.size();
  out.start.assign(n + 1, 0);
  out.j.clear();
  if (n == 0) return;
  const Box box = bounds(x);
  const double rmax = *std::max_element(r.begin(), r.end());

  // Size levels: level = floor(log2(rmax / r)).
  std::vector<int> level_of(n);
  int nlev_raw = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int l = std::clamp(static_cast<int>(std::floor(std::log2(rmax / r[i]))), 0, 40);
    level_of[i] = l;
    nlev_raw = std::max(nlev_raw, l + 1);
  }
  std::vector<std::vector<std::uint32_t>> members(nlev_raw);
  std::vector<double> lev_rmax(nlev_raw, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    members[level_of[i]].push_back(static_cast<std::uint32_t>(i));
    lev_rmax[level_of[i]] = std::max(lev_rmax[level_of[i]], r[i]);
  }
  std::vector<int> used;  // non-empty levels, coarse to fine
  for (int l = 0; l < nlev_raw; ++l)
    if (!members[l].empty()) used.push_back(l);
  std::vector<Grid> grid(nlev_raw);
  for (int l : used) {
    grid[l].init(box, 2.0 * lev_rmax[l] + extra, std::max<std::size_t>(64, 8 * members[l].size()));
    grid[l].fill(x, members[l]);
  }

  const int T = std::max(1, threads);
  std::vector<std::vector<std::uint32_t>> part_j(T);
  std::vector<std::uint32_t> row_len(n, 0);

#pragma omp parallel num_threads(T) if (T > 1)
  {
    const int tid = omp_get_thread_num();
    const std::size_t lo_i = n * tid / T, hi_i = n * (tid + 1) / T;
    auto& J = part_j[tid];
    J.reserve((hi_i - lo_i) * 8);
    for (std::size_t i = lo_i; i < hi_i; ++i) {
      const std::size_t row0 = J.size();
      const Vec3 xi = x[i];
      const double ri = r[i];
      const int li = level_of[i];
      for (int l : used) {
        if (l < li) continue;  // coarser levels find us, not the other way round
        const Grid& g = grid[l];
        const double reach = (l == li) ? g.h : ri + lev_rmax[l] + extra;
        int c0[3], c1[3];
        for (int k = 0; k < 3; ++k) {
          c0[k] = g.coord(xi[k] - reach, k);
          c1[k] = g.coord(xi[k] + reach, k);
        }
        for (int cz = c0[2]; cz <= c1[2]; ++cz)
          for (int cy = c0[1]; cy <= c1[1]; ++cy) {
            const std::size_t base = (static_cast<std::size_t>(cz) * g.n[1] + cy) * g.n[0];
            const std::uint32_t b = g.cell_start[base + c0[0]], e = g.cell_start[base + c1[0] + 1];
            for (std::uint32_t q = b; q < e; ++q) {
              const std::uint32_t j = g.items[q];
              if (l == li && j <= i) continue;
              const Vec3 d = x[j] - xi;
              const double cut = ri + r[j] + extra;
              if (norm2(d) < cut * cut) J.push_back(j);
            }
          }
      }
      std::sort(J.begin() + row0, J.end());
      row_len[i] = static_cast<std::uint32_t>(J.size() - row0);
    }
  }
  for (std::size_t i = 0; i < n; ++i) out.start[i + 1] = out.start[i] + row_len[i];
  out.j.reserve(out.start[n]);
  for (int t = 0; t < T; ++t) out.j.insert(out.j.end(), part_j[t].begin(), part_j[t].end());
}

void build_pairs_brute(const std::vector<Vec3>& x, const std::vector<double>& r, double extra,
                       PairList& out) {
  const std::size_t n = x.size();
  out.start.assign(n + 1, 0);
  out.j.clear();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double cut = r[i] + r[j] + extra;
      if (norm2(x[j] - x[i]) < cut * cut) out.j.push_back(static_cast<std::uint32_t>(j));
    }
    out.start[i + 1] = static_cast<std::uint32_t>(out.j.size());
  }
}

namespace {

// Spreads the low 21 bits of v to every third bit (Morton / Z-order code).
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& x, double cell) {
  const Box b = bounds(x);
  const double inv = 1.0 / cell;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> key(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::uint64_t c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<std::uint64_t>(std::clamp((x[i][k] - b.lo[k]) * inv, 0.0, 2097151.0));
    key[i] = {spread3(c[0]) | spread3(c[1]) << 1 | spread3(c[2]) << 2, static_cast<std::uint32_t>(i)};
  }
  std::sort(key.begin(), key.end());  // ties keep index order: the pair compares indices
  std::vector<std::uint32_t> order(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) order[i] = key[i].second;
  return order;
}

}  // namespace dfmdem
