// Fluid restart: a DfmFluid saved after rebuilds, moves and solves and
// restored into a fresh object gives bitwise the same pressures, solver
// decisions (stale-factor CG iterations, refactorizations) and coarse forces
// at the following moves, rebuilds and solves. The running object does
// nothing at the checkpoint moment (no reset_solver()).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>

#include "../fluid/fixtures.hpp"
#include "sim/checkpoint_fluid.hpp"

namespace dfmdem {
namespace {

using fluid::BoundaryPressure;
using fluid::DfmFluid;
using fluid::DfmSetup;
using fluid::LinearBackend;
using fluid::StepResult;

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

bool stale(const StepResult& r) { return r.iterations > 0 && !r.refactorized; }

const char* name(LinearBackend b) {
  switch (b) {
    case LinearBackend::Cholmod: return "Cholmod";
    case LinearBackend::EigenLDLT: return "EigenLDLT";
    case LinearBackend::ConjugateGradient: return "ConjugateGradient";
    default: return "Auto";
  }
}

class CheckpointFluidBackend : public ::testing::TestWithParam<LinearBackend> {
 protected:
  const fluid_test::SplitPacking& pk = fluid_test::shared_packing("packing-ch3.txt");
  const BoundaryPressure bc = BoundaryPressure::top_bottom(1e4, 0.0);
  const double dt = 2e-9;

  DfmSetup setup() const {
    DfmSetup s;
    s.container = pk.box;
    s.options.backend = GetParam();
    // The solver's own decisions (stale factor or not) are what these tests
    // steer: one linear solve per step (the Forchheimer iterations have
    // their own restart test below).
    s.options.flow_law = fluid::FlowLaw::Darcy;
    // Auto: the ordering carried over rebuilds (METIS, then carried), which
    // at the default threshold starts above this mesh's 4,926 cells.
    if (GetParam() == LinearBackend::Auto) s.options.carry_orderings_above = 0;
    return s;
  }

  // Saves `a` (nothing else done to it) and loads the file into a fresh object.
  std::unique_ptr<DfmFluid> save_and_load(const DfmFluid& a, const std::string& tag) const {
    const std::string path = ::testing::TempDir() + "dfmdem_fluid_" + tag + "_" + name(GetParam()) + ".ckpt";
    {
      BinaryWriter w(path);
      save_fluid(w, a);
      w.commit();
    }
    auto b = std::make_unique<DfmFluid>(setup());
    BinaryReader r(path);
    load_fluid(r, *b);
    return b;
  }

  // The same solve on both; the results (solver decisions included) and the
  // pressures must be identical. Returns a's result.
  StepResult solve_both(DfmFluid& a, DfmFluid& b, const char* what) const {
    const StepResult ra = a.solve(bc, dt), rb = b.solve(bc, dt);
    EXPECT_EQ(ra.iterations, rb.iterations) << what;
    EXPECT_EQ(ra.refactorized, rb.refactorized) << what;
    EXPECT_EQ(std::memcmp(&ra.balance_error, &rb.balance_error, sizeof(double)), 0) << what;
    EXPECT_TRUE(bitwise_equal(a.pressure(), b.pressure())) << what;
    EXPECT_EQ(a.solver().analyses(), b.solver().analyses()) << what;
    EXPECT_EQ(a.solver().factorizations(), b.solver().factorizations()) << what;
    std::printf("  %-34s %s, %2d CG iterations\n", what, ra.refactorized ? "refactorized" : "same/stale factor",
                ra.iterations);
    return ra;
  }

  void expect_same_forces(const DfmFluid& a, const DfmFluid& b) const {
    const auto fa = a.coarse_forces(bc), fb = b.coarse_forces(bc);
    ASSERT_EQ(fa.size(), fb.size());
    EXPECT_EQ(std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(Vec3)), 0);
  }

