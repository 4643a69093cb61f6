// Fluid restart: a DfmFluid saved after rebuilds, moves and solves and
// restored into a fresh object gives bitwise the same pressures at the
// following move, rebuild and solves.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "../fluid/fixtures.hpp"
#include "io/checkpoint_fluid.hpp"

namespace dfmdem {
namespace {

using fluid::BoundaryPressure;
using fluid::DfmFluid;
using fluid::DfmSetup;

std::vector<Vec3> jiggle(const std::vector<Vec3>& x, const std::vector<double>& r, double frac,
                         unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vec3> out = x;
  for (std::size_t i = 0; i < x.size(); ++i) out[i] += Vec3{n(rng), n(rng), n(rng)} * (frac * r[i]);
  return out;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(CheckpointFluid, RestoredFluidSolvesBitwiseLikeTheOriginal) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  ASSERT_GT(pk.fine_x.size(), 0u);
  DfmSetup setup;
  setup.container = pk.box;
  const BoundaryPressure bc = BoundaryPressure::top_bottom(1e4, 0.0);
  const double dt = 2e-9;

  DfmFluid a(setup);
  a.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  for (int k = 0; k < 5; ++k) a.solve(bc, dt);
  // A remesh with a state transfer, then tiny moves: the solver answers them
  // by CG preconditioned with the remesh's factor, which the restored object
  // does not have. Without reset_solver() below the test fails.
  const auto x1 = jiggle(pk.coarse_x, pk.coarse_r, 0.02, 1);
  a.rebuild(x1, pk.coarse_r, pk.fine_x, pk.fine_r);
  a.solve(bc, dt);
  const auto x2 = jiggle(x1, pk.coarse_r, 1e-5, 2);
  const auto f2 = jiggle(pk.fine_x, pk.fine_r, 1e-5, 3);
  a.move(x2, f2, pk.fine_r);
  a.solve(bc, dt);
  const auto x3 = jiggle(x2, pk.coarse_r, 1e-5, 4);
  a.move(x3, f2, pk.fine_r);
  const fluid::StepResult last = a.solve(bc, dt);
  std::printf("last solve before the checkpoint: %s, %d CG iterations\n",
              last.refactorized ? "refactorized" : "stale factor", last.iterations);

  a.reset_solver();  // the checkpoint moment
  const std::string path = ::testing::TempDir() + "dfmdem_fluid.ckpt";
  {
    BinaryWriter w(path);
    save_fluid(w, a);
    w.commit();
  }
  DfmFluid b(setup);
  {
    BinaryReader r(path);
    load_fluid(r, b);
  }
  ASSERT_EQ(b.mesh().cell_count(), a.mesh().cell_count());
  EXPECT_TRUE(b.mesh().cells == a.mesh().cells);
  EXPECT_TRUE(bitwise_equal(b.pressure(), a.pressure()));
  EXPECT_TRUE(bitwise_equal(b.network().g, a.network().g));
  EXPECT_TRUE(b.fine_cells() == a.fine_cells());
  double pmax = 0;
  for (double p : a.pressure()) pmax = std::max(pmax, p);
  ASSERT_GT(pmax, 100.0);  // a non-trivial field

  // Continue both: solves, a move, a perturbed rebuild (pressure transfer).
  for (DfmFluid* f : {&a, &b}) {
    f->solve(bc, dt);
    f->move(jiggle(x3, pk.coarse_r, 0.002, 5), f2, pk.fine_r);
    f->solve(bc, dt);
  }
  EXPECT_TRUE(bitwise_equal(b.pressure(), a.pressure()));
  const auto x4 = jiggle(x3, pk.coarse_r, 0.02, 6);
  for (DfmFluid* f : {&a, &b}) {
    f->rebuild(x4, pk.coarse_r, pk.fine_x, pk.fine_r);
    f->solve(bc, dt);
    f->solve(bc, dt);
  }
  EXPECT_TRUE(bitwise_equal(b.pressure(), a.pressure()));
  const auto fa = a.coarse_forces(bc), fb = b.coarse_forces(bc);
  ASSERT_EQ(fa.size(), fb.size());
  EXPECT_EQ(std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(Vec3)), 0);
}

TEST(CheckpointFluid, OtherContainerIsRejected) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  DfmSetup setup;
  setup.container = pk.box;
  DfmFluid a(setup);
  a.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  const std::string path = ::testing::TempDir() + "dfmdem_fluid_box.ckpt";
  BinaryWriter w(path);
  save_fluid(w, a);
  w.commit();
  DfmSetup other = setup;
  other.container.hi.z += 1e-3;
  DfmFluid b(other);
  BinaryReader r(path);
  try {
    load_fluid(r, b);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fluid container differs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dfmdem
