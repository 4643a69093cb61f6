#include "scenario/scenario_common.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace dfmdem {

SimulationSpec read_simulation(Section s) {
  SimulationSpec sim;
  sim.kind = s.choice(keys::simulation_kind);
  sim.name = s.text(keys::simulation_name);
  sim.seed = static_cast<std::uint64_t>(s.integer(keys::simulation_seed));
  sim.threads = static_cast<int>(s.integer(keys::simulation_threads));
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
  if (s.choice(keys::container_shape) == "box") {
    const auto v = s.numbers(keys::container_size);
    if (v.size() != 3 || !(v[0] > 0 && v[1] > 0 && v[2] > 0))
      throw ScenarioError(fmt::format("{}: needs three lengths > 0, e.g. [\"10 mm\", \"10 mm\", \"20 mm\"]",
                                      s.where(keys::container_size)));
    c.size = {v[0], v[1], v[2]};
  } else {
    c.shape = ContainerSpec::Shape::Cylinder;
    c.diameter = s.number(keys::container_diameter);
    c.height = s.number(keys::container_height);
  }
  c.wall_material = s.text(keys::container_wall_material);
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
  for (Section s : root.subs(keys::materials)) {
    MaterialSpec ms;
    Material& m = ms.base;
    m.name = s.text(keys::material_name, fmt::format("material{}", out.size()));
    m.density = s.number(keys::material_density);
    if (s.has(keys::material_young) || s.has(keys::material_poisson)) {
      ms.young = s.number(keys::material_young);
      ms.poisson = s.number(keys::material_poisson);
      if (s.has(keys::material_kn) || s.has(keys::material_kt))
        throw ScenarioError(
            fmt::format("{}: give either kn/kt or young/poisson, not both", s.where(keys::material_kn)));
    } else {
      m.kn = s.number(keys::material_kn);
      m.kt = s.number(keys::material_kt, 0.5 * m.kn);
    }
    m.friction = s.number(keys::material_friction);
    m.restitution = s.number(keys::material_restitution);
    m.cohesion_fs0 = s.number(keys::material_cohesion);
    m.bond_break_xb = s.number(keys::material_bond_break);
    s.finish();
    for (const auto& o : out)
      if (o.base.name == m.name)
        throw ScenarioError(
            fmt::format("{}: material name '{}' used twice", s.where(keys::material_name), m.name));
    out.push_back(ms);
  }
  if (out.empty()) out.push_back(MaterialSpec{});  // the default material ("default", keys.cpp says so)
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

DemSettings read_dem_settings(Section s, int threads, bool coupled) {
  DemSettings d;
  d.threads = threads;
  d.dt = s.number_or_word(keys::dem_dt).value_or(0.0);  // 0: "auto"
  d.damping_fraction = s.number(keys::dem_damping);
  d.damping_on_contacts = s.choice_index(keys::dem_damping_form, coupled ? 1 : 0) == 1;
  d.skin = s.number(keys::dem_skin);
  const auto g = s.numbers(keys::dem_gravity);
  if (g.size() != 3) throw ScenarioError(fmt::format("{}: needs three components", s.where(keys::dem_gravity)));
  d.gravity = {g[0], g[1], g[2]};
  d.sort_every = static_cast<int>(s.integer(keys::dem_sort_every));
  s.finish();
  return d;
}

}  // namespace dfmdem
