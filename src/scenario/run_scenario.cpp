#include "scenario/run_scenario.hpp"

#include <fmt/format.h>

namespace dfmdem {

RunSpec read_run_keys(Section& s) {
  RunSpec r;
  r.duration = s.number("duration", r.duration, "s", 0, 1e6, "simulated time");
  r.monitor_interval =
      s.number("monitor_interval", r.duration / 100, "s", 0, 1e6, "time between time-series rows");
  r.vtk_interval = s.number("vtk_interval", r.duration / 10, "s", 0, 1e6,
                            "time between ParaView snapshots (0: first and last only)");
  r.layers = static_cast<int>(
      s.integer("layers", r.layers, 1, 1000, "number of horizontal layers for the fines shares"));
  r.plots = s.boolean("plots", r.plots, "write PNG plots at the end");
  return r;
}

RunSpec read_run(Section s) {
  const RunSpec r = read_run_keys(s);
  s.finish();
  return r;
}

std::vector<CloudClass> read_cloud(Section root, const std::vector<MaterialSpec>& mats) {
  std::vector<CloudClass> out;
  for (Section s :
       root.subs("cloud", "loose random spheres a DEM run starts from, one [[cloud]] per class")) {
    CloudClass c;
    c.count = static_cast<std::size_t>(s.integer("count", 0, 1, 100000000, "number of spheres"));
    c.d_min = s.number_required("d_min", "m", 1e-9, 10, "smallest diameter");
    c.d_max =
        s.number_required("d_max", "m", 1e-9, 10, "largest diameter (uniform in [d_min, d_max])");
    if (c.d_max < c.d_min)
      throw ScenarioError(fmt::format("{}: d_max = {} m is below d_min = {} m", s.where("d_max"),
                                      c.d_max, c.d_min));
    const std::string kind = s.choice("kind", "coarse", {"coarse", "fine"}, "particle kind");
    c.kind = kind == "fine" ? Kind::Fine : Kind::Coarse;
    const std::string mat = s.text("material", mats.front().base.name, "material name");
    c.material = material_index(mats, mat, s.where("material"));
    s.finish();
    out.push_back(c);
  }
  return out;
}

const char* default_scenario_toml() {
  return R"toml(# dfmdem embedded default (`dfmdem run` with no file): a reduced S2 box
# (SPEC §12: coarse 1.6-1.8 mm, fines 0.26-0.34 mm, the thesis' springs)
# standing on a perforated outlet plate whose 0.8 mm holes let the fines wash
# out and hold the coarse. The specimen is grown to n0 = 0.44, settles in
# still water for 2 ms, then a downward gradient i = 5 drives the flow.
[simulation]
kind = "suffusion"
name = "default-suffusion"
seed = 1
threads = 1

[container]
shape = "box"
size = ["6 mm", "6 mm", "12 mm"]

[[materials]]
name = "coarse"
density = 2650
kn = 4.5e8
kt = 8.0e7
friction = 0.5
restitution = 0.5

[[materials]]
name = "fine"
density = 2650
kn = 8.0e5
kt = 1.8e5
friction = 0.5
restitution = 0.5

[grading]
[[grading.class]]
kind = "coarse"
d_min = "1.6 mm"
d_max = "1.8 mm"
fraction = 0.90
material = "coarse"

[[grading.class]]
kind = "fine"
d_min = "0.26 mm"
d_max = "0.34 mm"
fraction = 0.10
material = "fine"

[specimen]
method = "grow"
porosity = 0.44
wall_material = "coarse"

[plate]
hole = "0.8 mm"
pitch = "1.0 mm"

[dem]
dt = "1e-7 s"
damping = 0.0   # the dashpots (restitution 0.5) dissipate; see docs/user-guide.md

[fluid]
model = "dfmdem"
steps_per_update = 100   # dt_f = 1e-5 s, as in S2
viscosity = "1e-3 Pa s"

[flow]
gradient = 5.0
direction = "downward"
start = "2 ms"

[run]
duration = "20 ms"
monitor_interval = "0.25 ms"
vtk_interval = "2 ms"
layers = 5
layer_numbering = "top-down"
)toml";
}

const char* dem_example_scenario_toml() {
  return R"toml(# A loose bimodal mixture (S2 sizes and materials) settling under gravity
# into a 10 x 10 x 15 mm box: a DEM-only run (kind = "dem").
[simulation]
kind = "dem"
name = "default-settling"
seed = 1
threads = 1  # 1,100 particles: a second thread would not pay for its barriers

[container]
shape = "box"
size = ["10 mm", "10 mm", "15 mm"]
wall_material = "coarse"

[[materials]]
name = "coarse"
density = 2650
kn = 4.5e8
kt = 8.0e7
friction = 0.5
restitution = 0.5

[[materials]]
name = "fine"
density = 2650
kn = 8.0e5
kt = 1.8e5
friction = 0.5
restitution = 0.5

[[cloud]]
count = 100
d_min = "1.6 mm"
d_max = "1.8 mm"
kind = "coarse"
material = "coarse"

[[cloud]]
count = 1000
d_min = "0.26 mm"
d_max = "0.34 mm"
kind = "fine"
material = "fine"

[dem]
dt = "1e-7 s"
# The thesis' 1 % of "optimal" global damping acts like a thick oil on falling
# grains (terminal speeds of mm/s); the dashpots above settle this demo instead.
damping = 0.0

[run]
duration = "0.1 s"
monitor_interval = "0.5 ms"
vtk_interval = "5 ms"
)toml";
}

}  // namespace dfmdem
