// Walking point location (Devillers, Pion & Teillaud 2002, "Walking in a
// triangulation": visibility walk, remembering the previous cell).
#include "fluid/locate.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "fluid/threads.hpp"

namespace dfmdem::fluid {

std::array<double, 4> barycentric(const TetMesh& m, int c, const Vec3& x) {
  const auto& v = m.cells[c];
  const Vec3 p[4] = {m.x[v[0]], m.x[v[1]], m.x[v[2]], m.x[v[3]]};
  const double vol = signed_volume(p[0], p[1], p[2], p[3]);
  std::array<double, 4> l{};
  for (int i = 0; i < 4; ++i) {
    Vec3 q[4] = {p[0], p[1], p[2], p[3]};
    q[i] = x;
    l[i] = signed_volume(q[0], q[1], q[2], q[3]) / vol;
  }
  return l;
}

Location locate_walk(const TetMesh& m, const Vec3& x, int start) {
  const int nc = m.cell_count();
  Location loc;
  int c = (start >= 0 && start < nc) ? start : 0;
  int previous = -1;
  unsigned rot = 0;
  for (int step = 0; step < nc + 8; ++step) {
    loc.steps = step + 1;
    const auto& v = m.cells[c];
    int next = -2;
    // Rotate the starting face so that a cycle cannot repeat forever.
    rot = rot * 1103515245u + 12345u;
    const int first = static_cast<int>((rot >> 16) & 3u);
    for (int t = 0; t < 4; ++t) {
      const int i = (first + t) & 3;
      const int nb = m.neighbour[c][i];
      if (nb == previous && nb >= 0) continue;
      Vec3 q[4] = {m.x[v[0]], m.x[v[1]], m.x[v[2]], m.x[v[3]]};
      q[i] = x;
      if (signed_volume(q[0], q[1], q[2], q[3]) < 0) {
        next = nb;
        break;
      }
    }
    if (next == -2) {  // no face separates x from the cell
      loc.cell = c;
      loc.inside = true;
      return loc;
    }
    if (next == -1) {  // x is beyond a hull face
      loc.cell = c;
      loc.inside = false;
      return loc;
    }
    previous = c;
    c = next;
  }
  return locate_brute(m, x);
}

Location locate_brute(const TetMesh& m, const Vec3& x, double tol) {
  Location loc;
  double best = -1e300;
  for (int c = 0; c < m.cell_count(); ++c) {
    const auto l = barycentric(m, c, x);
    const double mn = *std::min_element(l.begin(), l.end());
    loc.steps++;
    if (mn >= -tol) {
      loc.cell = c;
      loc.inside = true;
      return loc;
    }
    if (mn > best) {
      best = mn;
      loc.cell = c;
    }
  }
  return loc;
}

namespace {
// Spreads the low 10 bits of v to every third bit.
std::uint32_t spread3(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}
}  // namespace

std::vector<int> spatial_order(const std::vector<Vec3>& points) {
  const int n = static_cast<int>(points.size());
  std::vector<int> idx(n);
  if (n == 0) return idx;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& x : points) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  }
  std::vector<std::pair<std::uint32_t, int>> key(n);
  for (int i = 0; i < n; ++i) {
    std::uint32_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double span = hi[k] - lo[k];
      const double u = span > 0 ? (points[i][k] - lo[k]) / span : 0.0;
      code |= spread3(static_cast<std::uint32_t>(std::clamp(u, 0.0, 1.0) * 1023.0)) << k;
    }
    key[i] = {code, i};
  }
  std::sort(key.begin(), key.end());
  for (int i = 0; i < n; ++i) idx[i] = key[i].second;
  return idx;
}

int locate_all(const TetMesh& m, const std::vector<Vec3>& points, std::vector<int>& hint) {
  hint.resize(points.size(), -1);
  int outside = 0;
  // Walks from usable previous cells: independent, on the process's threads.
  const long n = static_cast<long>(points.size());
  const int T = loop_threads(points.size());
#pragma omp parallel for num_threads(T) if (T > 1) schedule(static) reduction(+ : outside)
  for (long i = 0; i < n; ++i) {
    if (hint[i] >= 0 && hint[i] < m.cell_count()) {
      const Location l = locate_walk(m, points[i], hint[i]);
      hint[i] = l.cell;
      if (!l.inside) ++outside;
    }
  }
  std::vector<int> fresh;  // points without a usable previous cell
  for (long i = 0; i < n; ++i)
    if (!(hint[i] >= 0 && hint[i] < m.cell_count())) fresh.push_back(static_cast<int>(i));
  if (fresh.empty()) return outside;
  std::vector<Vec3> pts(fresh.size());
  for (std::size_t k = 0; k < fresh.size(); ++k) pts[k] = points[fresh[k]];
  int last = 0;
  for (int k : spatial_order(pts)) {
    const int i = fresh[k];
    const Location l = locate_walk(m, points[i], last);
    hint[i] = last = l.cell;
    if (!l.inside) ++outside;
  }
  return outside;
}

}  // namespace dfmdem::fluid
