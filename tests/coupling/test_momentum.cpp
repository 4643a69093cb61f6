// One momentum balance (issue 12): in steady flow through a fixed bed the
// fluid force on all grains (coarse pressure forces + drag, fines' drag +
// pressure-gradient force; buoyancy excluded) equals the force the water
// loses between inlet and outlet, dp A, with the dfmdem model's resistance
// drag; the thesis' one-way Di Felice coupling does not (reported).
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "coupling/coupled.hpp"
#include "dem/benchmark_setup.hpp"

namespace dfmdem {
namespace {

struct Balance {
  double coarse = 0, fines = 0, seepage = 0;  // along the flow [N]
  double total() const { return coarse + fines; }
};

// The shared packing held in its box (steady flow top -> bottom at i), one
// fluid update and one DEM step (the fines' per-step drag); forces along -z.
Balance fixed_bed(const char* packing, const Vec3& box, DragModel drag, bool fines_pressure, double i) {
  ProtocolOptions p;
  p.box = box;
  DemEngine e = make_protocol_engine(std::string(DFMDEM_SHARED_DIR) + "/bench/" + packing, p);
  for (std::size_t k = 0; k < e.particles.size(); ++k) e.particles.set_flags(k, kFixed | kNoRotate);
  fluid::DfmSetup setup;
  setup.container = fluid::Container::box({0, 0, 0}, box);
  setup.options = fluid::fluid_preset("dfmdem");
  setup.options.scheme = fluid::Scheme::Steady;
  CouplingOptions co;
  co.drag = drag;
  co.fines_pressure_force = fines_pressure;
  CoupledModel model(e, setup, co);
  const double dp = i * 999.75 * 9.81 * box.z;
  model.set_boundary(fluid::BoundaryPressure::top_bottom(dp, 0.0));
  model.fluid_update(true);
  model.step();  // apply_fluid_forces: the fines' drag at their (zero) velocity
  Balance b;
  b.coarse = -model.stats().force_coarse.z;
  b.fines = -model.stats().force_fines.z;
  b.seepage = dp * box.x * box.y;
  return b;
}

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

// The large packing (~3 min on this machine: its whole DEM engine and two
// 42,000-cell meshes per gradient) is not in the default run yet.
INSTANTIATE_TEST_SUITE_P(SharedPackings, MomentumBalance,
                         ::testing::Values(Case{"packing-ch3.txt", Vec3{0.01, 0.01, 0.02}}));

}  // namespace
}  // namespace dfmdem
