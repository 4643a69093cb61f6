#pragma once
// Cell velocities from face fluxes (SPEC §5.4): interstitial
// v_i = (1 / (phi_i V_i)) sum_f Q_f (x_f - x_c,i) with Q_f the outward face
// flux (exact for a uniform Darcy flux), Darcy velocity q_i = phi_i v_i.
#include <vector>

#include "fluid/geometry.hpp"
#include "fluid/network.hpp"

namespace dfmdem::fluid {

struct CellVelocities {
  std::vector<Vec3> interstitial;  // v [m/s]
  std::vector<Vec3> darcy;         // q = phi v [m/s]
};

CellVelocities cell_velocities(const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                               const std::vector<double>& porosity, const FlowNetwork& net,
                               const BoundaryPressure& bc, const std::vector<double>& p);

// The same from given fluxes: q_interior[f] from faces[f].cell[0] to cell[1],
// q_boundary[b] out of the domain through hull face interior_faces + b [m^3/s].
CellVelocities velocities_from_fluxes(const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                                      const std::vector<double>& porosity, const std::vector<double>& q_interior,
                                      const std::vector<double>& q_boundary);

}  // namespace dfmdem::fluid
