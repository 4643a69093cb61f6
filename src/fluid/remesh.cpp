#include "fluid/remesh.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "fluid/locate.hpp"

namespace dfmdem::fluid {

RemeshDecision remesh_needed(const RemeshPolicy& policy, int steps_since_build, const std::vector<Vec3>& x_built,
                             const std::vector<Vec3>& x_now, const std::vector<double>& radii, int inverted_cells) {
  if (policy.on_inversion && inverted_cells > 0) return {true, "inversion"};
  if (policy.interval > 0 && steps_since_build >= policy.interval) return {true, "interval"};
  const std::size_t n = std::min(x_built.size(), x_now.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double lim = policy.displacement_fraction * radii[i];
    if (lim > 0 && norm2(x_now[i] - x_built[i]) > lim * lim) return {true, "displacement"};
  }
  return {};
}

namespace {

// Nearest old centroid through a uniform hash grid.
std::vector<int> nearest_centroids(const std::vector<Vec3>& old_c, const std::vector<Vec3>& queries) {
  Vec3 lo = old_c[0], hi = old_c[0];
  for (const Vec3& c : old_c) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  const double vol = std::max((hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z), 1e-300);
  const double h = std::max(std::cbrt(vol / old_c.size()) * 1.5, 1e-12);
  const auto key = [&](int i, int j, int k) { return (static_cast<long long>(i) * 73856093LL) ^ (static_cast<long long>(j) * 19349663LL) ^ (static_cast<long long>(k) * 83492791LL); };
  const auto cell = [&](const Vec3& x, int k) { return static_cast<int>(std::floor((x[k] - lo[k]) / h)); };
  std::unordered_multimap<long long, int> grid;
  grid.reserve(old_c.size());
  for (int i = 0; i < static_cast<int>(old_c.size()); ++i) grid.emplace(key(cell(old_c[i], 0), cell(old_c[i], 1), cell(old_c[i], 2)), i);
  std::vector<int> out(queries.size(), 0);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Vec3& x = queries[q];
    const int ci = cell(x, 0), cj = cell(x, 1), ck = cell(x, 2);
    int best = -1;
    double bd = 1e300;
    for (int ring = 1; best < 0 || ring <= 2; ++ring) {  // grow until found, then one more ring
      for (int i = ci - ring; i <= ci + ring; ++i) {
        for (int j = cj - ring; j <= cj + ring; ++j) {
          for (int k = ck - ring; k <= ck + ring; ++k) {
            auto range = grid.equal_range(key(i, j, k));
            for (auto it = range.first; it != range.second; ++it) {
              const double d = norm2(old_c[it->second] - x);
              if (d < bd) { bd = d; best = it->second; }
            }
          }
        }
      }
      if (ring > 64) break;
    }
    out[q] = best < 0 ? 0 : best;
  }
  return out;
}

}  // namespace

std::vector<double> transfer_pressure(const TetMesh& old_mesh, const CellGeometry& old_cells,
                                      const std::vector<double>& old_p, const std::vector<Vec3>& new_centroids,
                                      TransferRule rule, std::vector<int>* hint) {
  std::vector<double> p(new_centroids.size());
  if (rule == TransferRule::NearestCentroid) {
    const auto idx = nearest_centroids(old_cells.centroid, new_centroids);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = old_p[idx[i]];
    if (hint) hint->assign(idx.begin(), idx.end());
    return p;
  }
  std::vector<int> local;
  std::vector<int>& h = hint ? *hint : local;
  h.resize(new_centroids.size(), -1);
  // New cells in spatial order, each walk from the previous one's old cell
  // (unless a hint is given): a few steps per cell.
  int last = 0;
  for (int i : spatial_order(new_centroids)) {
    const int start = h[i] >= 0 && h[i] < old_mesh.cell_count() ? h[i] : last;
    const Location l = locate_walk(old_mesh, new_centroids[i], start);
    h[i] = last = l.cell;
    p[i] = old_p[l.cell];
  }
  return p;
}

double TransferReport::relative_excess_change() const {
  const double s = std::max(std::abs(excess_before), 1e-300);
  return (excess_after - excess_before) / s;
}

TransferReport transfer_report(const std::vector<double>& vp_old, const std::vector<double>& p_old,
                               const std::vector<double>& vp_new, const std::vector<double>& p_new, double beta) {
  TransferReport r;
  const double rho0 = kWaterDensity0;
  for (std::size_t i = 0; i < vp_old.size(); ++i) {
    r.mass_before += rho0 * (1 + beta * p_old[i]) * vp_old[i];
    r.excess_before += rho0 * beta * p_old[i] * vp_old[i];
  }
  for (std::size_t i = 0; i < vp_new.size(); ++i) {
    r.mass_after += rho0 * (1 + beta * p_new[i]) * vp_new[i];
    r.excess_after += rho0 * beta * p_new[i] * vp_new[i];
  }
  return r;
}

}  // namespace dfmdem::fluid
