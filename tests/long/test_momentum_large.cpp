// The momentum balance of tests/coupling/test_momentum.cpp on the large
// shared packing (label long: build/tests/test_long --gtest_filter='MomentumLarge*').
#include <gtest/gtest.h>

#include <cstdio>

#include "../coupling/momentum_fixture.hpp"

namespace dfmdem {

TEST(MomentumLarge, FluidForceOnAFixedBedEqualsTheSeepageForce) {
  for (double i : {1.0, 50.0}) {
    const Balance r = fixed_bed("packing-large.txt", Vec3{0.028, 0.028, 0.028}, DragModel::Resistance, true, i);
    std::printf("RESULT packing-large.txt, i = %g: dp A = %.4g N; resistance: coarse %.4g + fines %.4g = %.4f dp A\n",
                i, r.seepage, r.coarse, r.fines, r.total() / r.seepage);
    EXPECT_NEAR(r.total() / r.seepage, 1.0, 0.05) << "i = " << i;
  }
}

}  // namespace dfmdem