  // Both continue through solves, moves (stale-factor CG), a rebuild of the
  // same topology and one of another topology.
  // x: the coarse positions now, x_rebuilt: those of the last rebuild, f: the fines now.
  void continue_both(DfmFluid& a, DfmFluid& b, const std::vector<Vec3>& x, const std::vector<Vec3>& x_rebuilt,
                     const std::vector<Vec3>& f) const {
    const bool direct = a.solver().backend() != LinearBackend::ConjugateGradient;
    int stale_after = 0;
    stale_after += stale(solve_both(a, b, "solve after restore"));
    auto xm = x;
    for (int k = 0; k < 3; ++k) {
      xm = jiggle(xm, pk.coarse_r, 1e-5, 10 + k);
      a.move(xm, f, pk.fine_r);
      b.move(xm, f, pk.fine_r);
      stale_after += stale(solve_both(a, b, "tiny move"));
    }
    if (direct) {
      EXPECT_GT(stale_after, 0) << "the stale-factor CG was not exercised after the restore";
    }
    expect_same_forces(a, b);

    // Rebuild at the coarse positions of the last rebuild (CGAL's cell order
    // changes under perturbations as small as 1e-14 r), fines perturbed: the
    // same topology, the solver keeps its pattern (and factor).
    const int analyses = a.solver().analyses();
    const auto xs = x_rebuilt;
    const auto fs = jiggle(pk.fine_x, pk.fine_r, 1e-3, 20);
    a.rebuild(xs, pk.coarse_r, fs, pk.fine_r);
    b.rebuild(xs, pk.coarse_r, fs, pk.fine_r);
    EXPECT_TRUE(bitwise_equal(a.pressure(), b.pressure()));
    solve_both(a, b, "rebuild, same topology");
    EXPECT_EQ(a.solver().analyses(), analyses) << "the rebuild was expected to keep the topology";
    xm = jiggle(xs, pk.coarse_r, 2e-3, 13);
    a.move(xm, fs, pk.fine_r);
    b.move(xm, fs, pk.fine_r);
    solve_both(a, b, "small move");
    EXPECT_EQ(a.solver().analyses(), analyses);
    solve_both(a, b, "solve");

    // Rebuild of another topology (pressure transfer, new pattern).
    const auto xc = jiggle(xm, pk.coarse_r, 0.02, 21);
    a.rebuild(xc, pk.coarse_r, fs, pk.fine_r);
    b.rebuild(xc, pk.coarse_r, fs, pk.fine_r);
    EXPECT_TRUE(bitwise_equal(a.pressure(), b.pressure()));
    solve_both(a, b, "rebuild, new topology");
    // The CG backend analyzes nothing; Auto's carried order is analyzed, and
    // when it fills too much METIS's too.
    if (GetParam() == LinearBackend::Auto) {
      EXPECT_GE(a.solver().analyses(), analyses + 1);
      EXPECT_LE(a.solver().analyses(), analyses + 2);
    } else {
      EXPECT_EQ(a.solver().analyses(), analyses + (direct ? 1 : 0));
    }
    EXPECT_EQ(a.solver().analyses(), b.solver().analyses());
    if (GetParam() == LinearBackend::Auto) {  // carried, or METIS again when the carried order filled too much
      EXPECT_NE(a.solver().export_state().order_origin, fluid::OrderOrigin::Factorization);
      EXPECT_EQ(a.solver().export_state().order_origin, b.solver().export_state().order_origin);
      EXPECT_EQ(a.solver().export_state().order, b.solver().export_state().order);
    }
    const auto xt = jiggle(xc, pk.coarse_r, 1e-5, 22);
    a.move(xt, fs, pk.fine_r);
    b.move(xt, fs, pk.fine_r);
    solve_both(a, b, "tiny move");
    expect_same_forces(a, b);
  }
};

TEST_P(CheckpointFluidBackend, RestoredFluidContinuesBitwiseWithoutReset) {
  ASSERT_GT(pk.fine_x.size(), 0u);
  DfmFluid a(setup());
  a.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  for (int k = 0; k < 5; ++k) a.solve(bc, dt);
  // A remesh with a state transfer, then tiny moves: the solver answers them
  // by CG preconditioned with the remesh's factor.
  const auto x1 = jiggle(pk.coarse_x, pk.coarse_r, 0.02, 1);
  a.rebuild(x1, pk.coarse_r, pk.fine_x, pk.fine_r);
  a.solve(bc, dt);
  const auto f2 = jiggle(pk.fine_x, pk.fine_r, 1e-5, 3);
  auto x = x1;
  StepResult last;
  int stale_before = 0;
  for (int k = 0; k < 3; ++k) {
    x = jiggle(x, pk.coarse_r, 1e-5, 2 + 2 * k);
    a.move(x, f2, pk.fine_r);
    last = a.solve(bc, dt);
    stale_before += stale(last);
  }
  std::printf("%s: last solve before the checkpoint: %s, %d CG iterations\n", name(GetParam()),
              last.refactorized ? "refactorized" : "stale factor", last.iterations);
  if (GetParam() != LinearBackend::ConjugateGradient) {
    EXPECT_TRUE(stale(last)) << "the checkpoint should catch the solver on a stale factor";
    EXPECT_GT(stale_before, 0);
  }

  if (GetParam() == LinearBackend::Auto) {  // the remesh's pattern is ordered by METIS (saved with the state)
    EXPECT_EQ(a.export_state().solver.order_origin, fluid::OrderOrigin::Metis);
    EXPECT_FALSE(a.export_state().solver.order.empty());
  }
  const auto b = save_and_load(a, "stale");  // no reset_solver() on a
  ASSERT_EQ(b->mesh().cell_count(), a.mesh().cell_count());
  EXPECT_TRUE(b->mesh().cells == a.mesh().cells);
  EXPECT_TRUE(bitwise_equal(b->pressure(), a.pressure()));
  EXPECT_TRUE(bitwise_equal(b->network().g, a.network().g));
  EXPECT_TRUE(b->fine_cells() == a.fine_cells());
  EXPECT_EQ(b->solver().backend(), a.solver().backend());
  EXPECT_EQ(b->solver().analyses(), a.solver().analyses());
  EXPECT_EQ(b->solver().factorizations(), a.solver().factorizations());
  double pmax = 0;
  for (double p : a.pressure()) pmax = std::max(pmax, p);
  ASSERT_GT(pmax, 100.0);  // a non-trivial field
  continue_both(a, *b, x, x1, f2);
}

// Checkpoint between a remesh of another topology and its first solve: the
// solver's pattern is the old network's (stored explicitly).
TEST_P(CheckpointFluidBackend, CheckpointBetweenRemeshAndSolve) {
  DfmFluid a(setup());
  a.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  a.solve(bc, dt);
  auto x = jiggle(pk.coarse_x, pk.coarse_r, 1e-5, 30);
  a.move(x, pk.fine_x, pk.fine_r);
  a.solve(bc, dt);
  // A first remesh of another topology (Auto: its pattern ordered by METIS),
  // then the one whose solve the checkpoint comes before.
  x = jiggle(x, pk.coarse_r, 0.02, 32);
  a.rebuild(x, pk.coarse_r, pk.fine_x, pk.fine_r);
  a.solve(bc, dt);
  x = jiggle(x, pk.coarse_r, 0.02, 31);
  a.rebuild(x, pk.coarse_r, pk.fine_x, pk.fine_r);
  const fluid::DfmState st = a.export_state();
  if (GetParam() == LinearBackend::Auto) {  // the carried order is pending in the state
    EXPECT_EQ(st.solver.order_origin, fluid::OrderOrigin::Metis);
    EXPECT_EQ(st.solver.carry_key.size(), static_cast<std::size_t>(a.mesh().cell_count()));
  }
  EXPECT_FALSE(st.solver_pattern_is_network);
  EXPECT_FALSE(st.solver.face_a.empty());
  const auto b = save_and_load(a, "remesh");
  EXPECT_EQ(b->solver().analyses(), a.solver().analyses());
  EXPECT_TRUE(bitwise_equal(b->pressure(), a.pressure()));
  continue_both(a, *b, x, x, pk.fine_x);
}

// Before the first solve the solver has no pattern at all.
TEST_P(CheckpointFluidBackend, CheckpointBeforeAnySolve) {
  DfmFluid a(setup());
  a.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  EXPECT_EQ(a.export_state().solver.cells, -1);
  const auto b = save_and_load(a, "fresh");
  solve_both(a, *b, "first solve");
  auto x = jiggle(pk.coarse_x, pk.coarse_r, 1e-5, 40);
  a.move(x, pk.fine_x, pk.fine_r);
  b->move(x, pk.fine_x, pk.fine_r);
  solve_both(a, *b, "tiny move");
}

INSTANTIATE_TEST_SUITE_P(Backends, CheckpointFluidBackend,
                         ::testing::Values(LinearBackend::EigenLDLT, LinearBackend::Cholmod,
                                           LinearBackend::ConjugateGradient, LinearBackend::Auto),
                         [](const auto& info) { return std::string(name(info.param)); });

// The message load_fluid throws on `path`, or "" (and a failure) when it loads.
std::string fluid_load_error(const std::string& path, DfmFluid& into) {
  BinaryReader r(path);
  try {
    load_fluid(r, into);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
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
  const std::string e = fluid_load_error(path, b);
  EXPECT_NE(e.find("fluid container differs"), std::string::npos) << e;
  EXPECT_NE(e.find(path), std::string::npos) << e;
}

TEST(CheckpointFluid, OtherBackendIsRejected) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  DfmSetup setup;
  setup.container = pk.box;
  setup.options.backend = LinearBackend::EigenLDLT;
  DfmFluid a(setup);
  a.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  a.solve(BoundaryPressure::top_bottom(1e4, 0.0), 2e-9);
  const std::string path = ::testing::TempDir() + "dfmdem_fluid_backend.ckpt";
  BinaryWriter w(path);
  save_fluid(w, a);
  w.commit();
  DfmSetup other = setup;
  other.options.backend = LinearBackend::Cholmod;
  DfmFluid b(other);
  const std::string e = fluid_load_error(path, b);
  EXPECT_NE(e.find("another linear backend"), std::string::npos) << e;
  EXPECT_NE(e.find(path), std::string::npos) << e;
}

// A "fluid" section of format 1 (no format number: it began with the
// container's u8 shape) is refused with a clear message.
TEST(CheckpointFluid, FormatOneIsRejected) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  DfmSetup setup;
  setup.container = pk.box;
  const std::string path = ::testing::TempDir() + "dfmdem_fluid_v1.ckpt";
  {
    BinaryWriter w(path);
    w.begin_section("fluid");
    w.pod(setup.container.shape);
    w.pod(setup.container.lo);
    w.pod(setup.container.hi);
    w.pod(setup.container.axis_xy);
    w.pod(setup.container.radius);
    w.vec(pk.coarse_x);
    w.end_section();
    w.commit();
  }
  DfmFluid b(setup);
  const std::string e = fluid_load_error(path, b);
  EXPECT_NE(e.find("fluid section of format 1"), std::string::npos) << e;
  EXPECT_NE(e.find(path), std::string::npos) << e;
}


