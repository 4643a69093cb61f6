#include "io/vtk_writer.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "core/atomic_file.hpp"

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

}  // namespace

VtkArray vtk_vector_array(const std::string& name, const std::vector<Vec3>& v) {
  VtkArray a{name, 3, {}};
  a.values.reserve(3 * v.size());
  for (const auto& x : v) a.values.insert(a.values.end(), {x.x, x.y, x.z});
  return a;
}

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
    write_array(out, vtk_vector_array("Points", points));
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
