// Geometric landing of the rest stage (sim/specimen_landing.hpp),
// against positions computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/specimen_landing.hpp"

namespace dfmdem {
namespace {

Wall base_at_zero() { return make_plane("zmin", {0, 0, 0}, {0, 0, 1}, 0); }

// Three touching spheres R on the base, centres on an equilateral triangle
// of side 2R; a sphere r dropped above the centroid rests on all three at
// the height where its distance to each centre is R + r.
TEST(Landing, SphereDroppedOnThreeLandsInTheirPocket) {
  const double R = 1e-3, r = 0.4e-3, c = 2 * R / std::sqrt(3.0);
  ParticleStore P;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3;
    P.add({c * std::cos(a), c * std::sin(a), R}, R, 2600, 0);
  }
  const std::size_t f = P.add({1e-5, -2e-5, 5e-3}, r, 2600, 0, Kind::Fine);  // slightly off-centre
  const LandingResult res = land_grains(P, {base_at_zero()}, {f}, 0.0);
  const double z_pocket = R + std::sqrt((R + r) * (R + r) - c * c);
  EXPECT_EQ(res.moved, 1u);
  EXPECT_EQ(res.fell_through, 0u);
  EXPECT_NEAR(P.x[f].z, z_pocket, 1e-6 * r);
  EXPECT_NEAR(std::hypot(P.x[f].x, P.x[f].y), 0.0, 1e-5 * r);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(norm(P.x[f] - P.x[k]), R + r, 1e-6 * r);
}

// A sphere that meets a single sphere off its axis slides down it to its
// equator, falls straight down from there and lands on the base (z = r); one dropped through a gap
// wider than itself falls below the floor and is reported.
TEST(Landing, SlidesOffASingleSphereOntoTheBaseOrFallsThrough) {
  const double R = 1e-3, r = 0.3e-3;
  ParticleStore P;
  P.add({0, 0, R}, R, 2600, 0);
  const std::size_t f = P.add({0.5 * R, 0, 4 * R}, r, 2600, 0, Kind::Fine);
  land_grains(P, {base_at_zero()}, {f}, 0.0);
  EXPECT_NEAR(P.x[f].z, r, 1e-7 * r);
  // It leaves the sphere at its equator and falls straight down from there.
  // (within the descent step's discretisation: steps of r/4 leave ~1e-3 r short of the equator)
  EXPECT_NEAR(std::hypot(P.x[f].x, P.x[f].y), R + r, 5e-3 * r);
  EXPECT_NEAR(P.x[f].y, 0.0, 1e-9) << "in the vertical plane it started in";

  ParticleStore Q;
  Q.add({0, 0, R}, R, 2600, 0);
  const std::size_t g = Q.add({3 * R, 0, 4 * R}, r, 2600, 0, Kind::Fine);
  const LandingResult res = land_grains(Q, {}, {g}, 0.0);  // no base: a hole under it
  EXPECT_EQ(res.fell_through, 1u);
  ASSERT_EQ(res.fell.size(), 1u);
  EXPECT_EQ(res.fell[0], g);
}

}  // namespace
}  // namespace dfmdem
