// The fluid mesh of the S3 and S4 reference specimens (issue 12, item 3;
// label "long": build/tests/test_long --gtest_filter='MeshSpecimen*'): the
// mesh's porosity by volume equals the specimen's within 0.005, no cell at
// the inlet or outlet is floored, and the share of the flux carried by the
// layer along the cylinder wall is printed with the porosities of that layer
// and of the core (a grown specimen is looser along its wall: that part of
// the share is the specimen's, not the mesh's). And the steady flow through
// the specimen, grains held, at the scenario's gradient: the Darcy velocity
// of the Forchheimer law within 1.5x Ergun's with the specimen's porosity and
// Sauter diameter (the Darcy law's printed beside it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "../fluid/wall_measure.hpp"
#include "sim/specimen_generate.hpp"
#include "scenario/specimen_scenario.hpp"

namespace dfmdem {
namespace {

std::string scenario(const std::string& name) { return std::string(DFMDEM_SOURCE_DIR) + "/scenarios/" + name; }

}  // namespace

class MeshSpecimen : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshSpecimen, PorosityByVolumeAndWallLayer) {
  const SpecimenScenario sc = read_specimen_scenario(scenario(GetParam()));
  ASSERT_EQ(sc.container.shape, ContainerSpec::Shape::Cylinder);
  const Specimen s = generate_specimen(sc);
  const ParticleStore& P = s.engine.particles;
  std::vector<Vec3> cx, fx;
  std::vector<double> cr, fr;
  double solid = 0, fines_d = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const bool fine = P.kind[i] == Kind::Fine;
    (fine ? fx : cx).push_back(P.x[i]);
    (fine ? fr : cr).push_back(P.r[i]);
    solid += 4.0 / 3.0 * std::numbers::pi * P.r[i] * P.r[i] * P.r[i];
    if (fine) fines_d += 2 * P.r[i];
  }
  const fluid::Container box = fluid::Container::cylinder(0, 0, 0.5 * sc.container.diameter, 0, sc.container.height);
  const double n = 1.0 - solid / box.volume();
  for (const char* model : {"dfmdem", "thesis"}) {
    fluid::FluidOptions o = fluid::fluid_preset(model);
    o.fines_diameter = fines_d / static_cast<double>(fr.size());
    o.scheme = fluid::Scheme::Steady;
    o.flow_law = fluid::FlowLaw::Darcy;
    fluid::DfmFluid fluid({box, o, {}});
    fluid.rebuild(cx, cr, fx, fr);
    const fluid::BoundaryPressure bc = fluid::BoundaryPressure::top_bottom(1e3, 0.0);
    fluid.solve(bc, 0.0);
    const fluid::WallFigures w = fluid::measure_wall(fluid, box, cr, bc);
    std::printf("RESULT %s %s: %zu coarse + %zu fines, %d cells; porosity %.4f, mesh by volume %.4f (without the "
                "virtual solid %.4f), hull / cylinder volume %.5f; %d floored, %d of the %d inlet/outlet cells; "
                "wall layer %.3g m: %.1f %% of the volume, %.1f %% of the flux (ratio %.3f), porosity %.3f (core %.3f)\n",
                GetParam(), model, cx.size(), fx.size(), fluid.mesh().cell_count(), n, w.mesh_porosity,
                w.mesh_porosity_particles, w.hull_volume / box.volume(), w.floored, w.floored_end, w.end_cells,
                w.layer, 100 * w.layer_volume_share, 100 * w.layer_flux_share,
                w.layer_flux_share / w.layer_volume_share, w.layer_porosity, w.core_porosity);
    EXPECT_NEAR(w.mesh_porosity_particles, n, 0.005) << model;
    EXPECT_EQ(w.floored_end, 0) << model;
  }
  double d3 = 0, d2 = 0;
  for (double r : P.r) {
    d3 += r * r * r;
    d2 += r * r;
  }
  const double d = 2 * d3 / d2, i = std::string(GetParam()).rfind("s4", 0) == 0 ? 10.0 : 2.0;
  for (const fluid::FlowLaw law : {fluid::FlowLaw::Forchheimer, fluid::FlowLaw::Darcy}) {
    fluid::FluidOptions o = fluid::fluid_preset("dfmdem");
    o.fines_diameter = fines_d / static_cast<double>(fr.size());
    o.scheme = fluid::Scheme::Steady;
    o.flow_law = law;
    fluid::DfmFluid fluid({box, o, {}});
    fluid.rebuild(cx, cr, fx, fr);
    const double G = i * o.density * o.gravity;
    const fluid::StepResult r = fluid.solve(fluid::BoundaryPressure::top_bottom(G * box.height(), 0.0), 0.0);
    const double q = r.inflow / box.section_area();
    const double A = 150.0 * o.viscosity * (1 - n) * (1 - n) / (n * n * n * d * d);
    const double B = 1.75 * o.density * (1 - n) / (n * n * n * d);
    const double q_ergun = 2.0 * G / (A + std::sqrt(A * A + 4.0 * B * G));
    const bool forch = law == fluid::FlowLaw::Forchheimer;
    std::printf("RESULT %s steady at i = %.0f, %s law: q = %.4f m/s, Ergun (n %.4f, Sauter d %.3e m) %.4f m/s, "
                "ratio %.2f, Re_p %.0f, %d solves\n",
                GetParam(), i, forch ? "Forchheimer" : "Darcy", q, n, d, q_ergun, q / q_ergun,
                o.density * q * d / o.viscosity, r.flow_iterations);
    if (forch) {
      EXPECT_GT(q / q_ergun, 1.0 / 1.5);
      EXPECT_LT(q / q_ergun, 1.5);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(S3S4, MeshSpecimen, ::testing::Values("s3-n035-i2.0.toml", "s4-C100-FC25-1.toml"));

}  // namespace dfmdem
