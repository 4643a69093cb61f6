#include "io/checkpoint_dem.hpp"

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>

namespace dfmdem {

namespace {

const char* geom_name(std::size_t index) {
  static const char* kNames[] = {"plane", "cylinder", "plate"};
  static_assert(std::variant_size_v<WallGeom> == 3, "name the new wall type here");
  return index < 3 ? kNames[index] : "?";
}

void save_geom(BinaryWriter& out, const WallGeom& g) {
  if (const auto* p = std::get_if<PlaneGeom>(&g)) {
    out.pod(p->point);
    out.pod(p->normal);
  } else if (const auto* c = std::get_if<CylinderGeom>(&g)) {
    out.pod(c->axis_point);
    out.pod(c->axis);
    out.pod(c->radius);
  } else if (const auto* q = std::get_if<PlateGeom>(&g)) {
    out.pod(q->point);
    out.pod(q->normal);
    out.pod(q->e1);
    out.pod(q->e2);
    out.pod(q->hole);
    out.pod(q->pitch);
  }
}

void load_geom(BinaryReader& in, WallGeom& g) {
  if (auto* p = std::get_if<PlaneGeom>(&g)) {
    in.pod(p->point);
    in.pod(p->normal);
  } else if (auto* c = std::get_if<CylinderGeom>(&g)) {
    in.pod(c->axis_point);
    in.pod(c->axis);
    in.pod(c->radius);
  } else if (auto* q = std::get_if<PlateGeom>(&g)) {
    in.pod(q->point);
    in.pod(q->normal);
    in.pod(q->e1);
    in.pod(q->e2);
    in.pod(q->hole);
    in.pod(q->pitch);
  }
}

void save_history(BinaryWriter& out, const std::vector<ContactHistory>& h) {
  std::vector<std::int64_t> id(h.size()), other(h.size());
  std::vector<Vec3> ft(h.size());
  std::vector<std::uint8_t> state(h.size());
  for (std::size_t k = 0; k < h.size(); ++k) {
    id[k] = h[k].id;
    other[k] = h[k].other;
    ft[k] = h[k].ft;
    state[k] = h[k].state;
  }
  out.vec(id);
  out.vec(other);
  out.vec(ft);
  out.vec(state);
}

std::vector<ContactHistory> load_history(BinaryReader& in) {
  const auto id = in.vec<std::int64_t>();
  const auto other = in.vec<std::int64_t>();
  const auto ft = in.vec<Vec3>();
  const auto state = in.vec<std::uint8_t>();
  if (other.size() != id.size() || ft.size() != id.size() || state.size() != id.size())
    in.fail("contact history arrays of unequal length");
  std::vector<ContactHistory> h(id.size());
  for (std::size_t k = 0; k < h.size(); ++k) h[k] = {id[k], other[k], ft[k], state[k]};
  return h;
}

}  // namespace

void save_engine(BinaryWriter& out, const DemEngine& e) {
  out.begin_section("dem");

  out.begin_section("dem.settings");
  const DemSettings& s = e.settings;
  out.pod(s.dt);
  out.pod(s.gravity);
  out.pod(s.skin);
  out.pod(static_cast<std::int32_t>(s.threads));
  out.pod(s.damping_fraction);
  out.pod(s.model_volume);
  out.pod(static_cast<std::int32_t>(s.sort_every));
  const ContactTable& table = e.contact_table();
  std::vector<ContactParams> params;
  for (std::size_t a = 0; a < table.materials(); ++a)
    for (std::size_t b = 0; b < table.materials(); ++b)
      params.push_back(table(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b)));
  out.vec(params);
  out.end_section();

  out.begin_section("dem.particles");
  const ParticleStore& P = e.particles;
  out.vec(P.x);
  out.vec(P.v);
  out.vec(P.w);
  out.vec(P.f);
  out.vec(P.t);
  out.vec(P.f_ext);
  out.vec(P.r);
  out.vec(P.m);
  out.vec(P.inv_m);
  out.vec(P.inv_I);
  out.vec(P.eta);
  out.vec(P.mat);
  out.vec(P.kind);
  out.vec(P.flags);
  out.vec(P.id);
  out.pod(static_cast<std::uint8_t>(P.external_forces_active));
  out.pod(P.next_id());
  out.pod(P.permutation_count());
  out.end_section();

