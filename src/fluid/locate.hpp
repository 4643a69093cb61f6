#pragma once
// Point location in a TetMesh by walking through faces from a start cell
// (visibility walk; terminates on Delaunay meshes), with brute force as the
// reference and fallback.
#include <vector>

#include "fluid/mesh.hpp"

namespace dfmdem::fluid {

struct Location {
  int cell = -1;         // containing cell, or the hull cell where the walk left the mesh
  bool inside = false;   // false: x is outside the hull (cell is the last cell visited)
  int steps = 0;         // cells visited
};

// Barycentric coordinates of x in cell c (sum to 1; all >= 0 inside).
std::array<double, 4> barycentric(const TetMesh& m, int c, const Vec3& x);

// Walks from start (any valid cell id; clamped to 0 if out of range) to the
// cell containing x. Points on a shared face may land in either cell.
Location locate_walk(const TetMesh& m, const Vec3& x, int start);

// Every cell tested; returns the first whose barycentric coordinates are all
// >= -tol, or inside = false.
Location locate_brute(const TetMesh& m, const Vec3& x, double tol = 1e-12);

// Indices of points in Morton (Z-curve) order over their bounding box, so that
// consecutive points are close: chained walks then take a few steps each.
std::vector<int> spatial_order(const std::vector<Vec3>& points);

// Locates many points, each walk starting from hint[i] (its previous cell;
// -1 or stale values are fine: such points are walked in spatial order, each
// from the cell of the one before). Updates hint with the result. Returns the
// number of points outside the hull (booked to the nearest hull cell found).
int locate_all(const TetMesh& m, const std::vector<Vec3>& points, std::vector<int>& hint);

}  // namespace dfmdem::fluid
