#include "sim/specimen_landing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace dfmdem {
namespace {

// Uniform grid of particle indices over the particles' bounding box, for
// the neighbour queries of one moving grain (a query box reaches r + r_max
// around it). Cells of the median diameter, at least half the largest
// radius: with cells of the largest diameter a fine of a gap-graded soil
// (S4: 0.8 mm fines, 5 mm coarse) checked ~2,000 neighbours per push,
// with these ~150.
class Grid {
 public:
  explicit Grid(const ParticleStore& P) {
    lo_ = hi_ = P.size() ? P.x[0] : Vec3{};
    for (std::size_t i = 0; i < P.size(); ++i) {
      lo_ = {std::min(lo_.x, P.x[i].x), std::min(lo_.y, P.x[i].y), std::min(lo_.z, P.x[i].z)};
      hi_ = {std::max(hi_.x, P.x[i].x), std::max(hi_.y, P.x[i].y), std::max(hi_.z, P.x[i].z)};
      r_max_ = std::max(r_max_, P.r[i]);
    }
    double r_median = r_max_;
    if (P.size()) {
      std::vector<double> r(P.r.begin(), P.r.begin() + static_cast<std::ptrdiff_t>(P.size()));
      std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
      r_median = r[r.size() / 2];
    }
    cell_ = std::max(std::max(2.0 * r_median, 0.5 * r_max_), 1e-12);
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(std::ceil((hi_[a] - lo_[a]) / cell_)) + 1);
    while (static_cast<double>(n_[0]) * n_[1] * n_[2] > 2e7) {  // cap the memory for sparse clouds
      cell_ *= 2;
      for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(std::ceil((hi_[a] - lo_[a]) / cell_)) + 1);
    }
    cells_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], {});
    for (std::size_t i = 0; i < P.size(); ++i) insert(i, P.x[i]);
  }
  double r_max() const { return r_max_; }
  void insert(std::size_t i, const Vec3& x) { cells_[index(x)].push_back(static_cast<std::uint32_t>(i)); }
  void erase(std::size_t i, const Vec3& x) {
    auto& c = cells_[index(x)];
    c.erase(std::find(c.begin(), c.end(), static_cast<std::uint32_t>(i)));
  }
  // Calls f(j) for every particle whose cell overlaps the box x +- reach.
  template <class F>
  void around(const Vec3& x, double reach, F&& f) const {
    std::array<int, 3> a{}, b{};
    for (int k = 0; k < 3; ++k) {
      a[k] = clamp_cell(static_cast<int>(std::floor((x[k] - reach - lo_[k]) / cell_)), k);
      b[k] = clamp_cell(static_cast<int>(std::floor((x[k] + reach - lo_[k]) / cell_)), k);
    }
    for (int i = a[0]; i <= b[0]; ++i)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int k = a[2]; k <= b[2]; ++k)
          for (const std::uint32_t p : cells_[(static_cast<std::size_t>(i) * n_[1] + j) * n_[2] + k]) f(p);
  }

 private:
  int clamp_cell(int c, int axis) const { return std::clamp(c, 0, n_[axis] - 1); }
  std::size_t index(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = clamp_cell(static_cast<int>(std::floor((x[k] - lo_[k]) / cell_)), k);
    return (static_cast<std::size_t>(c[0]) * n_[1] + c[1]) * n_[2] + c[2];
  }
  Vec3 lo_, hi_;
  double r_max_ = 0, cell_ = 1;
  std::array<int, 3> n_{1, 1, 1};
  std::vector<std::vector<std::uint32_t>> cells_;
};

// Is the weight (along -z) carried by non-negative forces along the support
// normals? (Non-negative least squares by enumeration of the subsets of at
// most three normals: the active sets here are small.)
bool weight_carried(const std::vector<Vec3>& n) {
  const Vec3 up{0, 0, 1};
  constexpr double kResidual = 1e-4;
  const std::size_t m = n.size();
  for (std::size_t a = 0; a < m; ++a) {
    if (n[a].z > 1.0 - 0.5 * kResidual * kResidual) return true;  // one support under the centre
    for (std::size_t b = a + 1; b < m; ++b) {
      // up = la n_a + lb n_b + residual: 2x2 normal equations.
      const double aa = dot(n[a], n[a]), ab = dot(n[a], n[b]), bb = dot(n[b], n[b]);
      const double ua = dot(up, n[a]), ub = dot(up, n[b]), det = aa * bb - ab * ab;
      if (det > 1e-12) {
        const double la = (ua * bb - ub * ab) / det, lb = (ub * aa - ua * ab) / det;
        if (la >= 0 && lb >= 0 && norm(up - la * n[a] - lb * n[b]) < kResidual) return true;
      }
      for (std::size_t c = b + 1; c < m; ++c) {
        const double d = dot(n[a], cross(n[b], n[c]));
        if (std::abs(d) < 1e-9) continue;
        // Cramer's rule for up = la n_a + lb n_b + lc n_c.
        const double la = dot(up, cross(n[b], n[c])) / d, lb = dot(n[a], cross(up, n[c])) / d,
                     lc = dot(n[a], cross(n[b], up)) / d;
        if (la >= 0 && lb >= 0 && lc >= 0) return true;
      }
    }
  }
  return false;
}

}  // namespace

