#include "coupling/drag.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dfmdem {

DragResult drag_force(DragModel model, const FluidProperties& f, double d, double phi,
                      const Vec3& w) {
  if (!(d > 0) || !(phi > 0 && phi <= 1))
    throw std::invalid_argument("drag_force: need d > 0 and 0 < phi <= 1");
  const double speed = norm(w);
  // Re = k |w|: Di Felice counts the porosity in the Reynolds number, the thesis does not.
  const double phi_re = model == DragModel::DiFelice ? phi : 1.0;
  const double k = f.density * d * phi_re / f.viscosity;
  const double re = k * speed;
  // C_d |w| with C_d = (0.63 + 4.8 / sqrt(Re))^2 (DallaValle; erratum 3: the square).
  const double root = 0.63 * std::sqrt(speed) + 4.8 / std::sqrt(k);
  const double cd_w = root * root;
  // chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2) (erratum 4: log10); chi -> 3.7 as Re -> 0.
  const double lg = re > 0 ? 1.5 - std::log10(re) : 0.0;
  const double chi = re > 0 ? 3.7 - 0.65 * std::exp(-0.5 * lg * lg) : 3.7;
  const double area = 0.25 * std::numbers::pi * d * d;
  const double phi_factor =
      (model == DragModel::DiFelice ? phi * phi : 1.0) * (phi < 1.0 ? std::exp(-chi * std::log(phi)) : 1.0);
  // Erratum 2: along the fluid velocity relative to the particle.
  return {(0.5 * cd_w * f.density * area * phi_factor) * w, re};
}

DragCoefficients drag_coefficients(DragModel model, const FluidProperties& f, double d, double phi) {
  if (!(d > 0) || !(phi > 0 && phi <= 1))
    throw std::invalid_argument("drag_coefficients: need d > 0 and 0 < phi <= 1");
  DragCoefficients c;
  const bool di_felice = model == DragModel::DiFelice;
  c.k = f.density * d * (di_felice ? phi : 1.0) / f.viscosity;
  c.c0 = 4.8 / std::sqrt(c.k);
  c.coef = 0.5 * f.density * 0.25 * std::numbers::pi * d * d * (di_felice ? phi * phi : 1.0);
  c.ln_phi = phi < 1.0 ? std::log(phi) : 0.0;
  c.phi_37 = phi < 1.0 ? std::exp(-3.7 * c.ln_phi) : 1.0;
  return c;
}

}  // namespace dfmdem
