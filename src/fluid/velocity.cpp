#include "fluid/velocity.hpp"

#include "fluid/solver.hpp"

namespace dfmdem::fluid {

CellVelocities cell_velocities(const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                               const std::vector<double>& porosity, const FlowNetwork& net,
                               const BoundaryPressure& bc, const std::vector<double>& p) {
  return velocities_from_fluxes(m, cg, fg, porosity, face_fluxes(net, p), boundary_fluxes(net, bc, p));
}

CellVelocities velocities_from_fluxes(const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                                      const std::vector<double>& porosity, const std::vector<double>& q,
                                      const std::vector<double>& qb) {
  const int nc = m.cell_count();
  std::vector<Vec3> sum(nc);
  for (int f = 0; f < m.interior_faces; ++f) {
    const int a = m.faces[f].cell[0], b = m.faces[f].cell[1];
    sum[a] += (fg.centroid[f] - cg.centroid[a]) * q[f];
    sum[b] -= (fg.centroid[f] - cg.centroid[b]) * q[f];
  }
  for (int b = 0; b < static_cast<int>(qb.size()); ++b) {
    const int f = m.interior_faces + b, c = m.faces[f].cell[0];
    sum[c] += (fg.centroid[f] - cg.centroid[c]) * qb[b];
  }
  CellVelocities v;
  v.interstitial.resize(nc);
  v.darcy.resize(nc);
  for (int c = 0; c < nc; ++c) {
    v.darcy[c] = cg.volume[c] > 0 ? sum[c] / cg.volume[c] : Vec3{};
    v.interstitial[c] = porosity[c] > 0 ? v.darcy[c] / porosity[c] : Vec3{};
  }
  return v;
}

}  // namespace dfmdem::fluid
