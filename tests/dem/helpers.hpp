#pragma once
// Small builders shared by the DEM tests.
#include <random>
#include <stdexcept>

#include "dem/engine.hpp"

namespace dfmdem::test {

inline Material material(double kn, double kt, double mu, double e = 1.0, double rho = 2650) {
  Material m;
  m.kn = kn;
  m.kt = kt;
  m.friction = mu;
  m.restitution = e;
  m.density = rho;
  return m;
}

// n spheres with radii uniform in [rmin, rmax] at random non-overlapping
// positions in [lo, hi], clear of every sphere already in e (rejection
// sampling; throws if it cannot place them).
inline void random_spheres(DemEngine& e, std::size_t n, double rmin, double rmax, const Vec3& lo,
                           const Vec3& hi, unsigned seed, Kind kind = Kind::Coarse,
                           std::uint16_t mat = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::size_t placed = 0, tries = 0;
  while (placed < n) {
    if (++tries > 2000 * n) throw std::runtime_error("random_spheres: box too small");
    const double r = rmin + (rmax - rmin) * U(rng);
    const Vec3 x{lo.x + r + (hi.x - lo.x - 2 * r) * U(rng), lo.y + r + (hi.y - lo.y - 2 * r) * U(rng),
                 lo.z + r + (hi.z - lo.z - 2 * r) * U(rng)};
    bool ok = true;
    for (std::size_t k = 0; k < e.particles.size() && ok; ++k)
      ok = norm2(e.particles.x[k] - x) >= (r + e.particles.r[k]) * (r + e.particles.r[k]);
    if (!ok) continue;
    e.particles.add(x, r, e.materials.at(mat).density, mat, kind);
    ++placed;
  }
}

}  // namespace dfmdem::test
