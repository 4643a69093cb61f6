#include "scenario/run_scenario.hpp"

#include <fmt/format.h>

namespace dfmdem {

RunSpec read_run_keys(Section& s) {
  RunSpec r;
  r.duration = s.number(keys::run_duration);
  r.monitor_interval = s.number(keys::run_monitor_interval, r.duration / 100);
  r.vtk_interval = s.number(keys::run_vtk_interval, r.duration / 10);
  r.layers = static_cast<int>(s.integer(keys::run_layers));
  r.plots = s.boolean(keys::run_plots);
  return r;
}

RunSpec read_run(Section s) {
  const RunSpec r = read_run_keys(s);
  s.finish();
  return r;
}

std::vector<CloudClass> read_cloud(Section root, const std::vector<MaterialSpec>& mats) {
  std::vector<CloudClass> out;
  for (Section s : root.subs(keys::cloud)) {
    CloudClass c;
    c.count = static_cast<std::size_t>(s.integer(keys::cloud_count));
    c.d_min = s.number(keys::cloud_d_min);
    c.d_max = s.number(keys::cloud_d_max);
    if (c.d_max < c.d_min)
      throw ScenarioError(fmt::format("{}: d_max = {} m is below d_min = {} m", s.where(keys::cloud_d_max),
                                      c.d_max, c.d_min));
    c.kind = s.choice(keys::cloud_kind) == "fine" ? Kind::Fine : Kind::Coarse;
    const std::string mat = s.text(keys::cloud_material, mats.front().base.name);
    c.material = material_index(mats, mat, s.where(keys::cloud_material));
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

}  // namespace dfmdem
