#include "scenario/seepage_scenario.hpp"

#include <fmt/format.h>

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
    sim.choice(keys::seepage_kind);
    s.name = sim.text(keys::seepage_name);
    sim.finish();
  }
  {
    Section f = root.sub("fluid");
    s.model = f.choice(keys::seepage_model);
    const fluid::FluidOptions preset = fluid::fluid_preset(s.model);
    sp.scheme = static_cast<fluid::Scheme>(  // choices in the enum's order (keys.cpp)
        f.choice_index(keys::seepage_scheme, static_cast<std::size_t>(preset.scheme)));
    sp.dt = f.number(keys::seepage_dt);
    sp.column.viscosity = f.number(keys::seepage_viscosity);
    sp.compressibility = f.number(keys::seepage_compressibility);
    f.finish();
  }
  {
    Section c = root.sub("column");
    sp.mesh_3d = c.choice(keys::column_mesh) == "3d";
    sp.column.length = c.number(keys::column_length);
    sp.column.dx = c.number(keys::column_dx);
    if (sp.column.dx > sp.column.length)
      throw ScenarioError(fmt::format("{}: value {} is outside the allowed range [{}, length = {}] m",
                                      c.where(keys::column_dx), sp.column.dx, keys::column_dx.min,
                                      sp.column.length));
    sp.column.porosity = c.number(keys::column_porosity);
    sp.column.permeability = c.number(keys::column_permeability);
    sp.column.width = c.number(keys::column_width);
    sp.column.lattice_xy = static_cast<int>(c.integer(keys::column_lattice_xy));
    sp.column.jitter = c.number(keys::column_jitter);
    c.finish();
  }
  {
    Section l = root.sub("loading");
    sp.p_top = l.number(keys::loading_p_top);
    sp.p_bottom = l.number(keys::loading_p_bottom);
    sp.bottom_impermeable = l.choice(keys::loading_bottom) == "impermeable";
    sp.p_initial = l.number(keys::loading_p_initial);
    l.finish();
  }
  {
    Section o = root.sub("output");
    sp.output_times = o.numbers(keys::output_times);
    for (std::size_t i = 1; i < sp.output_times.size(); ++i) {
      if (sp.output_times[i] < sp.output_times[i - 1]) {
        throw ScenarioError(o.where(keys::output_times) + ": must be ascending");
      }
    }
    o.finish();
  }
  root.finish();
  return s;
}

}  // namespace dfmdem
