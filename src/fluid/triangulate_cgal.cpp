// The one translation unit that sees CGAL: Delaunay tetrahedralization of the
// mesh vertices, exported as flat arrays (TetMesh). Slow to compile (~20 s):
// keep everything else out of this file.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <cmath>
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

namespace {
// The vertex arrays of the mesh of `in`: particles, then virtual vertices.
void mesh_vertices(const MeshInput& in, TetMesh& m, std::vector<std::int64_t>* sources = nullptr) {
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
    if (vo.spacing <= 0) vo.spacing = ref_r > 0 ? vo.spacing_factor * ref_r : in.container.height() / 10;
    if (vo.projection_distance <= 0) vo.projection_distance = vo.projection_factor * vo.spacing;
    if (vo.min_projected_radius <= 0) vo.min_projected_radius = 0.5 * ref_r;
    const std::vector<Vec3> virt = virtual_vertices(in.container, centres, &m.radius, vo, sources);
    m.x.insert(m.x.end(), virt.begin(), virt.end());
    // Virtual solid fills the gaps along the walls and nothing else: a
    // virtual sphere's radius is at most its distance from the nearest
    // particle sphere (no grain is counted twice) and from the inlet and
    // outlet planes (open water: their own vertices carry none, and no
    // virtual solid floors the cells the flow enters by).
    for (const Vec3& q : virt) {
      double r = std::min({in.virtual_radius, q.z - in.container.lo.z, in.container.hi.z - q.z});
      for (std::size_t i = 0; i < n && r > 0; ++i) r = std::min(r, norm(q - m.x[i]) - m.radius[i]);
      m.radius.push_back(std::max(r, 0.0));
    }
    m.particle.insert(m.particle.end(), virt.size(), -1);
  }
}

// Inserts the vertices of m into the empty dt (spatially sorted, as CGAL's
// range constructor does).
void insert_vertices(Delaunay& dt, const TetMesh& m) {
  const int nv = m.vertex_count();
  std::vector<std::pair<Point, int>> pts;
  pts.reserve(nv);
  for (int i = 0; i < nv; ++i) pts.emplace_back(Point(m.x[i].x, m.x[i].y, m.x[i].z), i);
  dt.insert(pts.begin(), pts.end());
  if (dt.dimension() < 3) throw std::runtime_error("triangulate: fewer than 4 non-coplanar vertices");
  if (static_cast<int>(dt.number_of_vertices()) != nv) {
    throw std::runtime_error("triangulate: duplicate vertex positions (" + std::to_string(nv) + " points, " +
                             std::to_string(dt.number_of_vertices()) + " distinct)");
  }
}

// Cells (numbered in the triangulation's iteration order), neighbours, faces.
// Each cell lists its vertices in one order fixed by the vertex ids alone:
// ascending, with the last two swapped where that order is negatively
// oriented (an even permutation of CGAL's, which keeps the orientation). So
// a cell that two triangulations share has the same local order in both
// (CGAL's own order depends on the cell's history), and its geometry and a
// fine's walk through it are computed the same to the bit (book_fines,
// BookingReuse).
void export_cells(Delaunay& dt, TetMesh& m, const Container& container) {
  int id = 0;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) c->info() = id++;
  m.cells.resize(id);
  m.neighbour.resize(id);
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    const int ci = c->info();
    std::array<int, 4> local{0, 1, 2, 3};  // CGAL's index of each exported position
    std::sort(local.begin(), local.end(), [&](int a, int b) { return c->vertex(a)->info() < c->vertex(b)->info(); });
    int inversions = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) inversions += local[a] > local[b];
    if (inversions % 2 == 1) std::swap(local[2], local[3]);
    for (int i = 0; i < 4; ++i) {
      m.cells[ci][i] = c->vertex(local[i])->info();
      const auto nb = c->neighbor(local[i]);
      m.neighbour[ci][i] = dt.is_infinite(nb) ? -1 : nb->info();
    }
  }
  build_faces(m, container);
}

