#pragma once
// Figures of a mesh near its walls, shared by the wall tests and the long
// specimen checks: porosity by volume, floored cells at the ends, and the
// share of the flux carried by the layer along the side walls.
#include <algorithm>
#include <cmath>
#include <vector>

#include "fluid/dfm.hpp"
#include "fluid/sphere_tet.hpp"

namespace dfmdem::fluid {

struct WallFigures {
  double hull_volume = 0;              // sum of the cell volumes [m^3]
  double mesh_porosity = 0;            // 1 - (all solid, virtual included, + fines) / hull volume
  double mesh_porosity_particles = 0;  // the same without the virtual vertices' solid
  int floored = 0, floored_end = 0;    // floored cells; of them, with a face on the inlet/outlet
  int end_cells = 0;                   // cells with a face on the inlet/outlet
  int floored_end_by_grains = 0;       // floored end cells whose vertex balls alone fill them
  double layer = 0;                    // wall layer thickness [m]
  double layer_volume_share = 0, layer_flux_share = 0;  // of the layer, from cell volumes and q_z V
  double layer_porosity = 0, core_porosity = 0;         // pore / cell volume in the layer and inside it
};

// Distance of x from the container's side walls [m].
inline double side_wall_distance(const Container& c, const Vec3& x) {
  if (c.shape == Container::Shape::Cylinder)
    return c.radius - std::hypot(x.x - c.axis_xy.x, x.y - c.axis_xy.y);
  return std::min({x.x - c.lo.x, c.hi.x - x.x, x.y - c.lo.y, c.hi.y - x.y});
}

// layer: one third of the volume-weighted mean coarse diameter (sum r^4 / sum r^3).
inline WallFigures measure_wall(const DfmFluid& fluid, const Container& c, const std::vector<double>& coarse_r,
                                const BoundaryPressure& bc) {
  const TetMesh& m = fluid.mesh();
  const CellGeometry& cg = fluid.cells();
  const Medium& md = fluid.medium();
  const FinesBooking& fb = fluid.fines();
  WallFigures w;
  // The virtual vertices' solid in each cell: their exact ball parts.
  double solid = 0, virtual_solid = 0;
  for (int k = 0; k < m.cell_count(); ++k) {
    w.hull_volume += cg.volume[k];
    solid += cg.solid_volume[k] + (fb.volume.empty() ? 0.0 : fb.volume[k]);
    const auto& v = m.cells[k];
    for (int j = 0; j < 4; ++j) {
      if (v[j] < m.particle_vertices || !(m.radius[v[j]] > 0)) continue;
      const Vec3 &a = m.x[v[(j + 1) % 4]], &b = m.x[v[(j + 2) % 4]], &d = m.x[v[(j + 3) % 4]];
      virtual_solid += vertex_ball_in_tet(m.x[v[j]], a, b, d, m.radius[v[j]]).volume;
    }
  }
  w.mesh_porosity = 1.0 - solid / w.hull_volume;
  w.mesh_porosity_particles = 1.0 - (solid - virtual_solid) / w.hull_volume;
  const double vt_floor = fluid.setup().options.porosity_min;
  std::vector<std::uint8_t> end(m.cell_count(), 0);
  for (int f = m.interior_faces; f < m.face_count(); ++f)
    if (m.faces[f].surface != Surface::Side) end[m.faces[f].cell[0]] = 1;
  for (int k = 0; k < m.cell_count(); ++k) {
    w.end_cells += end[k];
    if (md.pore_volume[k] <= vt_floor * std::max(cg.volume[k], 0.0) * (1 + 1e-9)) {
      ++w.floored;
      w.floored_end += end[k];
      // The vertex balls' own parts (no overflow, no fines, no virtual solid).
      double own = 0;
      for (int j = 0; j < 4; ++j) {
        const auto& v = m.cells[k];
        if (v[j] >= m.particle_vertices) continue;
        own += vertex_ball_in_tet(m.x[v[j]], m.x[v[(j + 1) % 4]], m.x[v[(j + 2) % 4]], m.x[v[(j + 3) % 4]],
                                  m.radius[v[j]]).volume;
      }
      if (end[k] && own >= (1 - vt_floor) * cg.volume[k] * (1 - 1e-9)) ++w.floored_end_by_grains;
    }
  }
  double r3 = 0, r4 = 0;
  for (double r : coarse_r) {
    r3 += r * r * r;
    r4 += r * r * r * r;
  }
  w.layer = 2.0 * r4 / r3 / 3.0;
  if (fluid.pressure().size() == static_cast<std::size_t>(m.cell_count())) {
    const CellVelocities cv = fluid.velocities(bc);
    double v_all = 0, v_layer = 0, q_all = 0, q_layer = 0, p_all = 0, p_layer = 0;
    for (int k = 0; k < m.cell_count(); ++k) {
      const double vol = std::max(cg.volume[k], 0.0), qv = -cv.darcy[k].z * vol;  // downward flow positive
      v_all += vol;
      q_all += qv;
      p_all += md.pore_volume[k];
      if (side_wall_distance(c, cg.centroid[k]) < w.layer) {
        v_layer += vol;
        q_layer += qv;
        p_layer += md.pore_volume[k];
      }
    }
    w.layer_volume_share = v_layer / v_all;
    w.layer_porosity = p_layer / v_layer;
    w.core_porosity = (p_all - p_layer) / (v_all - v_layer);
    w.layer_flux_share = q_all != 0 ? q_layer / q_all : 0.0;
  }
  return w;
}

}  // namespace dfmdem::fluid
