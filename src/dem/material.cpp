#include "dem/material.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dfmdem {

Stiffness stiffness_from_modulus(double E, double nu, double d) {
  if (!(E > 0.0))
    throw std::invalid_argument(fmt::format("Young's modulus E = {} Pa: must be > 0", E));
  if (!(nu >= 0.0 && nu < 0.2))
    throw std::invalid_argument(
        fmt::format("Poisson's ratio nu = {}: stiffness from modulus (Liu, Pollard & Shi 2013) "
                    "needs 0 <= nu < 0.2",
                    nu));
  if (!(d > 0.0)) throw std::invalid_argument("particle diameter must be > 0");
  const double s2 = std::numbers::sqrt2;
  return {s2 * E * d / (4.0 * (1.0 - 2.0 * nu)),
          s2 * (1.0 - 5.0 * nu) * E * d / (4.0 * (1.0 + nu) * (1.0 - 2.0 * nu))};
}

double dashpot_ratio(double e) {
  if (!(e > 0.0 && e <= 1.0))
    throw std::invalid_argument(fmt::format("restitution e = {}: must be in (0, 1]", e));
  if (e == 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double restitution_of_ratio(double zeta) {
  if (!(zeta >= 0.0 && zeta < 1.0))
    throw std::invalid_argument(fmt::format("dashpot damping ratio {}: must be in [0, 1)", zeta));
  return std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
}

static double series(double a, double b) {
  return (a > 0 && b > 0) ? a * b / (a + b) : 0.0;
}

ContactTable::ContactTable(const std::vector<Material>& mats) : n_(mats.size()), p_(n_ * n_) {
  for (std::size_t a = 0; a < n_; ++a)
    for (std::size_t b = 0; b < n_; ++b) {
      const Material& A = mats[a];
      const Material& B = mats[b];
      ContactParams& c = p_[a * n_ + b];
      c.kn = series(A.kn, B.kn);
      c.kt = series(A.kt, B.kt);
      c.mu = std::min(A.friction, B.friction);
      c.fs0 = std::min(A.cohesion_fs0, B.cohesion_fs0);
      c.xb = std::min(A.bond_break_xb, B.bond_break_xb);
      c.zeta = dashpot_ratio(std::min(A.restitution, B.restitution));
    }
}

void ContactTable::set(std::uint16_t a, std::uint16_t b, const ContactParams& p) {
  p_[a * n_ + b] = p;
  p_[b * n_ + a] = p;
}

bool ContactTable::any_dashpot() const {
  return std::any_of(p_.begin(), p_.end(), [](const ContactParams& c) { return c.zeta > 0; });
}
bool ContactTable::any_cohesion() const {
  return std::any_of(p_.begin(), p_.end(),
                     [](const ContactParams& c) { return c.fs0 > 0 || c.xb > 0; });
}
double ContactTable::max_bond_range() const {
  double m = 0;
  for (const auto& c : p_) m = std::max(m, c.xb);
  return m;
}

}  // namespace dfmdem
