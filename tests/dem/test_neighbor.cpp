// The multi-level neighbour grid finds exactly the pairs brute force finds,
// on random polydisperse packings with size ratios 1, 5 and 10.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "dem/neighbor.hpp"

namespace dfmdem {
namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet as_set(const PairList& l) {
  PairSet s;
  for (std::uint32_t i = 0; i + 1 < l.start.size(); ++i)
    for (std::uint32_t e = l.start[i]; e < l.start[i + 1]; ++e) {
      const std::uint32_t j = l.j[e];
      EXPECT_NE(i, j);
      EXPECT_TRUE(s.insert({std::min(i, j), std::max(i, j)}).second) << "pair listed twice";
    }
  return s;
}

// Bimodal mixture: coarse radius r_c, fines r_c / ratio, `fines_per_coarse`
// times more fines; random overlapping positions at packing-like density.
void mixture(double ratio, int n_coarse, int fines_per_coarse, unsigned seed, std::vector<Vec3>& x,
             std::vector<double>& r) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  const double rc = 1e-3, rf = rc / ratio;
  const int n = n_coarse * (1 + fines_per_coarse);
  const double L = std::cbrt(n_coarse * 4.19 / 0.45) * rc;  // coarse at ~45 % volume fraction
  for (int k = 0; k < n; ++k) {
    const bool coarse = k < n_coarse;
    const double base = coarse ? rc : rf;
    r.push_back(base * (0.85 + 0.3 * U(rng)));  // +/- 15 % polydispersity within a class
    x.push_back({L * U(rng), L * U(rng), L * U(rng)});
  }
  std::shuffle(x.begin(), x.end(), rng);  // classes interleaved in memory
}

class NeighborVsBrute : public ::testing::TestWithParam<double> {};

TEST_P(NeighborVsBrute, SamePairSet) {
  const double ratio = GetParam();
  std::vector<Vec3> x;
  std::vector<double> r;
  mixture(ratio, 120, ratio == 1.0 ? 0 : 20, 1234 + static_cast<unsigned>(ratio), x, r);
  for (double extra : {0.0, 5e-5, 3e-4}) {
    PairList grid1, grid2, brute;
    build_pairs(x, r, extra, 1, grid1);
    build_pairs(x, r, extra, 2, grid2);
    build_pairs_brute(x, r, extra, brute);
    const PairSet b = as_set(brute);
    EXPECT_GT(b.size(), x.size() / 4) << "test packing too sparse to mean anything";
    EXPECT_EQ(as_set(grid1), b) << "ratio " << ratio << " extra " << extra;
    EXPECT_EQ(grid1.start, grid2.start);  // thread count does not change the list
    EXPECT_EQ(grid1.j, grid2.j);
  }
}

INSTANTIATE_TEST_SUITE_P(SizeRatios, NeighborVsBrute, ::testing::Values(1.0, 5.0, 10.0));

TEST(SpatialOrder, IsAPermutation) {
  std::vector<Vec3> x;
  std::vector<double> r;
  mixture(5.0, 50, 10, 99, x, r);
  auto order = spatial_order(x, 2e-3);
  std::sort(order.begin(), order.end());
  for (std::uint32_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
}

}  // namespace
}  // namespace dfmdem
