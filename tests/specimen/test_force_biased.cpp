// Force-biased packing: the result is checked by brute force (no overlap and
// no wall crossing at the inner scale it reports), reaches densities that no
// random sequential addition reaches, stays below random close packing, and
// is deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "specimen/force_biased.hpp"
#include "specimen/placement.hpp"

namespace dfmdem {
namespace {

// n equal spheres of radius r in a cube sized for a nominal solid fraction,
// placed at random at half size.
std::vector<PackingRecord> cube_spheres(std::size_t n, double r, double phi_nominal, ContainerGeometry& box) {
  const double vs = static_cast<double>(n) * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double L = std::cbrt(vs / phi_nominal);
  box.shape = ContainerGeometry::Shape::Box;
  box.size = {L, L, L};
  std::vector<PackingRecord> s(n);
  for (auto& q : s) q.r = r;
  PlacementOptions po;
  po.radius_scale = 0.5;
  return place_spheres(box, s, 11, po);
}

double solid_fraction(const ContainerGeometry& box, const std::vector<PackingRecord>& s, double scale) {
  double v = 0;
  for (const auto& q : s) v += 4.0 / 3.0 * std::numbers::pi * std::pow(scale * q.r, 3);
  return v / box.volume();
}

ForceBiasedOptions fast_options() {
  ForceBiasedOptions o;
  o.shrink_step = 5e-6;  // 10x the default: a looser jam, a faster test
  return o;
}

TEST(ForceBiased, ReachableTargetFitsAtFullSize) {
  ContainerGeometry box;
  auto s = cube_spheres(400, 1e-3, 0.52, box);
  const auto res = pack_force_biased(box, s, fast_options());
  EXPECT_TRUE(res.reached);
  EXPECT_GE(res.inner_scale, 1.0);
  // Brute force over all pairs and walls agrees with the reported scale.
  EXPECT_NEAR(inner_scale_brute_force(box, s), res.inner_scale, 1e-12);
  EXPECT_GE(inner_scale_brute_force(box, s), 1.0);
}

TEST(ForceBiased, JamsBetweenSequentialAdditionAndRandomClosePacking) {
  ContainerGeometry box;
  auto s = cube_spheres(500, 1e-3, 0.70, box);  // beyond any random packing: it must jam
  const auto res = pack_force_biased(box, s, fast_options());
  EXPECT_FALSE(res.reached);
  EXPECT_NEAR(inner_scale_brute_force(box, s), res.inner_scale, 1e-12);
  const double phi = solid_fraction(box, s, res.inner_scale);
  // Random sequential addition of equal spheres jams at 0.38 (bulk); random
  // close packing is 0.64 (bulk); walls 7 diameters apart lower both.
  RecordProperty("jam_solid_fraction", std::to_string(phi));
  EXPECT_GT(phi, 0.55);
  EXPECT_LT(phi, 0.64);
}

TEST(ForceBiased, SameInputSamePacking) {
  ContainerGeometry box;
  box.shape = ContainerGeometry::Shape::Cylinder;
  box.diameter = 0.02;
  box.height = 0.03;
  std::vector<PackingRecord> s(550);  // solid fraction 0.47 at full size
  for (std::size_t i = 0; i < s.size(); ++i) s[i].r = 1e-3 * (1.0 + 0.5 * static_cast<double>(i % 7) / 6.0);
  PlacementOptions po;
  po.radius_scale = 0.5;
  s = place_spheres(box, s, 5, po);
  auto a = s, b = s;
  const auto ra = pack_force_biased(box, a, fast_options());
  const auto rb = pack_force_biased(box, b, fast_options());
  EXPECT_TRUE(ra.reached);
  EXPECT_GT(ra.iterations, 100u);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.inner_scale, rb.inner_scale);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x.x, b[i].x.x);
    EXPECT_EQ(a[i].x.y, b[i].x.y);
    EXPECT_EQ(a[i].x.z, b[i].x.z);
  }
  EXPECT_NEAR(inner_scale_brute_force(box, a), ra.inner_scale, 1e-12);
}

}  // namespace
// Coincident centres (e.g. two spheres clamped into one corner) are pushed
// apart along a fixed direction instead of staying stuck: eight spheres at
// one point of a roomy box fit at full size.
TEST(ForceBiased, CoincidentCentresSeparate) {
  ContainerGeometry box;
  box.shape = ContainerGeometry::Shape::Box;
  box.size = {0.01, 0.01, 0.01};
  std::vector<PackingRecord> s(8);
  for (auto& q : s) {
    q.r = 0.001;
    q.x = {0.005, 0.005, 0.005};
  }
  const ForceBiasedResult r = pack_force_biased(box, s, fast_options());
  EXPECT_TRUE(r.reached);
  EXPECT_GE(inner_scale_brute_force(box, s), 1.0);
  EXPECT_LT(r.iterations, 100000u);
}

}  // namespace dfmdem
