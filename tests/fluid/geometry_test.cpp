// Mesh adapter, cell geometry and walking point location (docs/theory/fluid.md §1–2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "fixtures.hpp"
#include "fluid/geometry.hpp"
#include "fluid/dfm.hpp"
#include "fluid/locate.hpp"
#include "fluid/medium.hpp"
#include "fluid/sphere_tet.hpp"
#include "fluid/velocity.hpp"

using namespace dfmdem;
using namespace dfmdem::fluid;

namespace {

TetMesh random_mesh(int n, unsigned seed, std::vector<Vec3>* pts_out = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::vector<Vec3> pts(n);
  std::vector<double> r(n, 0.03);
  for (auto& p : pts) p = {u(rng), u(rng), 2 * u(rng)};
  MeshInput in;
  in.centres = &pts;
  in.radii = &r;
  in.container = Container::box({0, 0, 0}, {1, 1, 2});
  in.virtuals.spacing = 0.12;
  if (pts_out) *pts_out = pts;
  return triangulate(in);
}

}  // namespace

TEST(FluidGeometry, SolidAngleClosedForms) {
  // Octant corner: 4 pi / 8.
  EXPECT_NEAR(solid_angle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), std::numbers::pi / 2, 1e-14);
  // Regular tetrahedron: acos(23/27).
  const Vec3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
  EXPECT_NEAR(solid_angle(a, b, c, d), std::acos(23.0 / 27.0), 1e-14);
  // Obtuse: a vertex nearly on the opposite face sees almost a hemisphere (atan2 branch).
  EXPECT_NEAR(solid_angle({0, 0, 1e-9}, {1, 0, 0}, {-0.5, 0.9, 0}, {-0.5, -0.9, 0}), 2 * std::numbers::pi, 1e-6);
}

TEST(FluidGeometry, MeshTilesTheBoxAndIsConsistent) {
  const TetMesh m = random_mesh(400, 1);
  const CellGeometry cg = cell_geometry(m, 0.0);
  const FaceGeometry fg = face_geometry(m, 0.0);
  double vol = 0;
  for (double v : cg.volume) {
    EXPECT_GT(v, 0);
    vol += v;
  }
  EXPECT_NEAR(vol, 2.0, 1e-12);
  // Neighbours are symmetric and faces reference their cells.
  for (int c = 0; c < m.cell_count(); ++c) {
    for (int i = 0; i < 4; ++i) {
      const int nb = m.neighbour[c][i];
      const Face& f = m.faces[m.cell_face[c][i]];
      if (nb < 0) {
        EXPECT_EQ(f.cell[1], -1);
        continue;
      }
      int back = 0;
      for (int j = 0; j < 4; ++j) back += m.neighbour[nb][j] == c;
      EXPECT_EQ(back, 1);
    }
  }
  // Hull faces tile the six box faces: top/bottom 1 m^2 each, sides 4 x 2 m^2.
  double area[kSurfaceCount] = {};
  for (int f = m.interior_faces; f < m.face_count(); ++f) area[static_cast<int>(m.faces[f].surface)] += fg.area[f];
  EXPECT_NEAR(area[static_cast<int>(Surface::Top)], 1.0, 1e-12);
  EXPECT_NEAR(area[static_cast<int>(Surface::Bottom)], 1.0, 1e-12);
  EXPECT_NEAR(area[static_cast<int>(Surface::Side)], 8.0, 1e-12);
  // Outward normals of the hull: divergence theorem sum A n = 0 over the hull.
  Vec3 s;
  for (int f = m.interior_faces; f < m.face_count(); ++f) s += fg.normal[f] * fg.area[f];
  EXPECT_LT(norm(s), 1e-12);
}

