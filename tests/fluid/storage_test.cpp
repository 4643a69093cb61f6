// Storage on rebuilds (issue 12): compaction since the last solve feeds
// dV_p/dt whether the mesh was moved or rebuilt. A uniform 0.1 % squeeze of
// the ch3 packing (positions scaled about the box centre, the box walls
// impermeable, no inflow) raises the pore pressure by the same amount on a
// moved and on a rebuilt mesh, within 5 %; and the closed system's mass
// balance says by how much: beta sum V_p dp = -dV_p.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fixtures.hpp"
#include "fluid/dfm.hpp"

using namespace dfmdem;
using namespace dfmdem::fluid;

namespace {

struct Squeeze {
  double dp_mean = 0;  // pore-volume weighted mean pressure rise [Pa]
  double dv = 0;       // pore volume change of the cells that report it [m^3]
  double beta_vp = 0;  // beta sum V_p [m^3/Pa]
};

Squeeze squeeze(bool rebuild, double strain) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  DfmSetup setup;
  setup.container = pk.box;
  DfmFluid fluid(setup);
  fluid.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  const BoundaryPressure closed;  // every surface impermeable
  const double dt = 1e-5;
  fluid.solve(closed, dt);  // at rest: p = 0
  const Vec3 c = (pk.box.lo + pk.box.hi) * 0.5;
  const double s = std::cbrt(1.0 - strain);  // volume of the particle cloud x (1 - strain)
  std::vector<Vec3> cx = pk.coarse_x, fx = pk.fine_x;
  for (auto& x : cx) x = c + (x - c) * s;
  for (auto& x : fx) x = c + (x - c) * s;
  double vp0 = 0;
  for (double v : fluid.medium().pore_volume) vp0 += v;
  if (rebuild)
    fluid.rebuild(cx, pk.coarse_r, fx, pk.fine_r);
  else
    fluid.move(cx, fx, pk.fine_r);
  fluid.solve(closed, dt);
  Squeeze out;
  double w = 0, vp1 = 0;
  const auto& vp = fluid.medium().pore_volume;
  for (std::size_t i = 0; i < vp.size(); ++i) {
    out.dp_mean += vp[i] * fluid.pressure()[i];
    w += vp[i];
    vp1 += vp[i];
  }
  out.dp_mean /= w;
  out.dv = vp1 - vp0;
  out.beta_vp = setup.options.compressibility * w;
  return out;
}

}  // namespace

TEST(FluidStorage, SqueezeRaisesThePressureAlikeOnMovedAndRebuiltMeshes) {
  const Squeeze moved = squeeze(false, 1e-3), rebuilt = squeeze(true, 1e-3);
  std::printf(
      "0.1 %% squeeze of ch3 (closed box): mean pressure rise %.4e Pa (moved), %.4e Pa (rebuilt), "
      "ratio %.4f; -dV_p / (beta V_p) = %.4e Pa\n",
      moved.dp_mean, rebuilt.dp_mean, rebuilt.dp_mean / moved.dp_mean, -moved.dv / moved.beta_vp);
  EXPECT_GT(moved.dp_mean, 0.0);
  EXPECT_NEAR(rebuilt.dp_mean / moved.dp_mean, 1.0, 0.05);
  // The moved mesh's closed balance: beta V_p dp = -dV_p (storage only).
  EXPECT_NEAR(moved.dp_mean, -moved.dv / moved.beta_vp, 0.02 * std::abs(moved.dp_mean));
}

// A rebuild that keeps the topology re-places the virtual vertices that
// project coarse centres on the walls, and with them the boundary cells'
// volumes; no grain caused that change, so it must not feed dV_p/dt. With
// every grain jittered by 1e-10 m (a specimen at rest), the pressures after
// a kept rebuild equal those after a move of the same grains within 1e-4 of
// their largest (measured 5e-6: the re-placed wall vertices change the
// boundary conductances a little; without the correction 0.62 here, and
// 2.0e3 Pa against 12.6 Pa on the rested S4 cylinder, whose wall cells
// drain poorly).
TEST(FluidStorage, KeptRebuildBooksOnlyTheGrainsMotion) {
  // Both bookings of the fines. By centre a fine may jump cells as the
  // virtual vertices move: they are booked on both meshes. By overlap only
  // the coarse pores' shift is taken: the fines' parts move with the cells
  // by a share of the re-placement (measured here: 4.7 % of the largest
  // pressure, against 62 % without any baseline shift).
  for (const FinesBookingRule rule : {FinesBookingRule::Overlap, FinesBookingRule::Centre}) {
    SCOPED_TRACE(rule == FinesBookingRule::Overlap ? "fines by overlap" : "fines by centre");
    const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
    DfmSetup setup;
    setup.container = pk.box;
    setup.options.fines_booking = rule;
    const BoundaryPressure open = BoundaryPressure::top_bottom(0.0, 0.0);
    std::vector<Vec3> cx = pk.coarse_x;
    unsigned state = 12345;
    const auto jitter = [&]() {  // deterministic, in (-1, 1)
      state = state * 1664525u + 1013904223u;
      return (static_cast<double>(state) / 4294967296.0) * 2.0 - 1.0;
    };
    for (auto& x : cx) x += Vec3{jitter(), jitter(), jitter()} * 1e-10;
    std::vector<double> p_move, p_kept;
    for (int path = 0; path < 2; ++path) {
      DfmFluid fluid(setup);
      fluid.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
      fluid.solve(open, 2e-5);
      const std::vector<Vec3> virtual_before(
          fluid.mesh().x.begin() + fluid.mesh().particle_vertices, fluid.mesh().x.end());
      if (path == 0) {
        fluid.move(cx, pk.fine_x, pk.fine_r);
      } else {
        fluid.rebuild(cx, pk.coarse_r, pk.fine_x, pk.fine_r);
        ASSERT_EQ(fluid.rebuilds_kept(), 1) << "the jitter must keep the topology";
        double moved = 0;
        for (std::size_t v = 0; v < virtual_before.size(); ++v)
          moved = std::max(
              moved, norm(fluid.mesh().x[fluid.mesh().particle_vertices + v] - virtual_before[v]));
        EXPECT_GT(moved, 0.0) << "no virtual vertex moved: the test would not test anything";
        std::printf("virtual vertices moved by up to %.3e m\n", moved);
      }
      fluid.solve(open, 2e-5);
      (path == 0 ? p_move : p_kept) = fluid.pressure();
    }
    ASSERT_EQ(p_move.size(), p_kept.size());
    double p_max = 0, diff = 0;
    for (std::size_t i = 0; i < p_move.size(); ++i) {
      p_max = std::max(p_max, std::abs(p_move[i]));
      diff = std::max(diff, std::abs(p_kept[i] - p_move[i]));
    }
    std::printf(
        "jitter 1e-10 m: largest pressure %.4e Pa after a move, largest difference after a kept "
        "rebuild %.3e Pa\n",
        p_max, diff);
    EXPECT_GT(p_max, 0.0);
    EXPECT_LT(diff, (rule == FinesBookingRule::Centre ? 1e-4 : 0.1) * p_max);
  }
}
