// True cell porosity and the wall skin (issue 12, item 3): the mesh's
// porosity by volume against the packing's, the outer layer's share of the
// flux against its share of the cross-section, and no floored cell at the
// inlet or outlet (docs/theory/fluid.md §2-3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fixtures.hpp"
#include "fluid/dfm.hpp"
#include "wall_measure.hpp"

using namespace dfmdem;
using namespace dfmdem::fluid;

namespace {

FluidOptions with_fines_diameter(FluidOptions o, const fluid_test::SplitPacking& pk) {
  double d = 0;
  for (double r : pk.fine_r) d += 2 * r;
  o.fines_diameter = d / static_cast<double>(pk.fine_r.size());
  return o;
}

}  // namespace

class FluidWall : public ::testing::TestWithParam<const char*> {};

// The solid of the mesh (exact vertex-ball parts, overflow booked across the
// face it crosses, fines by centre) is the packing's: porosity within 0.005
// (the thesis preset's virtual solid aside). No virtual solid floors a cell
// at the inlet or outlet: the cells floored there lie inside grains that
// touch the end walls (the grains' own ball parts fill them), with and
// without the virtual radius.
TEST_P(FluidWall, MeshPorosityByVolumeIsThePackings) {
  const auto& pk = fluid_test::shared_packing(GetParam());
  const double n = 1.0 - pk.solid_volume / pk.box.volume();
  int grain_floored_end = -1;
  for (const char* model : {"dfmdem", "thesis"}) {
    const FluidOptions o = with_fines_diameter(fluid_preset(model), pk);
    DfmFluid fluid({pk.box, o, {}});
    fluid.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
    const WallFigures w = measure_wall(fluid, pk.box, pk.coarse_r, BoundaryPressure::top_bottom(1.0, 0.0));
    std::printf("%s %s: %d cells, porosity by volume %.4f (packing %.4f, without the virtual solid %.4f); "
                "%d floored, %d of the %d inlet/outlet cells (%d filled by a grain's own ball)\n",
                GetParam(), model, fluid.mesh().cell_count(), w.mesh_porosity, n, w.mesh_porosity_particles,
                w.floored, w.floored_end, w.end_cells, w.floored_end_by_grains);
    EXPECT_NEAR(w.mesh_porosity_particles, n, 0.005) << model;
    EXPECT_NEAR(w.hull_volume / pk.box.volume(), 1.0, 1e-9) << "the hull of a box is the box";
    EXPECT_EQ(w.floored_end, w.floored_end_by_grains) << model << ": inlet/outlet cells floored by no grain";
    if (grain_floored_end < 0) {
      EXPECT_NEAR(w.mesh_porosity, n, 0.005);  // dfmdem: no virtual solid
      grain_floored_end = w.floored_end;
    } else {
      EXPECT_EQ(w.floored_end, grain_floored_end) << "the thesis' virtual solid floors no inlet/outlet cell";
    }
  }
}

// In a uniform packing the layer along the side walls (one third of a mean
// coarse diameter thick) carries a share of the flux within 1.3x its share of
// the cross-section (the wall's wetted area enters the hydraulic radius of
// the cells along it, Mehta & Hawley 1969).
TEST_P(FluidWall, WallLayerCarriesItsShareOfTheFlux) {
  const auto& pk = fluid_test::shared_packing(GetParam());
  FluidOptions o = with_fines_diameter(fluid_preset("dfmdem"), pk);
  o.scheme = Scheme::Steady;
  o.flow_law = FlowLaw::Darcy;
  DfmFluid fluid({pk.box, o, {}});
  fluid.rebuild(pk.coarse_x, pk.coarse_r, pk.fine_x, pk.fine_r);
  const BoundaryPressure bc = BoundaryPressure::top_bottom(1e3, 0.0);
  fluid.solve(bc, 0.0);
  const WallFigures w = measure_wall(fluid, pk.box, pk.coarse_r, bc);
  std::printf("%s: wall layer %.3g m holds %.1f %% of the volume and carries %.1f %% of the flux (ratio %.3f)\n",
              GetParam(), w.layer, 100 * w.layer_volume_share, 100 * w.layer_flux_share,
              w.layer_flux_share / w.layer_volume_share);
  EXPECT_GT(w.layer_volume_share, 0.05);
  EXPECT_LE(w.layer_flux_share / w.layer_volume_share, 1.3);
  EXPECT_GE(w.layer_flux_share / w.layer_volume_share, 0.5);
}

INSTANTIATE_TEST_SUITE_P(SharedPackings, FluidWall, ::testing::Values("packing-ch3.txt", "packing-large.txt"));