// A Forchheimer network (the default flow law) restores bitwise too: the
// checkpoint keeps the conductances of the last solve (fluid format 5), and
// the restored object's next steps (moves, a rebuild, their iterations) are
// the original's.
TEST(CheckpointFluid, ForchheimerRestoresBitwise) {
  const auto& pk = fluid_test::shared_packing("packing-ch3.txt");
  DfmSetup setup;
  setup.container = pk.box;
  ASSERT_EQ(setup.options.flow_law, fluid::FlowLaw::Forchheimer);
  const BoundaryPressure bc = BoundaryPressure::top_bottom(5e4, 0.0);
  fluid::DfmFluid a(setup);
  a.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  a.solve(bc, 1e-5);
  std::vector<Vec3> x = pk.coarse_x;
  for (std::size_t i = 0; i < x.size(); ++i) x[i].z += 1e-3 * pk.coarse_r[i] * std::sin(1.0 * i);
  a.move(x, pk.fine_x, pk.fine_r);
  const fluid::StepResult before = a.solve(bc, 1e-5);
  EXPECT_GT(before.flow_iterations, 0);
  const std::string path = ::testing::TempDir() + "dfmdem_fluid_forchheimer.ckpt";
  {
    BinaryWriter w(path);
    save_fluid(w, a);
    w.commit();
  }
  fluid::DfmFluid b(setup);
  {
    BinaryReader r(path);
    load_fluid(r, b);
  }
  EXPECT_TRUE(bitwise_equal(b.network().g, a.network().g));
  EXPECT_TRUE(bitwise_equal(b.pressure(), a.pressure()));
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < x.size(); ++i) x[i].x += 1e-4 * pk.coarse_r[i] * std::cos(2.0 * i + k);
    if (k == 1) {
      a.rebuild(x, pk.coarse_r, pk.fine_x, pk.fine_r);
      b.rebuild(x, pk.coarse_r, pk.fine_x, pk.fine_r);
    } else {
      a.move(x, pk.fine_x, pk.fine_r);
      b.move(x, pk.fine_x, pk.fine_r);
    }
    const fluid::StepResult ra = a.solve(bc, 1e-5), rb = b.solve(bc, 1e-5);
    EXPECT_EQ(ra.flow_iterations, rb.flow_iterations) << "step " << k;
    EXPECT_TRUE(bitwise_equal(b.pressure(), a.pressure())) << "step " << k;
  }
}
}  // namespace
}  // namespace dfmdem
