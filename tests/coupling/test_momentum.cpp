// One momentum balance (issue 12): in steady flow through a fixed bed the
// fluid force on all grains (coarse pressure forces + drag, fines' drag +
// pressure-gradient force; buoyancy excluded) equals the force the water
// loses between inlet and outlet, dp A, with the dfmdem model's resistance
// drag; the thesis' one-way Di Felice coupling does not (reported).
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "momentum_fixture.hpp"

namespace dfmdem {
namespace {

struct Case {
  const char* packing;
  Vec3 box;
};

class MomentumBalance : public ::testing::TestWithParam<Case> {};

TEST_P(MomentumBalance, FluidForceOnAFixedBedEqualsTheSeepageForce) {
  const Case c = GetParam();
  for (double i : {1.0, 50.0}) {  // Darcy-like and inertial regimes
    const Balance r = fixed_bed(c.packing, c.box, DragModel::Resistance, true, i);
    const Balance t = fixed_bed(c.packing, c.box, DragModel::Thesis, false, i);
    std::printf("%s, i = %g: dp A = %.4g N; resistance: coarse %.4g + fines %.4g = %.4f dp A; "
                "thesis (one-way): coarse %.4g + fines %.4g = %.4f dp A\n",
                c.packing, i, r.seepage, r.coarse, r.fines, r.total() / r.seepage, t.coarse, t.fines,
                t.total() / t.seepage);
    EXPECT_NEAR(r.total() / r.seepage, 1.0, 0.05) << c.packing << " at i = " << i;
    EXPECT_GT(r.fines, 0.0);
    EXPECT_GT(r.coarse, 0.0);
  }
}

// Fines drifting along the flow (held at a third of the water's mean
// interstitial speed) feel the water at their relative velocity; the rest of
// each cell's exchange goes to its skeleton, so the grains together still
// receive what the water loses, and the drifting fines less than held ones
// (about in proportion to their relative velocity).
TEST(MomentumBalance, DriftingFinesTakeLessAndTheForcesStillBalance) {
  const Case c{"packing-ch3.txt", Vec3{0.01, 0.01, 0.02}};
  for (double i : {1.0, 50.0}) {
    const Balance held = fixed_bed(c.packing, c.box, DragModel::Resistance, true, i);
    const double area = c.box.x * c.box.y, porosity = 0.4137;  // the packing's
    const double v_water = held.outflow / area / porosity;
    const Balance drift = fixed_bed(c.packing, c.box, DragModel::Resistance, true, i, v_water / 3.0);
    std::printf("i = %g: held fines: forces %.5f dp A (fines %.4g N, coarse %.4g N); fines drifting at %.4g m/s: "
                "%.5f dp A (fines %.4g N, coarse %.4g N)\n",
                i, held.total() / held.seepage, held.fines, held.coarse, v_water / 3.0,
                drift.total() / drift.seepage, drift.fines, drift.coarse);
    EXPECT_NEAR(held.total() / held.seepage, 1.0, 0.05);
    EXPECT_NEAR(drift.total() / drift.seepage, 1.0, 0.05);
    // Linear law: 2/3 of the held drag (their pressure-gradient force
    // unchanged); the inertial factor and the cells' scatter widen the band.
    EXPECT_GT(drift.fines / held.fines, 0.5);
    EXPECT_LT(drift.fines / held.fines, 0.85);
  }
}

// The large packing (~3 min on this machine: its whole DEM engine and two
// 42,000-cell meshes per gradient) runs in the long tests
// (tests/long/test_momentum_large.cpp).
INSTANTIATE_TEST_SUITE_P(SharedPackings, MomentumBalance,
                         ::testing::Values(Case{"packing-ch3.txt", Vec3{0.01, 0.01, 0.02}}));

}  // namespace
}  // namespace dfmdem