TEST(FluidGeometry, SolidAnglesAroundInteriorVertexSumTo4Pi) {
  const TetMesh m = random_mesh(300, 2);
  const CellGeometry cg = cell_geometry(m, 0.0);
  std::vector<double> sum(m.vertex_count(), 0.0);
  for (int c = 0; c < m.cell_count(); ++c) {
    for (int k = 0; k < 4; ++k) sum[m.cells[c][k]] += cg.solid_angle[c][k];
  }
  for (int v = 0; v < m.particle_vertices; ++v) EXPECT_NEAR(sum[v], 4 * std::numbers::pi, 1e-10) << "vertex " << v;
}

TEST(FluidGeometry, CoarseSolidVolumeOfSharedPackingAndClipping) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  MeshInput in;
  in.centres = &pk.coarse_x;
  in.radii = &pk.coarse_r;
  in.container = pk.box;
  const TetMesh m = triangulate(in);
  const CellGeometry cg = cell_geometry(m, 0.02);
  double sectors = 0, clipped = 0, spheres = 0;
  for (int c = 0; c < m.cell_count(); ++c) {
    for (int k = 0; k < 4; ++k) sectors += cg.solid_angle[c][k] * std::pow(m.radius[m.cells[c][k]], 3) / 3;
    clipped += cg.solid_volume[c];
    EXPECT_LE(cg.solid_volume[c], 0.98 * cg.volume[c] * (1 + 1e-12));
  }
  for (double r : pk.coarse_r) spheres += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // Without capping the sectors add up to the spheres exactly (solid angles sum to 4 pi).
  EXPECT_NEAR(sectors / spheres, 1.0, 1e-10);
  EXPECT_LE(clipped, sectors);
  std::printf("ch3 coarse mesh: %d cells, %d clipped (%.2f %% of the coarse volume removed)\n", m.cell_count(),
              cg.clipped_count, 100 * (sectors - clipped) / sectors);
  EXPECT_GT(cg.clipped_count, 0);
  EXPECT_LT(cg.clipped_count, m.cell_count());
}

TEST(FluidGeometry, OpenAreaIsAreaMinusCornerSectors) {
  // One face (0,0,0) (1,0,0) (0,1,0) with radius 0.2 at each corner: angles pi/2, pi/4, pi/4.
  TetMesh m;
  m.x = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.radius = {0.2, 0.2, 0.2, 0.0};
  m.particle = {0, 1, 2, 3};
  m.particle_vertices = 4;
  m.cells = {{0, 1, 2, 3}};
  m.neighbour = {{-1, -1, -1, -1}};
  build_faces(m, Container::box({0, 0, 0}, {1, 1, 1}));
  const FaceGeometry fg = face_geometry(m, 0.0);
  const int f = m.cell_face[0][3];  // opposite vertex 3: the z = 0 face
  EXPECT_NEAR(fg.area[f], 0.5, 1e-15);
  EXPECT_NEAR(fg.open_area[f], 0.5 - 0.5 * 0.04 * std::numbers::pi, 1e-14);
  EXPECT_EQ(m.faces[f].surface, Surface::Bottom);
}

TEST(FluidLocate, WalkAgreesWithBruteForce) {
  const TetMesh m = random_mesh(500, 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int start = 0, total_steps = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 x{u(rng), u(rng), 2 * u(rng)};
    const Location w = locate_walk(m, x, start);
    const Location b = locate_brute(m, x);
    ASSERT_TRUE(w.inside);
    ASSERT_TRUE(b.inside);
    if (w.cell != b.cell) {  // a point on a shared face: both must contain it
      const auto l = barycentric(m, w.cell, x);
      EXPECT_GE(*std::min_element(l.begin(), l.end()), -1e-12);
    }
    total_steps += w.steps;
    start = w.cell;
  }
  std::printf("walk from the previous point: %.1f cells per location on average\n", total_steps / 400.0);
}

