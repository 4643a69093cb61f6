#include "sim/checkpoint_dem.hpp"

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace dfmdem {

namespace {

// Version of the "dem" section's layout, stored in its first sub-section
// "dem.format". 1 (no "dem.format"): contact history keyed by ids, lists
// rebuilt on load. 2: the neighbour lists exactly as they were.
constexpr std::uint32_t kDemFormat = 2;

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

WallGeom geom_of_kind(BinaryReader& in, std::uint8_t kind) {
  switch (kind) {
    case 0:
      return PlaneGeom{};
    case 1:
      return CylinderGeom{};
    case 2:
      return PlateGeom{};
    default:
      in.fail(fmt::format("unknown wall type {}", kind));
  }
}

// A whole wall: name, type, material, geometry, motion, last forces.
void save_wall(BinaryWriter& out, const Wall& w) {
  out.str(w.name);
  out.pod(static_cast<std::uint8_t>(w.geom.index()));
  out.pod(w.material);
  save_geom(out, w.geom);
  out.pod(w.velocity);
  out.pod(w.radial_velocity);
  out.pod(w.force);
  out.pod(static_cast<std::uint64_t>(w.contacts));
}

// The rest of a wall after its name, type and material.
void load_wall_state(BinaryReader& in, Wall& w) {
  load_geom(in, w.geom);
  in.pod(w.velocity);
  in.pod(w.radial_velocity);
  in.pod(w.force);
  w.contacts = static_cast<std::size_t>(in.get<std::uint64_t>());
}

}  // namespace

void save_engine(BinaryWriter& out, const DemEngine& e) {
  out.begin_section("dem");

  out.begin_section("dem.format");
  out.pod(kDemFormat);
  out.end_section();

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
  for (const Wall& w : e.walls) save_wall(out, w);
  out.end_section();

  out.begin_section("dem.lists");
  const DemRestartState st = e.restart_state();
  out.pod(st.time);
  out.pod(st.steps);
  out.pod(st.list_builds);
  out.pod(static_cast<std::uint8_t>(st.needs_rebuild));
  out.pod(st.max_disp);
  out.pod(st.list_extra);
  out.vec(st.pairs.start);
  out.vec(st.pairs.j);
  out.vec(st.ft);
  out.vec(st.state);
  out.vec(st.wall_i);
  out.vec(st.wall_w);
  out.vec(st.wall_ft);
  out.vec(st.wall_state);
  out.vec(st.build_ids);
  out.vec(st.r_build);
  out.pod(static_cast<std::uint64_t>(st.walls_build.size()));
  for (const Wall& w : st.walls_build) save_wall(out, w);
  out.end_section();

  out.end_section();
}

void load_engine(BinaryReader& in, DemEngine& e) {
  in.begin_section("dem");

  if (in.peek_section() != "dem.format")
    in.fail(fmt::format(
        "its DEM state has format 1 (written by dfmdem {}), this build reads format {} only "
        "(exact neighbour lists); restart from a checkpoint written by this build",
        in.written_by(), kDemFormat));
  in.begin_section("dem.format");
  const auto format = in.get<std::uint32_t>();
  if (format != kDemFormat)
    in.fail(
        fmt::format("its DEM state has format {} (written by dfmdem {}), this build reads "
                    "format {} only",
                    format, in.written_by(), kDemFormat));
  in.end_section();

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
    load_wall_state(in, w);
  }
  in.end_section();

  in.begin_section("dem.lists");
  DemRestartState st;
  in.pod(st.time);
  in.pod(st.steps);
  in.pod(st.list_builds);
  st.needs_rebuild = in.get<std::uint8_t>() != 0;
  in.pod(st.max_disp);
  in.pod(st.list_extra);
  in.vec(st.pairs.start);
  in.vec(st.pairs.j);
  in.vec(st.ft);
  in.vec(st.state);
  in.vec(st.wall_i);
  in.vec(st.wall_w);
  in.vec(st.wall_ft);
  in.vec(st.wall_state);
  in.vec(st.build_ids);
  in.vec(st.r_build);
  const auto nwb = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < nwb; ++k) {  // a bad count fails on reading past the section
    Wall& w = st.walls_build.emplace_back();
    w.name = in.str();
    w.geom = geom_of_kind(in, in.get<std::uint8_t>());
    in.pod(w.material);
    load_wall_state(in, w);
  }
  in.end_section();
  try {
    e.restore(std::move(st));
  } catch (const std::invalid_argument& err) {
    in.fail(err.what());
  }

  in.end_section();
}

}  // namespace dfmdem
