#pragma once
// ParaView output (VTK XML): particles as a point cloud with per-particle
// arrays (use the "Point Gaussian" representation, or Glyph scaled by
// "radius"), contacts as line cells, walls as surfaces, and .pvd collections
// that tie snapshots to simulation time. Every file is written atomically.
#include <string>
#include <vector>

#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dfmdem {

// Named per-point or per-cell arrays for a snapshot.
struct VtkArray {
  std::string name;
  int components = 1;          // 1 or 3
  std::vector<double> values;  // size = components x count
};

// Particles: points at the centres; arrays radius [m], velocity [m/s],
// angular_velocity [rad/s], force [N], kind (0 coarse, 1 fine, 2 boundary),
// material, id, plus `extra`.
void write_particles_vtu(const std::string& path, const ParticleStore& p,
                         const std::vector<VtkArray>& extra = {});

// Generic unstructured grid: points, cells given as point-index lists of one
// VTK cell type (1 vertex, 3 line, 5 triangle, 9 quad, 10 tetra), arrays.
void write_unstructured_vtu(const std::string& path, const std::vector<Vec3>& points,
                            const std::vector<std::vector<std::uint32_t>>& cells, int vtk_cell_type,
                            const std::vector<VtkArray>& point_data,
                            const std::vector<VtkArray>& cell_data);

// Walls as surfaces clipped to the box [lo, hi]: planes as quads, cylinders as
// a ring of quads, plates as a quad (holes are not drawn).
void write_walls_vtu(const std::string& path, const std::vector<Wall>& walls, const Vec3& lo,
                     const Vec3& hi);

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
