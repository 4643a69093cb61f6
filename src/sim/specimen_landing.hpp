#pragma once
// Geometric landing of loose grains (issue 13, rest stage): each grain moves
// straight down and, where it meets a sphere or a wall, slides along it
// (a projected descent: a step down, then the overlaps pushed out along the
// contact normals), until it stops in a pocket where its weight is carried
// by its contacts (the frictionless stability condition: no descent left
// that keeps every gap open), or reaches the base. Grains are landed one at
// a time, lowest first, so that they can land on each other. This replaces
// the dynamics of a free fall across a pore and the rolling off single
// contacts (tens of milliseconds of simulated time in S3 and S4) by a few
// hundred cheap geometric iterations per grain; the later dynamic settling
// then only closes gaps of ~1e-6 radius.
//
// The classic reference is sequential deposition (Visscher & Bolsterli,
// Nature 239, 1972; Jodrey & Tory, Simulation 32, 1979), where each sphere
// rolls down to its first stable three-contact pocket.
#include <cstddef>
#include <vector>

#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dfmdem {

struct LandingOptions {
  // Clearance left to each partner, share of the grain radius: twice the
  // last projection tolerance (1e-9 r), so that no overlap is left (with
  // stiff springs, kn = 4.5e8 N/m in S2, an overlap of 1e-9 r already
  // pushes with several grain weights).
  double gap = 2e-9;
  double first_step = 0.25;      // first descent step, share of the grain radius [-]
  std::size_t max_iterations = 20000;  // per grain
  // Leave a grain where it is when another rests on it (within 1e-3 of its
  // radius, from above): for landing again grains the dynamics shook loose.
  bool keep_loaded = false;
  // Lowest centre height by particle id (empty: no limit): a grain that
  // would descend below it stops at its last position above it (counted in
  // `held`). The rest stage holds the fines within their pore.
  const std::vector<double>* z_lowest_by_id = nullptr;
};

struct LandingResult {
  std::size_t moved = 0;        // grains landed (moved down)
  std::size_t fell_through = 0; // grains that left below z_floor (their indices in `fell`)
  std::vector<std::size_t> fell;  // particle indices, ascending
  double drop_mean = 0;         // mean descent of the landed grains [m]
  double drop_max = 0;          // largest descent [m]
  std::size_t not_converged = 0;  // grains that used max_iterations
  std::size_t kept = 0;           // keep_loaded: grains left where they were
  std::size_t held = 0;           // grains stopped at their lowest height, unsupported
};

// Lands the particles listed in `which` (indices into P) among all others
// of P (fixed obstacles while one grain moves) and the walls. A grain whose
// top falls below z_floor fell through the base (a perforated plate's hole)
// and is reported, not moved back. P's positions of the landed grains change;
// nothing else does.
LandingResult land_grains(ParticleStore& P, const std::vector<Wall>& walls, const std::vector<std::size_t>& which,
                          double z_floor, const LandingOptions& opt = {});

}  // namespace dfmdem
