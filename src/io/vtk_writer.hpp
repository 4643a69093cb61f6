#pragma once
// ParaView output (VTK XML) from plain arrays: unstructured grids with
// per-point and per-cell arrays, and .pvd collections that tie snapshots to
// simulation time (sim/snapshots.hpp writes the engines' particles, walls,
// contacts and fluid cells with them). Every file is written atomically.
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace dfmdem {

// Named per-point or per-cell arrays for a snapshot.
struct VtkArray {
  std::string name;
  int components = 1;          // 1 or 3
  std::vector<double> values;  // size = components x count
};

// Generic unstructured grid: points, cells given as point-index lists of one
// VTK cell type (1 vertex, 3 line, 5 triangle, 9 quad, 10 tetra), arrays.
void write_unstructured_vtu(const std::string& path, const std::vector<Vec3>& points,
                            const std::vector<std::vector<std::uint32_t>>& cells, int vtk_cell_type,
                            const std::vector<VtkArray>& point_data,
                            const std::vector<VtkArray>& cell_data);

// A 3-component array from vectors.
VtkArray vtk_vector_array(const std::string& name, const std::vector<Vec3>& v);

// A .pvd time series: add() records a snapshot file (relative to the .pvd)
// and rewrites the collection, so it is valid after every snapshot.
class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  void add(double time, const std::string& relative_file);
  // The snapshots recorded so far; restore() replaces them and rewrites the
  // collection (a restart continuing a series).
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  void restore(std::vector<std::pair<double, std::string>> entries);

 private:
  void write() const;
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace dfmdem
