#include "scenario/scenario_common.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace dfmdem {

SimulationSpec read_simulation(Section s) {
  SimulationSpec sim;
  sim.kind = s.choice("kind", sim.kind, {"dem", "seepage", "suffusion"},
                      "what the run does: DEM only, fluid only (S1), or coupled suffusion");
  sim.name = s.text("name", sim.name, "a label for the run, echoed in summary.json");
  sim.seed = static_cast<std::uint64_t>(
      s.integer("seed", 1, 0, std::int64_t(1) << 62, "random seed; same seed, same specimen"));
  sim.threads = static_cast<int>(s.integer("threads", 1, 1, 256, "OpenMP threads"));
  s.finish();
  return sim;
}

std::vector<Wall> ContainerSpec::walls(std::uint16_t material) const {
  if (shape == Shape::Box) return make_box(lo(), hi(), material);
  return {make_plane("zmin", {0, 0, 0}, {0, 0, 1}, material),
          make_plane("zmax", {0, 0, height}, {0, 0, -1}, material),
          make_cylinder("mantle", {0, 0, 0}, {0, 0, 1}, 0.5 * diameter, material)};
}

ContainerSpec read_container(Section s) {
  ContainerSpec c;
  const std::string shape = s.choice("shape", "box", {"box", "cylinder"}, "container shape");
  if (shape == "box") {
    const auto v =
        s.numbers("size", "m", 0, 1e3, "box edge lengths [Lx, Ly, Lz], box [0, L]", true);
    if (v.size() != 3 || !(v[0] > 0 && v[1] > 0 && v[2] > 0))
      throw ScenarioError(fmt::format(
          "{}: needs three lengths > 0, e.g. [\"10 mm\", \"10 mm\", \"20 mm\"]", s.where("size")));
    c.size = {v[0], v[1], v[2]};
  } else {
    c.shape = ContainerSpec::Shape::Cylinder;
    c.diameter = s.number_required("diameter", "m", 1e-6, 1e3,
                                   "cylinder inner diameter (axis z through x = y = 0)");
    c.height = s.number_required("height", "m", 1e-6, 1e3, "cylinder height, from z = 0");
  }
  c.wall_material = s.text("wall_material", "",
                           "material of the container walls (default: the first [[materials]])");
  s.finish();
  return c;
}

Material MaterialSpec::resolve(double diameter) const {
  Material m = base;
  if (young) {
    const Stiffness k = stiffness_from_modulus(*young, *poisson, diameter);
    m.kn = k.kn;
    m.kt = k.kt;
  }
  return m;
}

std::vector<MaterialSpec> read_materials(Section root) {
  std::vector<MaterialSpec> out;
  for (Section s : root.subs("materials", "one [[materials]] table per material")) {
    MaterialSpec ms;
    Material& m = ms.base;
    m.name = s.text("name", fmt::format("material{}", out.size()),
                    "name that grading classes and walls refer to");
    m.density = s.number("density", 2650, "kg/m^3", 1, 1e5, "solid density rho_s");
    const bool modulus = s.has("young") || s.has("poisson");
    if (modulus) {
      ms.young = s.number_required("young", "Pa", 1, 1e13,
                                   "Young's modulus E (stiffness from modulus, SPEC §3.4)");
      ms.poisson = s.number_required("poisson", "-", 0, 0.2 - 1e-12,
                                     "Poisson's ratio nu; the lattice relations need nu < 0.2");
      if (s.has("kn") || s.has("kt"))
        throw ScenarioError(
            fmt::format("{}: give either kn/kt or young/poisson, not both", s.where("kn")));
    } else {
      m.kn = s.number("kn", 1e6, "N/m", 1e-3, 1e15,
                      "normal stiffness of one particle (series rule between two)");
      m.kt = s.number("kt", 0.5 * m.kn, "N/m", 0, 1e15, "tangential stiffness of one particle (default: kn / 2)");
    }
    m.friction = s.number("friction", 0.5, "-", 0, 10, "Coulomb friction coefficient mu");
    m.restitution = s.number("restitution", 1.0, "-", 1e-6, 1,
                             "restitution coefficient of the normal dashpot (1: none)");
    m.cohesion_fs0 =
        s.number("cohesion", 0, "N", 0, 1e9, "bond shear strength F_s0 (0: cohesionless)");
    m.bond_break_xb = s.number("bond_break", 0, "m", 0, 1, "tensile break distance X_b of a bond");
    s.finish();
    for (const auto& o : out)
      if (o.base.name == m.name)
        throw ScenarioError(
            fmt::format("{}: material name '{}' used twice", s.where("name"), m.name));
    out.push_back(ms);
  }
  if (out.empty()) out.push_back(MaterialSpec{});  // the default material
  return out;
}

std::uint16_t material_index(const std::vector<MaterialSpec>& mats, const std::string& name,
                             const std::string& where) {
  std::string known;
  for (std::size_t k = 0; k < mats.size(); ++k) {
    if (mats[k].base.name == name) return static_cast<std::uint16_t>(k);
    known += (known.empty() ? "" : ", ") + mats[k].base.name;
  }
  throw ScenarioError(fmt::format("{}: unknown material '{}' (defined: {})", where, name, known));
}

DemSettings read_dem_settings(Section s, int threads) {
  DemSettings d;
  d.threads = threads;
  if (s.is_text("dt") &&
      s.text("dt", "auto", "time step in s, or \"auto\" (0.1 x the stability limit)") == "auto") {
    d.dt = 0;
  } else {
    d.dt = s.number("dt", 0, "s", 0, 1, "time step in s, or \"auto\" (0.1 x the stability limit)");
  }
  d.damping_fraction =
      s.number("damping", 0.01, "-", 0, 10,
               "global viscous damping as a fraction of optimal damping (SPEC §3.5)");
  d.skin = s.number("skin", 0, "m", 0, 1, "Verlet distance; 0: 20 % of the smallest radius");
  const auto g = s.numbers("gravity", "m/s^2", -1e4, 1e4, "gravity vector [gx, gy, gz]");
  if (!g.empty()) {
    if (g.size() != 3)
      throw ScenarioError(fmt::format("{}: needs three components", s.where("gravity")));
    d.gravity = {g[0], g[1], g[2]};
  }
  d.sort_every = static_cast<int>(s.integer(
      "sort_every", 8, 0, 1000000, "spatial re-sort every N neighbour-list builds (0: never)"));
  s.finish();
  return d;
}

}  // namespace dfmdem