// True when dt, with its points as they are now, is still their Delaunay
// triangulation: finite cells positively oriented, and no face whose opposite
// vertex lies inside the cell's sphere (for a hull face: beyond its plane),
// decided with CGAL's symbolic perturbation like its own insertions. Locally
// Delaunay everywhere plus a convex hull is globally Delaunay.
bool still_delaunay(const Delaunay& dt) {
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    if (dt.orientation(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point()) !=
        CGAL::POSITIVE)
      return false;
  }
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    const bool c_inf = dt.is_infinite(c);
    for (int i = 0; i < 4; ++i) {
      const auto nb = c->neighbor(i);
      const bool nb_inf = dt.is_infinite(nb);
      if (!c_inf && (nb_inf || nb->info() < c->info())) continue;  // tested from the other side
      const auto q = nb->vertex(nb->index(c));
      if (dt.is_infinite(q)) continue;
      if (dt.side_of_sphere(c, q->point(), true) == CGAL::ON_BOUNDED_SIDE) return false;
    }
  }
  return true;
}
}  // namespace

TetMesh triangulate(const MeshInput& in) {
  TetMesh m;
  mesh_vertices(in, m);
  Delaunay dt;
  insert_vertices(dt, m);
  export_cells(dt, m, in.container);
  return m;
}

struct DelaunayCache::Impl {
  Delaunay dt;
  std::vector<Delaunay::Vertex_handle> vh;  // by vertex index
  int particle_vertices = 0;
  std::vector<std::int64_t> sources;  // what each virtual vertex is (virtual_vertices)
};

DelaunayCache::DelaunayCache() = default;
DelaunayCache::~DelaunayCache() = default;
DelaunayCache::DelaunayCache(DelaunayCache&&) noexcept = default;
DelaunayCache& DelaunayCache::operator=(DelaunayCache&&) noexcept = default;
bool DelaunayCache::empty() const { return !impl_; }

TetMesh DelaunayCache::triangulate(const MeshInput& in) {
  impl_.reset();
  TetMesh m;
  auto impl = std::make_unique<Impl>();
  mesh_vertices(in, m, &impl->sources);
  insert_vertices(impl->dt, m);
  export_cells(impl->dt, m, in.container);
  impl->vh.resize(m.vertex_count());
  impl->particle_vertices = m.particle_vertices;
  for (auto v = impl->dt.finite_vertices_begin(); v != impl->dt.finite_vertices_end(); ++v) impl->vh[v->info()] = v;
  impl_ = std::move(impl);
  return m;
}

bool DelaunayCache::try_moved(const MeshInput& in, TetMesh& out) {
  if (!impl_) return false;
  TetMesh m;
  std::vector<std::int64_t> sources;
  mesh_vertices(in, m, &sources);
  // The same vertices, moved: as many particles, and each virtual vertex the
  // same fixed point or the projection of the same centre on the same
  // surface (otherwise a vertex may stand for another point, and the mesh fold).
  if (m.vertex_count() != static_cast<int>(impl_->vh.size()) || m.particle_vertices != impl_->particle_vertices ||
      sources != impl_->sources) {
    impl_.reset();
    return false;
  }
  for (int i = 0; i < m.vertex_count(); ++i) impl_->vh[i]->set_point(Point(m.x[i].x, m.x[i].y, m.x[i].z));
  // The cells of a valid triangulation tile its hull once; all positive and
  // the hull the box itself, they fill exactly its volume (a fold would
  // cover some of it twice).
  if (in.add_virtuals && in.container.shape == Container::Shape::Box) {
    double v = 0;
    for (auto c = impl_->dt.finite_cells_begin(); c != impl_->dt.finite_cells_end(); ++c)
      v += CGAL::to_double(impl_->dt.tetrahedron(c).volume());
    const Vec3 e = in.container.hi - in.container.lo;
    if (std::abs(v - e.x * e.y * e.z) > 1e-9 * e.x * e.y * e.z) {
      impl_.reset();
      return false;
    }
  }
  if (!still_delaunay(impl_->dt)) {
    impl_.reset();  // its points moved: of no use any more
    return false;
  }
  export_cells(impl_->dt, m, in.container);
  out = std::move(m);
  return true;
}

}  // namespace dfmdem::fluid
