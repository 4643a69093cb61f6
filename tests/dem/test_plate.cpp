// Perforated outlet plate (SPEC §3.7): spheres touch the solid part only.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

namespace dfmdem {
namespace {

// Drops one sphere of radius r from (x, y, 3 mm) onto a plate at z = 0 with
// 1 mm holes at a 2 mm pitch (hole centred on the origin); returns the final z.
double drop(double x, double y, double r) {
  DemEngine e;
  e.materials = {test::material(1e5, 5e4, 0.5, 0.2)};  // the dashpot settles the bounces
  e.walls = {make_plate_z("plate", 0.0, 0.0, 0.0, 1e-3, 2e-3, 0)};
  e.particles.add({x, y, 3e-3}, r, 2650, 0);
  e.settings.dt = 0;
  e.prepare();
  const double t_end = 0.15;
  while (e.time() < t_end && e.particles.x[0].z > -5e-3) e.step();
  return e.particles.x[0].z;
}

TEST(Plate, FineOverAHoleFallsThrough) { EXPECT_LT(drop(0.0, 0.0, 0.3e-3), -1e-3); }

TEST(Plate, FineNearTheHoleEdgeStillPassesIfItFits) {
  // 0.15 mm from the hole centre, 0.3 mm radius: 0.05 mm clearance to the edge.
  EXPECT_LT(drop(0.15e-3, 0.0, 0.3e-3), -1e-3);
}

TEST(Plate, FineOnTheSolidPartRestsOnIt) {
  const double r = 0.3e-3;
  const double z = drop(1e-3, 1e-3, r);  // midway between four holes
  EXPECT_NEAR(z, r, 0.02 * r);
}

TEST(Plate, CoarseOverAHoleRestsOnItsEdges) {
  const double r = 1e-3, half_hole = 0.5e-3;
  // Touching the four edge midpoints: centre at sqrt(r^2 - (a/2)^2) above the plate.
  const double expected = std::sqrt(r * r - half_hole * half_hole);
  EXPECT_NEAR(drop(0.0, 0.0, r), expected, 0.01 * r);
}

TEST(Plate, ClosestPointGeometry) {
  const Wall w = make_plate_z("p", 0.0, 0.0, 0.0, 1e-3, 2e-3, 0);
  // Over the solid part: straight down.
  WallPoint p = wall_closest(w, {1e-3, 1e-3, 0.4e-3});
  EXPECT_NEAR(p.dist, 0.4e-3, 1e-15);
  EXPECT_NEAR(p.n.z, -1.0, 1e-15);
  // Over a hole, off-centre in x: the nearest edge is x = +0.5 mm.
  p = wall_closest(w, {0.3e-3, 0.1e-3, 0.2e-3});
  EXPECT_NEAR(p.dist, std::hypot(0.2e-3, 0.2e-3), 1e-15);
  EXPECT_NEAR(p.n.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(p.n.z, -std::sqrt(0.5), 1e-12);
  // Below the plate it works the same way from the other side.
  p = wall_closest(w, {1e-3, 1e-3, -0.4e-3});
  EXPECT_NEAR(p.n.z, 1.0, 1e-15);
  // Periodic lattice: the hole centred at (2 mm, -4 mm).
  p = wall_closest(w, {2e-3 + 0.3e-3, -4e-3 + 0.1e-3, 0.2e-3});
  EXPECT_NEAR(p.dist, std::hypot(0.2e-3, 0.2e-3), 1e-15);
}

}  // namespace
}  // namespace dfmdem
