#pragma once
// Fluid forces on a fine (SPEC §6, errata 1-4 of §14 applied): Di Felice drag
// with the DallaValle drag coefficient, and buoyancy. Pure functions.
#include "dem/vec3.hpp"

namespace dfmdem {

enum class DragModel {
  DiFelice,  // Re = rho_f d phi |w| / mu, F = 0.5 C_d rho_f (pi d^2/4) phi^2 |w| w phi^(-chi)
  Thesis,    // the thesis' variant: Re = rho_f d |w| / mu, no phi^2 factor
};

struct FluidProperties {
  double density = 999.75;    // rho_f [kg/m^3] (water at 20 C, SPEC §5.4)
  double viscosity = 1.0e-3;  // mu_f [Pa s]
};

struct DragResult {
  Vec3 force;        // on the particle [N]
  double reynolds;   // particle Reynolds number as the model defines it [-]
};

// Drag on a sphere of diameter d [m] in a cell of porosity phi (0 < phi <= 1)
// for the relative velocity w = u_fluid - v_particle [m/s]. C_d |w| is
// evaluated as (0.63 sqrt|w| + 4.8 sqrt(mu / (rho_f d phi)))^2, so Re -> 0 is
// exact (the Stokes-like limit F = 9.05 mu d phi^(1-chi) w for Di Felice) and
// nothing divides by zero.
DragResult drag_force(DragModel model, const FluidProperties& f, double d, double phi, const Vec3& w);

// Buoyancy -rho_f V g [N] of a volume V [m^3] under gravity g [m/s^2].
inline Vec3 buoyancy(double rho_f, double volume, const Vec3& g) { return (-rho_f * volume) * g; }

}  // namespace dfmdem
