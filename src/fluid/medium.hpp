#pragma once
// Porosity with fines, Kozeny–Carman permeability and face conductances
// (docs/theory/fluid.md §2, §3).
#include <vector>

#include "fluid/geometry.hpp"
#include "fluid/network.hpp"
#include "fluid/options.hpp"

namespace dfmdem::fluid {

// Fines booked to cells (FluidOptions::fines_booking). By centre: the whole
// volume (and surface, for the Sauter diameter) of each fine goes to the cell
// containing its centre. By overlap: each cell the fine's sphere overlaps
// takes the exact part of its volume and surface inside it (ball_in_tet);
// the part beyond the hull is outside the fluid. A fine crossing a face (or
// leaving through the outlet) thus moves its volume continuously.
struct FinesBooking {
  std::vector<double> volume;   // per cell [m^3]
  std::vector<double> surface;  // per cell [m^2]
  // Each fine's parts (CSR): fine i's are [part_start[i], part_start[i+1]),
  // each a cell with the volume [m^3] and surface [m^2] booked there (one
  // part, its centre's cell, when booked by centre). The coupling shares a
  // cell's resistance by these surfaces.
  std::vector<int> part_start;
  std::vector<int> part_cell;
  std::vector<double> part_volume, part_surface;
  int outside = 0;              // fines whose centre lies outside the hull (booked to the nearest hull cell)
  // By overlap: the cells each fine's walk examined (CSR as the parts; its
  // centre's cell first), and how many fines took their parts from an
  // earlier booking (BookingReuse).
  std::vector<int> visit_start, visit_cell;
  int reused = 0;
};

// An earlier booking by overlap of the same fines at the same positions, on
// another triangulation of the same vertices (the old cells of a rebuild that
// changed the topology, moved to the current positions): a fine whose walk
// there examined only cells this mesh holds too (cell_map, matching_cells),
// from the cell its centre lies in here, takes its parts from it. The
// booking is the same to the bit as without.
struct BookingReuse {
  const FinesBooking* earlier = nullptr;
  const std::vector<int>* cell_map = nullptr;  // the earlier mesh's cell -> this mesh's, or -1
};

// Each cell of `from` -> the cell of `to` with the same vertices, listed in
// the same order, at the same positions and with the same hull faces, or -1
// (the cells a fine's walk and its exact parts see the same in both meshes).
std::vector<int> matching_cells(const TetMesh& from, const TetMesh& to);

// Locates each fine by walking from hint[i] (its previous cell; updated) and books it.
FinesBooking book_fines(const TetMesh& m, const std::vector<Vec3>& centres, const std::vector<double>& radii,
                        std::vector<int>& hint, FinesBookingRule rule = FinesBookingRule::Centre,
                        const BookingReuse* reuse = nullptr);


struct Medium {
  std::vector<double> pore_volume;     // V_p [m^3], >= porosity_min V_tet
  std::vector<double> porosity;        // phi [-]
  std::vector<double> grain_diameter;  // d_m [m]
  std::vector<double> permeability;    // K [m^2]
  // Ergun's inertial coefficient B = b rho_f (1 - phi) / (phi^3 d_m), phi as
  // for K (b = FluidOptions::ergun_inertial) [kg/m^4]: -grad p = (mu/K) q + B |q| q.
  std::vector<double> inertial;
  int floored = 0;                     // cells at the porosity floor
};

// Kozeny–Carman with c = 5, S = 6/d: K = d^2 phi^3 / (180 (1 - phi)^2) [m^2].
double kozeny_carman(double d, double phi);
// Ergun's inertial coefficient B = b rho (1 - phi) / (phi^3 d) [kg/m^4]
// (Ergun 1952, b = 1.75).
double ergun_inertial(double b, double rho, double d, double phi);

// Porosity phi = (V_tet - V_coarse - V_fine) / V_tet floored at porosity_min;
// d_m from options (Sauter of the cell's solids, or the fines diameter; cells
// without solids take the fines diameter, else the mean Sauter diameter);
// K = kozeny_carman(d_m, min(phi, porosity_max_kc)).
// fines may be null (no fines).
Medium compute_medium(const TetMesh& m, const CellGeometry& cg, const FinesBooking* fines, const FluidOptions& o);

// Uniform medium (S1 and tests): phi and K everywhere.
Medium uniform_medium(const CellGeometry& cg, double porosity, double permeability);

// Conductances: g_f = K_f A_f / (mu L_f), K_f the harmonic mean, L_f the
// centroid distance, A_f full or open area; boundary faces g = K A / (mu L),
// L the centroid's distance to the face. With FlowLaw::Forchheimer also the
// inertial coefficients c_f = B_f K_f / (mu A_f), B_f the mean of the two
// cells' B (the two half-paths in series), and g_darcy = g (the solver's g
// is then set by apply_flow_law).
FlowNetwork build_network(const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg, const Medium& md,
                          const FluidOptions& o);

// Updates only the conductances and pore volumes of an existing network
// (same topology); returns false if the topology differs.
bool update_network(FlowNetwork& net, const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                    const Medium& md, const FluidOptions& o);

}  // namespace dfmdem::fluid
