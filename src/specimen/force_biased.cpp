#include "specimen/force_biased.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace dfmdem {

namespace {

// Pairs of spheres closer than scale (r_i + r_j) + pad, from a uniform grid
// of cells at least as wide as the largest such distance.
class PairFinder {
 public:
  PairFinder(const ContainerGeometry& box, double reach) : lo_(box.lo()) {
    const Vec3 hi = box.hi();
    h_ = std::max(reach, 1e-12);
    for (int k = 0; k < 3; ++k) n_[k] = std::max(1, static_cast<int>((hi[k] - lo_[k]) / h_));
    head_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], -1);
  }
  template <class F>
  void for_each_pair(const std::vector<Vec3>& x, F&& f) {
    std::fill(head_.begin(), head_.end(), -1);
    next_.assign(x.size(), -1);
    cell_.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      int c[3];
      for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>((x[i][k] - lo_[k]) / h_), 0, n_[k] - 1);
      cell_[i] = {c[0], c[1], c[2]};
      const std::size_t id = index(c[0], c[1], c[2]);
      next_[i] = head_[id];
      head_[id] = static_cast<int>(i);
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto& c = cell_[i];
      for (int a = std::max(0, c[2] - 1); a <= std::min(n_[2] - 1, c[2] + 1); ++a)
        for (int b = std::max(0, c[1] - 1); b <= std::min(n_[1] - 1, c[1] + 1); ++b)
          for (int d = std::max(0, c[0] - 1); d <= std::min(n_[0] - 1, c[0] + 1); ++d)
            for (int j = head_[index(d, b, a)]; j >= 0; j = next_[j])
              if (static_cast<std::size_t>(j) > i) f(i, static_cast<std::size_t>(j));
    }
  }

 private:
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i;
  }
  Vec3 lo_;
  double h_ = 1;
  int n_[3] = {1, 1, 1};
  std::vector<int> head_, next_;
  std::vector<std::array<int, 3>> cell_;
};

// Largest scale s at which sphere (x, r) stays inside the container at s r.
double wall_scale(const ContainerGeometry& box, const Vec3& x, double r) {
  const Vec3 lo = box.lo(), hi = box.hi();
  double s = std::min(x.z - lo.z, hi.z - x.z);
  if (box.shape == ContainerGeometry::Shape::Box) {
    s = std::min({s, x.x - lo.x, hi.x - x.x, x.y - lo.y, hi.y - x.y});
  } else {
    s = std::min(s, 0.5 * box.diameter - std::hypot(x.x, x.y));
  }
  return s / r;
}

// Puts sphere (x, r) back inside the container at radius s r.
void keep_inside(const ContainerGeometry& box, Vec3& x, double r) {
  const Vec3 lo = box.lo(), hi = box.hi();
  const auto clamp_axis = [&](int k) {
    if (hi[k] - lo[k] > 2 * r) x[k] = std::clamp(x[k], lo[k] + r, hi[k] - r);
    else x[k] = 0.5 * (lo[k] + hi[k]);
  };
  clamp_axis(2);
  if (box.shape == ContainerGeometry::Shape::Box) {
    clamp_axis(0);
    clamp_axis(1);
  } else {
    const double lim = std::max(0.0, 0.5 * box.diameter - r), rho = std::hypot(x.x, x.y);
    if (rho > lim && rho > 0) {
      x.x *= lim / rho;
      x.y *= lim / rho;
    }
  }
}

struct Pair {
  std::uint32_t i, j;
};

}  // namespace

