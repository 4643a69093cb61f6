// The fluid mesh of the S3 and S4 reference specimens (issue 12, item 3;
// label "long": build/tests/test_long --gtest_filter='MeshSpecimen*'): the
// mesh's porosity by volume equals the specimen's within 0.005, no cell at
// the inlet or outlet is floored, and the share of the flux carried by the
// layer along the cylinder wall is printed with the porosities of that layer
// and of the core (a grown specimen is looser along its wall: that part of
// the share is the specimen's, not the mesh's).
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "../fluid/wall_measure.hpp"
#include "coupling/specimen_generate.hpp"
#include "io/specimen_scenario.hpp"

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
}

INSTANTIATE_TEST_SUITE_P(S3S4, MeshSpecimen, ::testing::Values("s3-n035-i2.0.toml", "s4-C100-FC25-1.toml"));

}  // namespace dfmdem
