// Container surfaces: virtual boundary vertices, hull-face tags, face lists.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_set>

#include "fluid/mesh.hpp"

namespace dfmdem::fluid {

double Container::section_area() const {
  if (shape == Shape::Cylinder) return std::numbers::pi * radius * radius;
  return (hi.x - lo.x) * (hi.y - lo.y);
}

Container Container::snapped_box(const Vec3& lo, const Vec3& hi, double quantum) {
  Vec3 a, b;
  for (int k = 0; k < 3; ++k) {
    a[k] = std::round(lo[k] / quantum) * quantum;
    b[k] = std::round(hi[k] / quantum) * quantum;
  }
  return box(a, b);
}

namespace {

// Points on one planar rectangle or disc: lattice + projections, then the
// sliver filter. to3d maps surface coordinates (u, v) to space.
struct SurfacePoints {
  std::vector<Vec3> lattice;      // may be dropped near projections
  std::vector<Vec3> keep;         // always kept (edges, corners, projections)
  std::vector<std::int64_t> keep_source;  // per keep point: -1 fixed, else 8 x centre + surface
  void add_fixed(const Vec3& q) {
    keep.push_back(q);
    keep_source.push_back(-1);
  }
  void add_projection(const Vec3& q, std::size_t centre, int surface) {
    keep.push_back(q);
    keep_source.push_back(8 * static_cast<std::int64_t>(centre) + surface);
  }
};

void filter_and_append(SurfacePoints& s, double spacing, std::vector<Vec3>& out, std::vector<std::int64_t>& src) {
  const double min_d2 = 0.16 * spacing * spacing;
  for (const Vec3& q : s.lattice) {
    bool near = false;
    for (const Vec3& k : s.keep) {
      if (norm2(q - k) < min_d2) { near = true; break; }
    }
    if (!near) {
      out.push_back(q);
      src.push_back(-1);
    }
  }
  out.insert(out.end(), s.keep.begin(), s.keep.end());
  src.insert(src.end(), s.keep_source.begin(), s.keep_source.end());
}

int divisions(double length, double spacing) {
  return std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
}

bool projected(const std::vector<double>* radii, std::size_t i, const VirtualVertexOptions& o) {
  return !radii || (*radii)[i] >= o.min_projected_radius;
}

void box_virtuals(const Container& c, const std::vector<Vec3>& centres, const std::vector<double>* radii,
                  const VirtualVertexOptions& o, std::vector<Vec3>& out, std::vector<std::int64_t>& src) {
  // Each face: fixed axis a (0, 1, 2) at side lo/hi; u, v the other axes.
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const int nu = divisions(c.hi[u] - c.lo[u], o.spacing);
    const int nv = divisions(c.hi[v] - c.lo[v], o.spacing);
    for (int side = 0; side < 2; ++side) {
      const double w = side == 0 ? c.lo[a] : c.hi[a];
      SurfacePoints s;
      for (int i = 0; i <= nu; ++i) {
        for (int j = 0; j <= nv; ++j) {
          Vec3 q;
          q[a] = w;
          q[u] = c.lo[u] + (c.hi[u] - c.lo[u]) * i / nu;
          q[v] = c.lo[v] + (c.hi[v] - c.lo[v]) * j / nv;
          const bool edge = i == 0 || j == 0 || i == nu || j == nv;
          if (edge) s.add_fixed(q); else s.lattice.push_back(q);
        }
      }
      const double margin = 0.25 * o.spacing;  // projections keep off the edges
      for (std::size_t n = 0; n < centres.size(); ++n) {
        const Vec3& p = centres[n];
        if (!projected(radii, n, o) || std::abs(p[a] - w) > o.projection_distance) continue;
        Vec3 q = p;
        q[a] = w;
        if (q[u] < c.lo[u] + margin || q[u] > c.hi[u] - margin) continue;
        if (q[v] < c.lo[v] + margin || q[v] > c.hi[v] - margin) continue;
        s.add_projection(q, n, 2 * a + side);
      }
      filter_and_append(s, o.spacing, out, src);
    }
  }
}

void cylinder_virtuals(const Container& c, const std::vector<Vec3>& centres, const std::vector<double>* radii,
                       const VirtualVertexOptions& o, std::vector<Vec3>& out, std::vector<std::int64_t>& src) {
  const double cx = c.axis_xy.x, cy = c.axis_xy.y;
  const int nt = std::max(8, divisions(2 * std::numbers::pi * c.radius, o.spacing));
  const double R = c.radius;
  const int nz = divisions(c.height(), o.spacing);
  // Lateral surface (rims included: they are the discs' edges too).
  SurfacePoints lat;
  for (int k = 0; k <= nz; ++k) {
    const double z = c.lo.z + c.height() * k / nz;
    for (int i = 0; i < nt; ++i) {
      const double t = 2 * std::numbers::pi * i / nt;
      const Vec3 q{cx + R * std::cos(t), cy + R * std::sin(t), z};
      if (k == 0 || k == nz) lat.add_fixed(q); else lat.lattice.push_back(q);
    }
  }
  const double margin = 0.25 * o.spacing;
  for (std::size_t n = 0; n < centres.size(); ++n) {
    const Vec3& p = centres[n];
    const double dx = p.x - cx, dy = p.y - cy, rho = std::hypot(dx, dy);
    if (!projected(radii, n, o) || rho < 1e-12 || R - rho > o.projection_distance) continue;
    if (p.z < c.lo.z + margin || p.z > c.hi.z - margin) continue;
    lat.add_projection({cx + R * dx / rho, cy + R * dy / rho, p.z}, n, 0);
  }
  filter_and_append(lat, o.spacing, out, src);
  // Discs: square lattice inside R - 0.5 spacing, plus projections.
  for (int side = 0; side < 2; ++side) {
    const double z = side == 0 ? c.lo.z : c.hi.z;
    SurfacePoints s;
    const int n = divisions(2 * R, o.spacing);
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const Vec3 q{cx - R + 2 * R * i / n, cy - R + 2 * R * j / n, z};
        if (std::hypot(q.x - cx, q.y - cy) < R - 0.5 * o.spacing) s.lattice.push_back(q);
      }
    }
    for (std::size_t n = 0; n < centres.size(); ++n) {
      const Vec3& p = centres[n];
      if (!projected(radii, n, o) || std::abs(p.z - z) > o.projection_distance) continue;
      if (std::hypot(p.x - cx, p.y - cy) > R - margin) continue;
      s.add_projection({p.x, p.y, z}, n, 1 + side);
    }
    filter_and_append(s, o.spacing, out, src);
  }
}