TEST(FluidLocate, FineWalkedThroughManyCellsAlwaysFound) {
  const TetMesh m = random_mesh(500, 4);
  // A fine moving along a helix in small steps, each walk starting from its previous cell.
  int cell = -1, changes = 0, previous = -1;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k / 3000.0;
    const Vec3 x{0.5 + 0.4 * std::cos(12 * t), 0.5 + 0.4 * std::sin(12 * t), 0.02 + 1.96 * t};
    const Location w = locate_walk(m, x, cell);
    const Location b = locate_brute(m, x);
    ASSERT_TRUE(w.inside);
    const auto l = barycentric(m, w.cell, x);
    ASSERT_GE(*std::min_element(l.begin(), l.end()), -1e-12) << "step " << k;
    if (w.cell != b.cell) {
      const auto lb = barycentric(m, b.cell, x);
      EXPECT_GE(*std::min_element(lb.begin(), lb.end()), -1e-12);
    }
    cell = w.cell;
    changes += cell != previous;
    previous = cell;
  }
  EXPECT_GT(changes, 100);  // it really crossed many cells
}

namespace {
// The coarse mesh of the ch3 packing in its box.
TetMesh ch3_coarse_mesh(const fluid_test::SplitPacking& pk) {
  MeshInput in;
  in.centres = &pk.coarse_x;
  in.radii = &pk.coarse_r;
  in.container = pk.box;
  return triangulate(in);
}
}  // namespace

TEST(FluidLocate, FinesBookedByCentre) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  const TetMesh m = ch3_coarse_mesh(pk);
  std::vector<int> hint;
  const FinesBooking b = book_fines(m, pk.fine_x, pk.fine_r, hint);
  EXPECT_EQ(b.outside, 0);
  double booked = 0, total = 0;
  for (double v : b.volume) booked += v;
  for (double r : pk.fine_r) total += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(booked / total, 1.0, 1e-12);
  for (std::size_t i = 0; i < pk.fine_x.size(); i += 37) {
    const auto l = barycentric(m, hint[i], pk.fine_x[i]);
    EXPECT_GE(*std::min_element(l.begin(), l.end()), -1e-12);
  }
}