  out.begin_section("dem.walls");
  out.pod(static_cast<std::uint64_t>(e.walls.size()));
  for (const Wall& w : e.walls) {
    out.str(w.name);
    out.pod(static_cast<std::uint8_t>(w.geom.index()));
    out.pod(w.material);
    save_geom(out, w.geom);
    out.pod(w.velocity);
    out.pod(w.radial_velocity);
    out.pod(w.force);
    out.pod(static_cast<std::uint64_t>(w.contacts));
  }
  out.end_section();

  out.begin_section("dem.history");
  out.pod(e.time());
  out.pod(e.steps());
  out.pod(e.list_builds());
  save_history(out, e.pair_history());
  save_history(out, e.wall_history());
  out.end_section();

  out.end_section();
}

void load_engine(BinaryReader& in, DemEngine& e) {
  in.begin_section("dem");

  in.begin_section("dem.settings");
  DemSettings& s = e.settings;
  in.pod(s.dt);
  in.pod(s.gravity);
  in.pod(s.skin);
  in.get<std::int32_t>();  // threads: the caller's
  in.pod(s.damping_fraction);
  in.pod(s.model_volume);
  s.sort_every = in.get<std::int32_t>();
  const auto params = in.vec<ContactParams>();
  in.end_section();

  in.begin_section("dem.particles");
  ParticleStore& P = e.particles;
  in.vec(P.x);
  in.vec(P.v);
  in.vec(P.w);
  in.vec(P.f);
  in.vec(P.t);
  in.vec(P.f_ext);
  in.vec(P.r);
  in.vec(P.m);
  in.vec(P.inv_m);
  in.vec(P.inv_I);
  in.vec(P.eta);
  in.vec(P.mat);
  in.vec(P.kind);
  in.vec(P.flags);
  in.vec(P.id);
  P.external_forces_active = in.get<std::uint8_t>() != 0;
  const auto next_id = in.get<std::int64_t>();
  const auto permutations = in.get<std::uint64_t>();
  try {
    P.restore_index(next_id, permutations);
  } catch (const std::invalid_argument& err) {
    in.fail(err.what());
  }
  in.end_section();

  if (!e.prepared()) {
    const std::vector<double> eta = P.eta;  // prepare() recomputes damping
    e.prepare();
    P.eta = eta;
  }
  const ContactTable& table = e.contact_table();
  const std::size_t nm = table.materials();
  if (params.size() != nm * nm)
    in.fail(
        fmt::format("the checkpoint has {} contact-table entries, this engine {} ({} materials)",
                    params.size(), nm * nm, nm));
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b) {
      const ContactParams& here =
          table(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b));
      if (std::memcmp(&here, &params[a * nm + b], sizeof here) != 0)
        in.fail(fmt::format(
            "contact parameters of materials {} and {} differ from the checkpoint's", a, b));
    }

  in.begin_section("dem.walls");
  const auto nw = in.get<std::uint64_t>();
  if (nw != e.walls.size())
    in.fail(fmt::format("the checkpoint has {} walls, this engine {}", nw, e.walls.size()));
  for (Wall& w : e.walls) {
    const std::string name = in.str();
    const auto kind = in.get<std::uint8_t>();
    const auto material = in.get<std::uint16_t>();
    if (name != w.name || kind != w.geom.index() || material != w.material)
      in.fail(fmt::format(
          "wall '{}' ({}, material {}) in the checkpoint, '{}' ({}, material {}) "
          "in this engine",
          name, geom_name(kind), material, w.name, geom_name(w.geom.index()), w.material));
    load_geom(in, w.geom);
    in.pod(w.velocity);
    in.pod(w.radial_velocity);
    in.pod(w.force);
    w.contacts = static_cast<std::size_t>(in.get<std::uint64_t>());
  }
  in.end_section();

  in.begin_section("dem.history");
  const auto time = in.get<double>();
  const auto steps = in.get<std::uint64_t>();
  const auto builds = in.get<std::uint64_t>();
  const auto pair_h = load_history(in);
  const auto wall_h = load_history(in);
  try {
    e.restore(time, steps, builds, pair_h, wall_h);
  } catch (const std::invalid_argument& err) {
    in.fail(err.what());
  }
  in.end_section();

  in.end_section();
}

}  // namespace dfmdem
