#pragma once
// Force-biased packing (after Mościński, Bargieł, Rycerz & Jacobs 1989 and
// Bezrukov, Bargieł & Stoyan 2002): a geometric collective rearrangement, no
// dynamics. Every sphere has its true radius r and an "outer" radius s_out r
// that starts above the true one. Each iteration pushes apart the pairs that
// overlap at the outer radii (each pair sheds a share of its overlap, the
// smaller sphere moving more), puts the spheres back inside the container at
// the outer radius, and shrinks s_out by a fixed small step. The "inner"
// scale s_in, the largest radius scale at which no pair overlaps and no sphere
// crosses a wall, rises towards s_out; the packing is done when s_in reaches
// the target (the true radii fit) or jammed when s_in meets the shrinking
// s_out below it. Slow shrinking gives random packings near random close
// packing (0.64 for equal spheres in a periodic box), at a cost that does not
// depend on stiffness or time steps, which makes it a fast builder of coarse
// skeletons. Knows nothing of the DEM engine.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/container.hpp"
#include "core/packing.hpp"

namespace dfmdem {

struct ForceBiasedOptions {
  double start_scale = 1.03;      // outer radius scale at the start [-]
  double shrink_step = 5e-7;      // decrease of the outer scale per iteration [-]
  double relaxation = 0.5;        // share of each pair's outer overlap removed per iteration [-]
  double target_scale = 1.0;      // done as soon as the inner scale reaches this [-]
  std::uint64_t max_iterations = 20'000'000;
  std::uint64_t progress_every = 0;  // call `progress` every this many iterations (0: never)
};

struct ForceBiasedResult {
  double inner_scale = 0;  // largest radius scale without overlaps or wall crossings [-]
  double outer_scale = 0;  // outer scale at the end [-]
  std::uint64_t iterations = 0;
  bool reached = false;    // inner_scale >= target_scale: the spheres fit at target_scale x r
};

// Rearranges `spheres` (positions in, positions out; radii, kinds and
// materials untouched) inside the container. The starting positions must lie
// inside it (e.g. from place_spheres at a reduced radius). Deterministic.
// On return the positions are those at which inner_scale was measured.
ForceBiasedResult pack_force_biased(const ContainerGeometry& box, std::vector<PackingRecord>& spheres,
                                    const ForceBiasedOptions& opt = {},
                                    const std::function<void(const ForceBiasedResult&)>& progress = {});

// Largest radius scale at which the spheres neither overlap nor cross the
// container's walls, by brute force over all pairs (O(N^2): for checks).
double inner_scale_brute_force(const ContainerGeometry& box, const std::vector<PackingRecord>& spheres);

}  // namespace dfmdem