struct Vec3Hash {
  std::size_t operator()(const Vec3& v) const {
    const auto h = [](double d) { return std::hash<long long>{}(std::llround(d * 1e9)); };
    return h(v.x) ^ (h(v.y) * 1000003u) ^ (h(v.z) * 998244353u);
  }
};
struct Vec3Eq {
  bool operator()(const Vec3& a, const Vec3& b) const {
    return std::llround(a.x * 1e9) == std::llround(b.x * 1e9) && std::llround(a.y * 1e9) == std::llround(b.y * 1e9) &&
           std::llround(a.z * 1e9) == std::llround(b.z * 1e9);
  }
};

}  // namespace

std::vector<Vec3> virtual_vertices(const Container& c, const std::vector<Vec3>& centres,
                                   const std::vector<double>* radii, const VirtualVertexOptions& opt,
                                   std::vector<std::int64_t>* sources) {
  std::vector<Vec3> raw;
  std::vector<std::int64_t> raw_src;
  if (c.shape == Container::Shape::Box) {
    box_virtuals(c, centres, radii, opt, raw, raw_src);
  } else {
    cylinder_virtuals(c, centres, radii, opt, raw, raw_src);
  }
  // Remove duplicates (edges and corners are shared by two or three faces).
  std::unordered_set<Vec3, Vec3Hash, Vec3Eq> seen;
  std::vector<Vec3> out;
  out.reserve(raw.size());
  if (sources) sources->clear();
  for (std::size_t k = 0; k < raw.size(); ++k) {
    if (!seen.insert(raw[k]).second) continue;
    out.push_back(raw[k]);
    if (sources) sources->push_back(raw_src[k]);
  }
  return out;
}

Surface classify_hull_face(const Container& c, const Vec3& a, const Vec3& b, const Vec3& d, double tol) {
  const auto on = [tol](double z, double w) { return std::abs(z - w) <= tol; };
  if (on(a.z, c.hi.z) && on(b.z, c.hi.z) && on(d.z, c.hi.z)) return Surface::Top;
  if (on(a.z, c.lo.z) && on(b.z, c.lo.z) && on(d.z, c.lo.z)) return Surface::Bottom;
  return Surface::Side;
}

void build_faces(TetMesh& m, const Container& c) {
  const int nc = m.cell_count();
  m.cell_face.assign(nc, {-1, -1, -1, -1});
  m.faces.clear();
  std::vector<Face> hull;
  const double tol = 1e-9 * std::max(1.0, norm(c.hi - c.lo));
  for (int ci = 0; ci < nc; ++ci) {
    for (int i = 0; i < 4; ++i) {
      const int nb = m.neighbour[ci][i];
      if (nb >= 0 && nb < ci) continue;  // made from the other side
      Face f;
      f.cell[0] = ci;
      f.local[0] = static_cast<std::uint8_t>(i);
      if (nb >= 0) {
        f.cell[1] = nb;
        int j = 0;
        while (j < 4 && m.neighbour[nb][j] != ci) ++j;
        f.local[1] = static_cast<std::uint8_t>(j);
        m.faces.push_back(f);
      } else {
        const auto& cv = m.cells[ci];
        const Vec3& a = m.x[cv[(i + 1) % 4]];
        const Vec3& b = m.x[cv[(i + 2) % 4]];
        const Vec3& d = m.x[cv[(i + 3) % 4]];
        f.surface = classify_hull_face(c, a, b, d, tol);
        hull.push_back(f);
      }
    }
  }
  m.interior_faces = static_cast<int>(m.faces.size());
  m.faces.insert(m.faces.end(), hull.begin(), hull.end());
  for (int fi = 0; fi < m.face_count(); ++fi) {
    const Face& f = m.faces[fi];
    m.cell_face[f.cell[0]][f.local[0]] = fi;
    if (f.cell[1] >= 0) m.cell_face[f.cell[1]][f.local[1]] = fi;
  }
}

}  // namespace dfmdem::fluid