LandingResult land_grains(ParticleStore& P, const std::vector<Wall>& walls, const std::vector<std::size_t>& which,
                          double z_floor, const LandingOptions& opt) {
  LandingResult res;
  Grid grid(P);
  std::vector<std::size_t> order = which;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return P.x[a].z < P.x[b].z; });
  std::vector<Vec3> normals;
  double drop_sum = 0;
  for (const std::size_t i : order) {
    const double r = P.r[i], gap = opt.gap * r, reach = r + grid.r_max() + gap;
    const Vec3 start = P.x[i];
    if (opt.keep_loaded) {  // a grain that carries another stays: moving it would drop that one
      bool loaded = false;
      grid.around(start, reach + 1e-3 * r, [&](std::size_t j) {
        if (j == i || P.x[j].z <= start.z) return;
        loaded = loaded || norm(P.x[j] - start) < r + P.r[j] + 1e-3 * r;
      });
      if (loaded) {
        ++res.kept;
        continue;
      }
    }
    grid.erase(i, start);
    // Pushes q out of every partner (to a clearance of gap) until the
    // largest overlap left is below `accept`; returns it.
    const auto project = [&](Vec3& q, double accept) {
      double worst = 0;
      for (int pass = 0; pass < 200; ++pass) {
        worst = 0;
        grid.around(q, reach, [&](std::size_t j) {
          const Vec3 d = q - P.x[j];
          const double want = r + P.r[j] + gap, dist = norm(d);
          if (dist >= want) return;
          worst = std::max(worst, want - dist);
          q += (dist > 0 ? d / dist : Vec3{0, 0, 1}) * (want - dist);
        });
        for (const Wall& w : walls)
          for (int f = 0; f < wall_features(w); ++f) {
            const WallPoint wp = wall_feature(w, q, f);
            if (wp.dist >= r + gap) continue;
            worst = std::max(worst, r + gap - wp.dist);
            q -= wp.n * (r + gap - wp.dist);
          }
        if (worst < accept) break;
      }
      return worst;
    };
    // Is the weight carried by the partners within tol of touching?
    const auto supported = [&](const Vec3& q, double tol) {
      normals.clear();
      grid.around(q, reach + tol, [&](std::size_t j) {
        const Vec3 d = q - P.x[j];
        const double dist = norm(d);
        if (dist < r + P.r[j] + gap + tol && dist > 0) normals.push_back(d / dist);
      });
      for (const Wall& w : walls)
        for (int f = 0; f < wall_features(w); ++f) {  // a grain over a plate's hole rests on its edges
          const WallPoint wp = wall_feature(w, q, f);
          if (wp.dist < r + gap + tol) normals.push_back(-1.0 * wp.n);
        }
      return weight_carried(normals);
    };
    Vec3 p = start;
    project(p, 1e-9 * r);
    double h = opt.first_step * r;
    bool fell = false;
    std::size_t it = 0;
    Vec3 last_move{};
    const double z_lowest = opt.z_lowest_by_id ? (*opt.z_lowest_by_id)[static_cast<std::size_t>(P.id[i])]
                                               : -std::numeric_limits<double>::infinity();
    bool held = false;
    // The descent stops where the supports within tol carry the weight; the
    // tolerance then tightens (a grain stopped 1e-3 r above its pocket would
    // hit it at sqrt(2 g 1e-3 r) in the dynamics and shake its neighbours).
    for (const double level : {1e-3, 1e-5, 1e-7}) {
      const double tol = level * r, accept = 0.01 * tol;
      project(p, accept);
      for (; it < opt.max_iterations; ++it) {
        if (supported(p, tol)) break;
        Vec3 q = p - Vec3{0, 0, h};
        // A step into a crevice the pushes cannot resolve is not taken: p
        // stays a position without overlaps, the step halves.
        if (project(q, accept) > accept) {
          h *= 0.5;
          if (h < accept) break;
          continue;
        }
        if (q.z + r < z_floor) {
          fell = true;
          p = q;
          break;
        }
        if (q.z < z_lowest) {
          held = true;
          break;
        }
        // No progress while unsupported (a tight spot between partners), or
        // a step back (an edge it rocks across): a finer step finds the way
        // out, or settles it where it is.
        const Vec3 move = q - p;
        const bool back = dot(move, last_move) < 0;
        last_move = move;
        if (norm(move) < 1e-3 * h || back) {
          h *= 0.5;
          if (h < accept) break;
        }
        p = q;
      }
      if (fell || held) break;
      h = std::max(tol, h);
    }
    res.held += held;
    if (it == opt.max_iterations) {
      ++res.not_converged;
    }
    if (fell) {
      res.fell.push_back(i);
      ++res.fell_through;
      P.x[i] = p;
      grid.insert(i, p);
      continue;
    }
    const double drop = start.z - p.z;
    if (drop > 1e-3 * r) {
      ++res.moved;
      drop_sum += drop;
      res.drop_max = std::max(res.drop_max, drop);
    }
    P.x[i] = p;
    grid.insert(i, p);
  }
  if (res.moved) res.drop_mean = drop_sum / static_cast<double>(res.moved);
  std::sort(res.fell.begin(), res.fell.end());
  return res;
}

}  // namespace dfmdem
