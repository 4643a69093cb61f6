// CoupledModel wiring: on the frozen ch3 packing with 10 kPa top / 0 bottom,
// the pressure forces on the coarse skeleton push along the flow with the
// magnitude of -V grad p of a near-linear field, the fines' cells carry a
// downward flow, and their drag points along it.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "coupling/coupled.hpp"
#include "dem/benchmark_setup.hpp"

namespace dfmdem {
namespace {

// The frozen ch3 packing in its 10 x 10 x 20 mm box, and a steady fluid
// set-up on that box.
const Vec3 kCh3Box{0.01, 0.01, 0.02};

DemEngine frozen_ch3() {
  ProtocolOptions p;
  p.box = kCh3Box;
  DemEngine e = make_protocol_engine(DFMDEM_BENCH_DIR "/packing-ch3.txt", p);
  for (std::size_t i = 0; i < e.particles.size(); ++i) e.particles.set_flags(i, kFixed | kNoRotate);
  return e;
}

fluid::DfmSetup steady_setup() {
  fluid::DfmSetup setup;
  setup.container = fluid::Container::box({0, 0, 0}, kCh3Box);
  setup.options = fluid::fluid_preset("dfmdem");
  setup.options.scheme = fluid::Scheme::Steady;
  return setup;
}

TEST(CoupledModel, PressureForcesAndFineVelocitiesFollowTheFlow) {
  DemEngine e = frozen_ch3();
  const fluid::DfmSetup setup = steady_setup();
  CoupledModel model(e, setup, CouplingOptions{});
  const double dp = 1e4, L = 0.02;
  model.set_boundary(fluid::BoundaryPressure::top_bottom(dp, 0.0));
  model.fluid_update(true);

  double Fz = 0, Vc = 0;
  double uz = 0;
  std::size_t fines = 0, down = 0;
  for (std::size_t i = 0; i < e.particles.size(); ++i) {
    const std::int64_t id = e.particles.id[i];
    if (e.particles.kind[i] == Kind::Coarse) {
      Fz += model.pressure_force_of(id).z;
      Vc += 4.0 / 3.0 * std::numbers::pi * std::pow(e.particles.r[i], 3);
    } else {
      uz += model.cell_velocity_of(id).z;
      ++fines;
      down += model.cell_velocity_of(id).z < 0;
    }
  }
  // -V grad p with grad p = dp / L (pressure rises towards the top inlet).
  const double expected = -Vc * dp / L;
  std::printf("coarse pressure force / (-V dp/L) = %.4f\n", Fz / expected);
  EXPECT_LT(Fz, 0.0);
  EXPECT_NEAR(Fz / expected, 1.0, 0.25) << "sum of coarse pressure forces " << Fz << " N, -V dp/L " << expected;
  EXPECT_LT(uz / fines, 0.0);
  EXPECT_GT(down, fines * 3 / 4);  // most fines sit in cells flowing downwards

  // One coupled step: fines get drag along the flow (plus buoyancy, up).
  model.step();
  double drag_z = 0;
  for (std::size_t i = 0; i < e.particles.size(); ++i)
    if (e.particles.kind[i] == Kind::Fine) {
      const double V = 4.0 / 3.0 * std::numbers::pi * std::pow(e.particles.r[i], 3);
      drag_z += e.particles.f_ext[i].z - 999.75 * V * 9.81;  // remove the buoyancy
    }
  EXPECT_LT(drag_z, 0.0);
  // Step 0 was due a fluid update, but fluid_update() ran at this step already.
  EXPECT_EQ(model.stats().fluid_steps, 1u);
  model.run(100);
  EXPECT_EQ(model.stats().fluid_steps, 2u);  // the next one at step 100
}

// Under servo walls the fluid's boundary is theirs (CoupledModel::
// follow_container, SuffusionRun): each rebuild takes the container the
// callback gives. A container 0.2 mm wider than the packing on each side,
// as a consolidation that draws the side walls in leaves it, carries more
// flow past the grains in its wall cells (here 1.29x the fitted box's).
TEST(CoupledModel, FluidBoundaryFollowsTheWallsAtEachRebuild) {
  DemEngine e = frozen_ch3();
  const fluid::DfmSetup setup = steady_setup();
  const double gap = 2e-4;
  CoupledModel model(e, setup, CouplingOptions{});
  model.set_boundary(fluid::BoundaryPressure::top_bottom(1e4, 0.0));
  fluid::Container walls = fluid::Container::box({-gap, -gap, 0}, {0.01 + gap, 0.01 + gap, 0.02});
  model.follow_container([&] { return walls; });
  model.fluid_update(true);
  const double q_gap = model.stats().last_solve.outflow;
  const auto inside = [&](const fluid::Container& c) {
    const fluid::TetMesh& m = model.fluid().mesh();
    for (int v = 0; v < m.vertex_count(); ++v)
      for (int a = 0; a < 3; ++a)
        if (m.x[v][a] < c.lo[a] - 1e-12 || m.x[v][a] > c.hi[a] + 1e-12) return false;
    return true;
  };
  EXPECT_TRUE(inside(walls));
  EXPECT_FALSE(inside(setup.container)) << "the wider walls' virtual vertices lie outside the packing's box";
  walls = setup.container;
  model.fluid_update(true);
  const double q_fit = model.stats().last_solve.outflow;
  EXPECT_EQ(model.fluid().setup().container.lo.x, 0.0);
  EXPECT_TRUE(inside(walls));
  std::printf("outflow with a %.1f mm gap beside the walls / fitted: %.3f\n", 1e3 * gap, q_gap / q_fit);
  // The gap carries flow through the wall cells (on S4 5.6x the specimen's,
  // where an open slot of that width, w^2/12 over its 3 % of the section,
  // would add about 4 %): following the walls is what removes it.
  EXPECT_GT(q_gap, 1.05 * q_fit);
}

}  // namespace
}  // namespace dfmdem