ForceBiasedResult pack_force_biased(const ContainerGeometry& box, std::vector<PackingRecord>& spheres,
                                    const ForceBiasedOptions& opt,
                                    const std::function<void(const ForceBiasedResult&)>& progress) {
  if (!(opt.start_scale >= opt.target_scale) || !(opt.shrink_step > 0) || !(opt.relaxation > 0 && opt.relaxation <= 1))
    throw std::invalid_argument("pack_force_biased: needs start_scale >= target_scale, shrink_step > 0, 0 < relaxation <= 1");
  ForceBiasedResult res;
  res.outer_scale = opt.start_scale;
  const std::size_t n = spheres.size();
  if (n == 0) {
    res.inner_scale = res.outer_scale;
    res.reached = true;
    return res;
  }
  std::vector<Vec3> x(n), x_built(n), dx(n);
  std::vector<double> r(n), r3(n);
  double rmax = 0, rmin = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = spheres[i].x;
    r[i] = spheres[i].r;
    r3[i] = r[i] * r[i] * r[i];
    rmax = std::max(rmax, r[i]);
    rmin = std::min(rmin, r[i]);
  }
  const double skin = 0.2 * rmin;
  PairFinder grid(box, 2 * rmax * opt.start_scale * 1.001 + skin);
  std::vector<Pair> pairs;
  const auto build_pairs = [&](double scale, double pad) {
    pairs.clear();
    grid.for_each_pair(x, [&](std::size_t i, std::size_t j) {
      const double lim = scale * (r[i] + r[j]) + pad;
      if (norm2(x[j] - x[i]) < lim * lim) pairs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
    });
    x_built = x;
  };
  // Inner scale of the current positions, exact up to `scale` (pairs in the
  // list are all those closer than scale (r_i + r_j)).
  const auto inner_of_pairs = [&]() {
    double s = 1e300;
    for (const Pair& p : pairs) s = std::min(s, norm(x[p.j] - x[p.i]) / (r[p.i] + r[p.j]));
    return s;
  };
  const auto inner_of_walls = [&]() {
    double s = 1e300;
    for (std::size_t i = 0; i < n; ++i) s = std::min(s, wall_scale(box, x[i], r[i]));
    return s;
  };

  build_pairs(res.outer_scale, skin);
  double s_out = res.outer_scale;
  std::uint64_t it = 0;
  for (;; ++it) {
    // Pushes at the outer radii; the inner scale of the positions as they are.
    std::fill(dx.begin(), dx.end(), Vec3{});
    double s_pairs = 1e300;
    for (const Pair& p : pairs) {
      const Vec3 e = x[p.j] - x[p.i];
      const double d = norm(e), sum = r[p.i] + r[p.j];
      s_pairs = std::min(s_pairs, d / sum);
      const double ov = s_out * sum - d;
      if (ov <= 0) continue;
      const double wi = r3[p.j] / (r3[p.i] + r3[p.j]);  // the smaller sphere moves more
      // Coincident centres (two spheres clamped into one corner): apart along
      // a direction fixed by the pair, so that they separate deterministically.
      const Vec3 dir = d > 0 ? e : Vec3{std::cos(0.7 * p.i + 1.3 * p.j), std::sin(0.7 * p.i + 1.3 * p.j), 0.5};
      const Vec3 push = (opt.relaxation * ov / (d > 0 ? d : norm(dir))) * dir;
      dx[p.i] -= wi * push;
      dx[p.j] += (1 - wi) * push;
    }
    // Pairs not in the list are farther apart than s_out (r_i + r_j).
    const double s_in = std::min({s_pairs, s_out, inner_of_walls()});
    res.inner_scale = s_in;
    res.outer_scale = s_out;
    res.iterations = it;
    if (s_in >= opt.target_scale) break;            // the spheres fit at the target scale
    if (s_in >= s_out || it >= opt.max_iterations) break;  // jammed: nothing overlaps at the outer radii
    if (progress && opt.progress_every > 0 && it > 0 && it % opt.progress_every == 0) progress(res);
    double moved2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += dx[i];
      keep_inside(box, x[i], s_out * r[i]);
      moved2 = std::max(moved2, norm2(x[i] - x_built[i]));
    }
    s_out = std::max(opt.target_scale * 0.5, s_out - opt.shrink_step);
    if (4 * moved2 > skin * skin) build_pairs(s_out, skin);
  }
  // Exact inner scale of the final positions (up to the larger of the two scales).
  const double upto = std::max(res.outer_scale, opt.target_scale) * 1.001;
  build_pairs(upto, 0.0);
  res.inner_scale = std::min({inner_of_pairs(), inner_of_walls(), upto});
  res.reached = res.inner_scale >= opt.target_scale;
  for (std::size_t i = 0; i < n; ++i) spheres[i].x = x[i];
  return res;
}

double inner_scale_brute_force(const ContainerGeometry& box, const std::vector<PackingRecord>& spheres) {
  double s = 1e300;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    s = std::min(s, wall_scale(box, spheres[i].x, spheres[i].r));
    for (std::size_t j = i + 1; j < spheres.size(); ++j)
      s = std::min(s, norm(spheres[j].x - spheres[i].x) / (spheres[i].r + spheres[j].r));
  }
  return s;
}

}  // namespace dfmdem
