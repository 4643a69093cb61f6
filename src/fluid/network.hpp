#pragma once
// FlowNetwork: the discrete Darcy problem the solvers work on, independent of
// how it was built (tetrahedral mesh or 1D column). Cell i stores fluid in its
// pore volume; interior face f conducts g_f (p_a - p_b) [m^3/s] from a to b;
// boundary face b conducts bg_b (p_cell - p_surface) out of the domain when
// its surface carries a prescribed pressure, nothing when it is impermeable.
#include <cmath>
#include <vector>

#include "fluid/mesh.hpp"

namespace dfmdem::fluid {

struct FlowNetwork {
  int cells = 0;
  std::vector<double> pore_volume;  // V_p [m^3]
  std::vector<int> face_a, face_b;  // interior faces (cell ids)
  std::vector<double> g;            // interior conductance [m^3/(Pa s)]
  std::vector<int> bcell;           // boundary faces: the cell inside
  std::vector<Surface> bsurface;    // the container surface
  std::vector<double> bg;           // conductance cell -> surface [m^3/(Pa s)]
  // Non-Darcy faces (FlowLaw::Forchheimer; empty for Darcy): the face law
  // dp = Q / g_darcy (1 + c |Q|) (c: inertia, binertia), i.e. Q = g dp with
  // the secant conductance g = 2 g_darcy / (1 + sqrt(1 + 4 c g_darcy |dp|));
  // g and bg above are then the secant conductances of the pressure they were
  // last set from (apply_flow_law).
  std::vector<double> g_darcy, bg_darcy;  // linear conductances [m^3/(Pa s)]
  std::vector<double> inertia, binertia;  // inertial coefficients c [s/m^3]
  bool nonlinear() const { return !inertia.empty(); }
  // Built from a TetMesh: interior face f is mesh face f, boundary face b is
  // mesh face interior_faces + b (the mesh's order).
  int interior_faces() const { return static_cast<int>(g.size()); }
  int boundary_faces() const { return static_cast<int>(bg.size()); }
};

// Secant conductance of a Forchheimer face (see FlowNetwork): the exact
// Q / dp of the face law for the pressure drop |dp| [Pa].
inline double secant_conductance(double g_darcy, double c, double dp_abs) {
  const double x = 4.0 * c * g_darcy * dp_abs;
  return 2.0 * g_darcy / (1.0 + std::sqrt(1.0 + x));
}

// Pressure boundary conditions: a prescribed pressure per surface, or none
// (impermeable). Indexed by Surface.
struct BoundaryPressure {
  bool prescribed[kSurfaceCount] = {false, false, false, false};
  double p[kSurfaceCount] = {0, 0, 0, 0};  // [Pa]
  static BoundaryPressure top_bottom(double p_top, double p_bottom) {
    BoundaryPressure b;
    b.prescribed[static_cast<int>(Surface::Top)] = true;
    b.prescribed[static_cast<int>(Surface::Bottom)] = true;
    b.p[static_cast<int>(Surface::Top)] = p_top;
    b.p[static_cast<int>(Surface::Bottom)] = p_bottom;
    return b;
  }
  bool is_prescribed(Surface s) const { return prescribed[static_cast<int>(s)]; }
  double at(Surface s) const { return p[static_cast<int>(s)]; }
};

}  // namespace dfmdem::fluid