TEST(FluidLocate, FinesBookedByOverlapKeepTheirVolumeAndMoveItContinuously) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  const TetMesh m = ch3_coarse_mesh(pk);
  std::vector<int> hint;
  const FinesBooking all = book_fines(m, pk.fine_x, pk.fine_r, hint, FinesBookingRule::Overlap);
  double booked = 0, total = 0;
  for (double v : all.volume) booked += v;
  for (double r : pk.fine_r) total += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // All of it but the slivers of fines pressed into the box walls (their
  // contact overlaps lie outside the fluid): 6e-11 of the fines' volume.
  EXPECT_NEAR(booked / total, 1.0, 1e-9);
  EXPECT_LT(booked, total);
  // Against brute force: every cell's exact part (ball_in_tet) of every fine
  // whose sphere meets the cell's bounding box.
  std::vector<double> brute(m.cell_count(), 0.0);
  for (std::size_t i = 0; i < pk.fine_x.size(); ++i) {
    const Vec3& x = pk.fine_x[i];
    const double ri = pk.fine_r[i];
    std::vector<std::pair<int, double>> parts;
    for (int c = 0; c < m.cell_count(); ++c) {
      const auto& cv = m.cells[c];
      bool near = true;
      for (int d = 0; d < 3 && near; ++d) {
        double lo = 1e300, hi = -1e300;
        for (int k = 0; k < 4; ++k) {
          lo = std::min(lo, m.x[cv[k]][d]);
          hi = std::max(hi, m.x[cv[k]][d]);
        }
        near = x[d] + ri > lo && x[d] - ri < hi;
      }
      if (!near) continue;
      const double part = ball_in_tet(x, ri, m.x[cv[0]], m.x[cv[1]], m.x[cv[2]], m.x[cv[3]]).volume;
      if (part > 0) parts.emplace_back(c, part);
    }
    for (const auto& [c, part] : parts) brute[c] += part;
  }
  double worst = 0;
  for (int c = 0; c < m.cell_count(); ++c) worst = std::max(worst, std::abs(all.volume[c] - brute[c]));
  EXPECT_LT(worst / (4.0 / 3.0 * std::numbers::pi * std::pow(pk.fine_r[0], 3)), 1e-9)
      << "largest difference per cell, in fine volumes";
  // One fine carried through the box in steps of r / 20: by overlap no cell's
  // share changes by more than a few per cent of V_fine per step (exact
  // parts are continuous in the centre; a step of r / 20 moves at most
  // ~3/40 of the sphere across a plane); by centre every face crossing moves
  // the whole volume at once.
  const double r = pk.fine_r[0];
  const double vf = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const Vec3 a = pk.box.lo + (pk.box.hi - pk.box.lo) * 0.2, b = pk.box.lo + (pk.box.hi - pk.box.lo) * 0.8;
  const int steps = static_cast<int>(norm(b - a) / (r / 20));
  double jump[2] = {0, 0};
  int crossings = 0;
  for (int rule = 0; rule < 2; ++rule) {
    const FinesBookingRule br = rule == 0 ? FinesBookingRule::Centre : FinesBookingRule::Overlap;
    std::vector<int> h1;
    std::vector<double> last;
    int cell = -1;
    for (int k = 0; k <= steps; ++k) {
      const std::vector<Vec3> x{a + (b - a) * (static_cast<double>(k) / steps)};
      const FinesBooking fb = book_fines(m, x, {r}, h1, br);
      if (!last.empty()) {
        for (std::size_t c = 0; c < last.size(); ++c) jump[rule] = std::max(jump[rule], std::abs(fb.volume[c] - last[c]) / vf);
      }
      if (rule == 0 && cell >= 0 && h1[0] != cell) ++crossings;
      cell = h1[0];
      last = fb.volume;
    }
  }
  EXPECT_GT(crossings, 10);
  EXPECT_NEAR(jump[0], 1.0, 1e-12);
  EXPECT_LT(jump[1], 0.08) << "largest share moved in one step of r/20, by overlap";
}

