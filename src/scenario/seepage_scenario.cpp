#include "scenario/seepage_scenario.hpp"

#include "scenario/scenario_reader.hpp"

namespace dfmdem {

SeepageScenario read_seepage_scenario(const std::string& path) {
  ScenarioReader reader = ScenarioReader::from_file(path);
  return read_seepage_scenario(reader);
}

SeepageScenario read_seepage_scenario(ScenarioReader& reader) {
  Section root = reader.root();
  SeepageScenario s;
  fluid::SeepageSpec& sp = s.spec;
  {
    Section sim = root.sub("simulation");
    sim.choice("kind", "seepage", {"seepage"}, "simulation kind");
    s.name = sim.text("name", "seepage", "run name");
    sim.finish();
  }
  {
    Section f = root.sub("fluid");
    s.model = f.choice("model", "dfmdem", {"dfmdem", "thesis"}, "fluid model preset (SPEC 5.3)");
    const fluid::FluidOptions preset = fluid::fluid_preset(s.model);
    const std::string def_scheme = preset.scheme == fluid::Scheme::Explicit ? "explicit" : "implicit";
    const std::string scheme = f.choice("scheme", def_scheme, {"implicit", "explicit", "steady"}, "time scheme");
    sp.scheme = scheme == "implicit" ? fluid::Scheme::Implicit
                : scheme == "explicit" ? fluid::Scheme::Explicit
                                       : fluid::Scheme::Steady;
    sp.dt = f.number("dt", 1e-8, "s", 1e-15, 1.0, "fluid time step");
    sp.column.viscosity = f.number("viscosity", 1.01e-3, "Pa s", 1e-6, 1e3, "dynamic viscosity mu_f");
    sp.compressibility = f.number("compressibility", fluid::kWaterCompressibility, "-", 1e-15, 1e-3,
                                  "fluid compressibility beta [1/Pa] (default: water, 4.615e-7 / 999.75)");
    f.finish();
  }
  bool mesh3d = false;
  {
    Section c = root.sub("column");
    mesh3d = c.choice("mesh", "1d", {"1d", "3d"}, "1d: column of cells; 3d: tetrahedral mesh of the column") == "3d";
    sp.mesh_3d = mesh3d;
    sp.column.length = c.number("length", 1.0, "m", 1e-6, 1e3, "column length L");
    sp.column.dx = c.number("dx", 0.01, "m", 1e-6, sp.column.length, "cell size along the column");
    sp.column.porosity = c.number("porosity", 0.2, "-", 1e-3, 1.0, "porosity phi");
    sp.column.permeability = c.number("permeability", 1e-10, "m^2", 1e-25, 1.0, "intrinsic permeability K");
    sp.column.width = c.number("width", 0.02, "m", 1e-6, 10.0, "3d: side of the square cross-section");
    sp.column.lattice_xy = static_cast<int>(c.integer("lattice_xy", 3, 2, 50, "3d: lattice points per side"));
    sp.column.jitter = c.number("jitter", 0.1, "-", 0.0, 0.3, "3d: lattice jitter, fraction of the spacing");
    c.finish();
  }
  {
    Section l = root.sub("loading");
    sp.p_top = l.number("p_top", 1e5, "Pa", -1e9, 1e9, "pressure at the top from t = 0");
    sp.p_bottom = l.number("p_bottom", 0.0, "Pa", -1e9, 1e9, "pressure at the bottom outlet");
    sp.bottom_impermeable =
        l.choice("bottom", "outlet", {"outlet", "impermeable"}, "bottom surface: outlet at p_bottom or impermeable") ==
        "impermeable";
    sp.p_initial = l.number("p_initial", 0.0, "Pa", -1e9, 1e9, "initial pressure inside");
    l.finish();
  }
  {
    Section o = root.sub("output");
    const auto times = o.numbers("times", "s", 0.0, 1e6, "profile output times (ascending)");
    if (!times.empty()) sp.output_times = times;
    for (std::size_t i = 1; i < sp.output_times.size(); ++i) {
      if (sp.output_times[i] < sp.output_times[i - 1]) {
        throw ScenarioError(o.where("times") + ": must be ascending");
      }
    }
    o.finish();
  }
  root.finish();
  return s;
}

}  // namespace dfmdem
