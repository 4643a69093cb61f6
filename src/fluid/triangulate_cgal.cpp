// The one translation unit that sees CGAL: Delaunay tetrahedralization of the
// mesh vertices, exported as flat arrays (TetMesh). Slow to compile (~20 s):
// keep everything else out of this file.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <numeric>
#include <stdexcept>

#include "fluid/mesh.hpp"

namespace dfmdem::fluid {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<int, K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;
}  // namespace

TetMesh triangulate(const MeshInput& in) {
  TetMesh m;
  const auto& centres = *in.centres;
  const std::size_t n = centres.size();
  m.x = centres;
  if (in.radii) {
    m.radius = *in.radii;
  } else {
    m.radius.assign(n, 0.0);
  }
  if (in.particle_ids) {
    m.particle = *in.particle_ids;
  } else {
    m.particle.resize(n);
    std::iota(m.particle.begin(), m.particle.end(), 0);
  }
  m.particle_vertices = static_cast<int>(n);
  if (in.add_virtuals) {
    VirtualVertexOptions vo = in.virtuals;
    double r3 = 0, r4 = 0;
    for (double r : m.radius) {
      r3 += r * r * r;
      r4 += r * r * r * r;
    }
    const double ref_r = r3 > 0 ? r4 / r3 : 0.0;
    if (vo.spacing <= 0) vo.spacing = ref_r > 0 ? 2 * ref_r : in.container.height() / 10;
    if (vo.projection_distance <= 0) vo.projection_distance = 1.5 * vo.spacing;
    if (vo.min_projected_radius <= 0) vo.min_projected_radius = 0.5 * ref_r;
    const std::vector<Vec3> virt = virtual_vertices(in.container, centres, &m.radius, vo);
    m.x.insert(m.x.end(), virt.begin(), virt.end());
    m.radius.insert(m.radius.end(), virt.size(), in.virtual_radius);
    m.particle.insert(m.particle.end(), virt.size(), -1);
  }
  const int nv = m.vertex_count();
  std::vector<std::pair<Point, int>> pts;
  pts.reserve(nv);
  for (int i = 0; i < nv; ++i) pts.emplace_back(Point(m.x[i].x, m.x[i].y, m.x[i].z), i);
  Delaunay dt(pts.begin(), pts.end());
  if (dt.dimension() < 3) throw std::runtime_error("triangulate: fewer than 4 non-coplanar vertices");
  if (static_cast<int>(dt.number_of_vertices()) != nv) {
    throw std::runtime_error("triangulate: duplicate vertex positions (" + std::to_string(nv) + " points, " +
                             std::to_string(dt.number_of_vertices()) + " distinct)");
  }
  int id = 0;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) c->info() = id++;
  m.cells.resize(id);
  m.neighbour.resize(id);
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    const int ci = c->info();
    for (int i = 0; i < 4; ++i) {
      m.cells[ci][i] = c->vertex(i)->info();
      const auto nb = c->neighbor(i);
      m.neighbour[ci][i] = dt.is_infinite(nb) ? -1 : nb->info();
    }
  }
  build_faces(m, in.container);
  return m;
}

}  // namespace dfmdem::fluid