// A rebuild that changes the topology books the fines twice: on the old
// cells at the current positions, then on the new mesh. Fines whose walk met
// only cells the new mesh keeps take their parts from the first booking
// (BookingReuse); the result must be the booking from scratch, to the bit.
TEST(FluidLocate, FinesCarriedFromKeptCellsAreBookedAsFromScratch) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  const TetMesh old_mesh = ch3_coarse_mesh(pk);
  // Every 10th coarse centre away from the walls (whose virtual vertices
  // stay) moves by half its radius: the cells around it flip, the rest of
  // the mesh is the same.
  fluid_test::SplitPacking moved = pk;
  for (std::size_t i = 0; i < moved.coarse_x.size(); i += 10) {
    const Vec3& x = moved.coarse_x[i];
    const double wall = std::min({x.x - pk.box.lo.x, pk.box.hi.x - x.x, x.y - pk.box.lo.y, pk.box.hi.y - x.y,
                                  x.z - pk.box.lo.z, pk.box.hi.z - x.z});
    if (wall > 3 * moved.coarse_r[i]) moved.coarse_x[i] += Vec3{0.3, -0.2, 0.4} * moved.coarse_r[i];
  }
  const TetMesh new_mesh = ch3_coarse_mesh(moved);
  const std::vector<int> kept = matching_cells(old_mesh, new_mesh);
  const long n_kept = std::count_if(kept.begin(), kept.end(), [](int c) { return c >= 0; });
  ASSERT_GT(n_kept, old_mesh.cell_count() / 2);
  ASSERT_LT(n_kept, old_mesh.cell_count());
  for (int c = 0; c < old_mesh.cell_count(); ++c)
    if (kept[c] >= 0) {
      ASSERT_EQ(old_mesh.cells[c], new_mesh.cells[kept[c]]);
      for (int v : old_mesh.cells[c]) ASSERT_TRUE(old_mesh.x[v] == new_mesh.x[v]);
    }
  std::vector<int> h_old, h_fresh, h_carried;
  const FinesBooking earlier = book_fines(old_mesh, pk.fine_x, pk.fine_r, h_old, FinesBookingRule::Overlap);
  const FinesBooking fresh = book_fines(new_mesh, pk.fine_x, pk.fine_r, h_fresh, FinesBookingRule::Overlap);
  const BookingReuse reuse{&earlier, &kept};
  const FinesBooking carried = book_fines(new_mesh, pk.fine_x, pk.fine_r, h_carried, FinesBookingRule::Overlap, &reuse);
  const int n = static_cast<int>(pk.fine_x.size());
  EXPECT_EQ(fresh.reused, 0);
  EXPECT_GT(carried.reused, n / 2);
  EXPECT_LT(carried.reused, n);
  EXPECT_EQ(carried.part_start, fresh.part_start);
  EXPECT_EQ(carried.part_cell, fresh.part_cell);
  EXPECT_EQ(carried.part_volume, fresh.part_volume);
  EXPECT_EQ(carried.part_surface, fresh.part_surface);
  EXPECT_EQ(carried.visit_start, fresh.visit_start);
  EXPECT_EQ(carried.visit_cell, fresh.visit_cell);
  EXPECT_EQ(carried.volume, fresh.volume);
  EXPECT_EQ(carried.surface, fresh.surface);
  EXPECT_EQ(h_carried, h_fresh);
  // A map that claims every cell was kept when the vertices moved would
  // carry stale parts: matching_cells refuses a cell with a moved vertex.
  for (int c = 0; c < old_mesh.cell_count(); ++c) {
    bool moved_vertex = false;
    for (int v : old_mesh.cells[c]) moved_vertex = moved_vertex || !(old_mesh.x[v] == new_mesh.x[v]);
    if (moved_vertex) {
      EXPECT_EQ(kept[c], -1) << "cell " << c;
    }
  }
}

