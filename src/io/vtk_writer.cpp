#include "io/vtk_writer.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace dfmdem {

namespace {

void write_array(std::ostream& out, const VtkArray& a) {
  fmt::print(
      out, "<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n",
      a.name, a.components);
  for (std::size_t k = 0; k < a.values.size(); ++k)
    fmt::print(out, "{:.9g}{}", a.values[k],
               (k + 1) % (3 * static_cast<std::size_t>(a.components)) == 0 ? "\n" : " ");
  out << "\n</DataArray>\n";
}

VtkArray vec_array(const std::string& name, const std::vector<Vec3>& v) {
  VtkArray a{name, 3, {}};
  a.values.reserve(3 * v.size());
  for (const auto& x : v) a.values.insert(a.values.end(), {x.x, x.y, x.z});
  return a;
}

}  // namespace

void write_unstructured_vtu(const std::string& path, const std::vector<Vec3>& points,
                            const std::vector<std::vector<std::uint32_t>>& cells, int vtk_cell_type,
                            const std::vector<VtkArray>& point_data,
                            const std::vector<VtkArray>& cell_data) {
  for (const auto& a : point_data)
    if (a.values.size() != a.components * points.size())
      throw std::invalid_argument("VTK point array '" + a.name + "' has the wrong size");
  for (const auto& a : cell_data)
    if (a.values.size() != a.components * cells.size())
      throw std::invalid_argument("VTK cell array '" + a.name + "' has the wrong size");
  write_atomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
           "byte_order=\"LittleEndian\">\n"
           "<UnstructuredGrid>\n";
    fmt::print(out, "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", points.size(),
               cells.size());
    out << "<Points>\n";
    write_array(out, vec_array("Points", points));
    out << "</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
           "format=\"ascii\">\n";
    for (const auto& c : cells) {
      for (auto q : c) fmt::print(out, "{} ", q);
      out << "\n";
    }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    std::size_t off = 0;
    for (const auto& c : cells) fmt::print(out, "{}\n", off += c.size());
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < cells.size(); ++k) fmt::print(out, "{}\n", vtk_cell_type);
    out << "</DataArray>\n</Cells>\n<PointData>\n";
    for (const auto& a : point_data) write_array(out, a);
    out << "</PointData>\n<CellData>\n";
    for (const auto& a : cell_data) write_array(out, a);
    out << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  });
}

void write_particles_vtu(const std::string& path, const ParticleStore& p,
                         const std::vector<VtkArray>& extra) {
  const std::size_t n = p.size();
  std::vector<std::vector<std::uint32_t>> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = {static_cast<std::uint32_t>(i)};
  std::vector<VtkArray> data;
  VtkArray radius{"radius", 1, p.r}, kind{"kind", 1, {}}, mat{"material", 1, {}}, id{"id", 1, {}};
  for (std::size_t i = 0; i < n; ++i) {
    kind.values.push_back(static_cast<double>(p.kind[i]));
    mat.values.push_back(p.mat[i]);
    id.values.push_back(static_cast<double>(p.id[i]));
  }
  data.push_back(radius);
  data.push_back(kind);
  data.push_back(mat);
  data.push_back(id);
  data.push_back(vec_array("velocity", p.v));
  data.push_back(vec_array("angular_velocity", p.w));
  data.push_back(vec_array("force", p.f));
  for (const auto& a : extra) data.push_back(a);
  write_unstructured_vtu(path, p.x, cells, 1, data, {});
}

void write_walls_vtu(const std::string& path, const std::vector<Wall>& walls, const Vec3& lo,
                     const Vec3& hi) {
  std::vector<Vec3> pts;
  std::vector<std::vector<std::uint32_t>> quads;
  VtkArray wall_id{"wall", 1, {}}, force{"force", 3, {}};
  auto quad = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, std::size_t w) {
    const auto base = static_cast<std::uint32_t>(pts.size());
    pts.insert(pts.end(), {a, b, c, d});
    quads.push_back({base, base + 1, base + 2, base + 3});
    wall_id.values.push_back(static_cast<double>(w));
    force.values.insert(force.values.end(), {walls[w].force.x, walls[w].force.y, walls[w].force.z});
  };
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    if (const auto* pl = std::get_if<PlaneGeom>(&wall.geom)) {
      // Axis-aligned planes span the box; others are drawn as a box-sized square.
      int ax = 0;
      for (int k = 1; k < 3; ++k)
        if (std::abs(pl->normal[k]) > std::abs(pl->normal[ax])) ax = k;
      const int u = (ax + 1) % 3, v = (ax + 2) % 3;
      auto at = [&](double su, double sv) {
        Vec3 x;
        x[u] = su;
        x[v] = sv;
        x[ax] = pl->point[ax] -
                ((x[u] - pl->point[u]) * pl->normal[u] + (x[v] - pl->point[v]) * pl->normal[v]) /
                    pl->normal[ax];
        return x;
      };
      quad(at(lo[u], lo[v]), at(hi[u], lo[v]), at(hi[u], hi[v]), at(lo[u], hi[v]), w);
    } else if (const auto* cy = std::get_if<CylinderGeom>(&wall.geom)) {
      const int segments = 48;
      const Vec3 e1 = std::abs(cy->axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      const Vec3 a = cross(cy->axis, e1) / norm(cross(cy->axis, e1));
      const Vec3 b = cross(cy->axis, a);
      const double z0 = dot(lo - cy->axis_point, cy->axis), z1 = dot(hi - cy->axis_point, cy->axis);
      for (int s = 0; s < segments; ++s) {
        const double t0 = 2 * std::numbers::pi * s / segments,
                     t1 = 2 * std::numbers::pi * (s + 1) / segments;
        const Vec3 r0 = cy->radius * (std::cos(t0) * a + std::sin(t0) * b);
        const Vec3 r1 = cy->radius * (std::cos(t1) * a + std::sin(t1) * b);
        const Vec3 c0 = cy->axis_point + z0 * cy->axis, c1 = cy->axis_point + z1 * cy->axis;
        quad(c0 + r0, c0 + r1, c1 + r1, c1 + r0, w);
      }
    } else if (const auto* pt = std::get_if<PlateGeom>(&wall.geom)) {
      const double z = pt->point.z;
      quad({lo.x, lo.y, z}, {hi.x, lo.y, z}, {hi.x, hi.y, z}, {lo.x, hi.y, z}, w);
    }
  }
  write_unstructured_vtu(path, pts, quads, 9, {}, {wall_id, force});
}

void PvdSeries::add(double time, const std::string& relative_file) {
  entries_.emplace_back(time, relative_file);
  write();
}

void PvdSeries::restore(std::vector<std::pair<double, std::string>> entries) {
  entries_ = std::move(entries);
  write();
}

void PvdSeries::write() const {
  write_atomically(path_, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
    for (const auto& [t, f] : entries_)
      fmt::print(out, "<DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", t, f);
    out << "</Collection>\n</VTKFile>\n";
  });
}

}  // namespace dfmdem
