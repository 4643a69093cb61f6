#include "fluid/column.hpp"

#include <cmath>

namespace dfmdem::fluid {

FlowNetwork column_1d(const ColumnSpec& s, std::vector<double>* z_centres) {
  const int n = static_cast<int>(std::lround(s.length / s.dx));
  FlowNetwork net;
  net.cells = n;
  net.pore_volume.assign(n, s.porosity * s.dx);
  const double g = s.permeability / (s.viscosity * s.dx);
  for (int k = 0; k + 1 < n; ++k) {
    net.face_a.push_back(k);
    net.face_b.push_back(k + 1);
    net.g.push_back(g);
  }
  net.bcell = {0, n - 1};
  net.bsurface = {Surface::Bottom, Surface::Top};
  net.bg = {2 * g, 2 * g};
  if (z_centres) {
    z_centres->resize(n);
    for (int k = 0; k < n; ++k) (*z_centres)[k] = (k + 0.5) * s.dx;
  }
  return net;
}

Column3d column_3d(const ColumnSpec& s) {
  const int nz = static_cast<int>(std::lround(s.length / s.dx));
  const int nxy = std::max(2, s.lattice_xy);
  const double h = s.width / (nxy - 1);
  std::vector<Vec3> pts;
  unsigned state = 12345u;
  const auto rnd = [&state] {  // deterministic jitter in [-1, 1)
    state = state * 1664525u + 1013904223u;
    return (state >> 8) * (2.0 / 16777216.0) - 1.0;
  };
  for (int k = 0; k <= nz; ++k) {
    for (int i = 0; i < nxy; ++i) {
      for (int j = 0; j < nxy; ++j) {
        Vec3 q{i * h, j * h, k * s.dx};
        const bool bx = i == 0 || i == nxy - 1, by = j == 0 || j == nxy - 1, bz = k == 0 || k == nz;
        if (!bx) q.x += s.jitter * h * rnd();
        if (!by) q.y += s.jitter * h * rnd();
        if (!bz) q.z += s.jitter * s.dx * rnd();
        pts.push_back(q);
      }
    }
  }
  Column3d c;
  MeshInput in;
  in.centres = &pts;
  in.container = Container::box({0, 0, 0}, {s.width, s.width, s.length});
  in.add_virtuals = false;
  c.mesh = triangulate(in);
  c.cells = cell_geometry(c.mesh, 0.0);
  c.faces = face_geometry(c.mesh, 0.0);
  c.medium = uniform_medium(c.cells, s.porosity, s.permeability);
  FluidOptions o;
  o.viscosity = s.viscosity;
  c.network = build_network(c.mesh, c.cells, c.faces, c.medium, o);
  return c;
}

double column_analytic(double z, double t, double p1, const ColumnSpec& s, double beta) {
  if (t <= 0) return z >= s.length ? p1 : 0.0;
  const double d = s.permeability / (s.viscosity * s.porosity * beta);
  return p1 * std::erfc((s.length - z) / (2 * std::sqrt(d * t)));
}

}  // namespace dfmdem::fluid