TEST(FluidVelocity, UniformFluxGivesExactCellVelocity) {
  // Face fluxes of a uniform Darcy flux q: Q_f = q . n_f A_f; then every cell's
  // Darcy velocity is q and the interstitial one q / phi (divergence theorem).
  const TetMesh m = random_mesh(200, 9);
  const CellGeometry cg = cell_geometry(m, 0.0);
  const FaceGeometry fg = face_geometry(m, 0.0);
  const Vec3 q{1e-3, -2e-3, 5e-3};
  std::vector<double> qi(m.interior_faces), qb(m.face_count() - m.interior_faces);
  for (int f = 0; f < m.face_count(); ++f) {
    const double flux = dot(q, fg.normal[f]) * fg.area[f];  // out of cell[0]
    if (f < m.interior_faces) qi[f] = flux; else qb[f - m.interior_faces] = flux;
  }
  const std::vector<double> phi(m.cell_count(), 0.25);
  const CellVelocities v = velocities_from_fluxes(m, cg, fg, phi, qi, qb);
  double worst = 0;
  for (int c = 0; c < m.cell_count(); ++c) {
    worst = std::max(worst, norm(v.darcy[c] - q) / norm(q));
    worst = std::max(worst, norm(v.interstitial[c] - q / 0.25) / norm(q / 0.25));
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(FluidVelocity, UniformFluxExactInEveryCellOfTheSharedPackingIncludingSlivers) {
  // The ch3 coarse mesh has flat boundary cells (a corner sphere, its two
  // wall projections and the edge lattice point at the same height: volume
  // down to 6e-13 m^3, thickness/edge 0.005). Exact face fluxes of a uniform
  // Darcy flux (a linear pressure in a uniform medium) must give it back in
  // every cell, the flat ones included (their in-plane part comes from the
  // neighbours): relative error below 1e-9.
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  MeshInput in;
  in.centres = &pk.coarse_x;
  in.radii = &pk.coarse_r;
  in.container = pk.box;
  const TetMesh m = triangulate(in);
  const CellGeometry cg = cell_geometry(m, 0.0);
  const FaceGeometry fg = face_geometry(m, 0.0);
  const Vec3 q{0.3, -0.2, -1.0};
  std::vector<double> qi(m.interior_faces), qb(m.face_count() - m.interior_faces);
  for (int f = 0; f < m.face_count(); ++f) {
    const double flux = dot(q, fg.normal[f]) * fg.area[f];
    if (f < m.interior_faces) qi[f] = flux; else qb[f - m.interior_faces] = flux;
  }
  const std::vector<double> phi(m.cell_count(), 0.4);
  const CellVelocities v = velocities_from_fluxes(m, cg, fg, phi, qi, qb);
  EXPECT_GT(v.degenerate, 0);
  double worst = 0, smallest = 1;
  for (int c = 0; c < m.cell_count(); ++c) {
    worst = std::max(worst, norm(v.interstitial[c] - q / 0.4) / norm(q / 0.4));
    smallest = std::min(smallest, cg.volume[c] / pk.box.volume() * m.cell_count());
  }
  std::printf("ch3 coarse mesh: %d cells, %d with a direction from the neighbours, smallest V / mean V %.2g, "
              "worst relative error %.2g\n", m.cell_count(), v.degenerate, smallest, worst);
  EXPECT_LT(smallest, 1e-2);  // the slivers are there
  EXPECT_LT(worst, 1e-9);
}

TEST(FluidVelocity, SteadyFlowOnSharedPackingHasNoSliverOutliers) {
  // ch3, steady 10 kPa: the cell speeds stay within the range the face fluxes
  // themselves span. Measured: median 1.54 m/s, max 10.6 m/s, face speeds up
  // to 8.9 m/s (with sector volumes and no wall surface: median 2.48 m/s, max
  // 53.4 m/s in a phi = 1 cell of the corner channel); the plain divergence
  // formula gave 2.6e3 m/s in a flat corner cell.
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  DfmSetup setup;
  setup.container = pk.box;
  setup.options.scheme = Scheme::Steady;
  setup.options.flow_law = FlowLaw::Darcy;  // the Darcy estimate below
  DfmFluid fluid(setup);
  fluid.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  const BoundaryPressure bc = BoundaryPressure::top_bottom(1e4, 0.0);
  const StepResult r = fluid.solve(bc, 0.0);
  EXPECT_LT(r.balance_error, 1e-10);
  const CellVelocities v = fluid.velocities(bc);
  const TetMesh& m = fluid.mesh();
  const std::vector<double>& phi = fluid.medium().porosity;
  std::vector<double> speed;
  for (const Vec3& u : v.interstitial) speed.push_back(norm(u));
  std::sort(speed.begin(), speed.end());
  const double median = speed[speed.size() / 2], max = speed.back();
  const std::vector<double> q = face_fluxes(fluid.network(), fluid.pressure());
  double face_max = 0;
  for (int f = 0; f < m.interior_faces; ++f) {
    const double phi_f = 0.5 * (phi[m.faces[f].cell[0]] + phi[m.faces[f].cell[1]]);
    face_max = std::max(face_max, std::abs(q[f]) / (fluid.faces().area[f] * phi_f));
  }
  std::printf("ch3 steady: interstitial speed median %.3g m/s, max %.3g m/s (%.1f x), largest face speed %.3g m/s; "
              "%d cells with a direction from the neighbours\n", median, max, max / median, face_max, v.degenerate);
  EXPECT_GT(median, 1.0);  // Darcy estimate K / mu dp / L / phi ~ 2 m/s
  EXPECT_LT(median, 5.0);
  EXPECT_LT(max, 2.0 * face_max);
  EXPECT_LT(max, 30.0 * median);
}
