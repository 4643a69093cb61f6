#include "sim/checkpoint_dem.hpp"

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "io/archive.hpp"

namespace dfmdem {

namespace {

// Version of the "dem" section's layout, stored in its first sub-section
// "dem.format". 1 (no "dem.format"): contact history keyed by ids, lists
// rebuilt on load. 2: the neighbour lists exactly as they were.
constexpr std::uint32_t kDemFormat = 4;  // 3: walls carry their normal force (servo walls); 4: wall contact features

const char* geom_name(std::size_t index) {
  static const char* kNames[] = {"plane", "cylinder", "plate"};
  static_assert(std::variant_size_v<WallGeom> == 3, "name the new wall type here");
  return index < 3 ? kNames[index] : "?";
}

// The checkpointed fields of each structure, one visitor for the writer and
// the reader (io/archive.hpp). S is the structure or its const.

template <class Ar, class S>
  requires state_of<S, DemSettings>
void fields(Ar& ar, S& s) {
  ar.pod(s.dt);
  ar.pod(s.gravity);
  ar.pod(s.skin);
  int threads = s.threads;  // recorded; a restart keeps the caller's (load_engine)
  ar.i32(threads);
  ar.pod(s.damping_fraction);
  ar.pod(s.model_volume);
  ar.i32(s.sort_every);
}

template <class Ar, class S>
  requires state_of<S, ParticleStore>
void fields(Ar& ar, S& P) {
  ar.vec(P.x);
  ar.vec(P.v);
  ar.vec(P.w);
  ar.vec(P.f);
  ar.vec(P.t);
  ar.vec(P.f_ext);
  ar.vec(P.r);
  ar.vec(P.m);
  ar.vec(P.inv_m);
  ar.vec(P.inv_I);
  ar.vec(P.eta);
  ar.vec(P.mat);
  ar.vec(P.kind);
  ar.vec(P.flags);
  ar.vec(P.id);
  ar.flag(P.external_forces_active);
  std::int64_t next_id = P.next_id();
  std::uint64_t permutations = P.permutation_count();
  ar.pod(next_id);
  ar.pod(permutations);
  if constexpr (Ar::loading) {
    try {
      P.restore_index(next_id, permutations);
    } catch (const std::invalid_argument& err) {
      ar.fail(err.what());
    }
  }
}

template <class Ar, class S>
  requires state_of<S, PlaneGeom>
void fields(Ar& ar, S& p) {
  ar.pod(p.point);
  ar.pod(p.normal);
}

template <class Ar, class S>
  requires state_of<S, CylinderGeom>
void fields(Ar& ar, S& c) {
  ar.pod(c.axis_point);
  ar.pod(c.axis);
  ar.pod(c.radius);
}

template <class Ar, class S>
  requires state_of<S, PlateGeom>
void fields(Ar& ar, S& q) {
  ar.pod(q.point);
  ar.pod(q.normal);
  ar.pod(q.e1);
  ar.pod(q.e2);
  ar.pod(q.hole);
  ar.pod(q.pitch);
}

WallGeom geom_of_kind(LoadArchive& ar, std::uint8_t kind) {
  switch (kind) {
    case 0:
      return PlaneGeom{};
    case 1:
      return CylinderGeom{};
    case 2:
      return PlateGeom{};
    default:
      ar.fail(fmt::format("unknown wall type {}", kind));
  }
}

// What names a wall: name, geometry type, material (loading: a geometry of
// that type is made).
template <class Ar, class S>
  requires state_of<S, Wall>
void identity(Ar& ar, S& w) {
  ar.str(w.name);
  auto kind = static_cast<std::uint8_t>(w.geom.index());
  ar.pod(kind);
  if constexpr (Ar::loading) w.geom = geom_of_kind(ar, kind);
  ar.pod(w.material);
}

// The rest of a wall: geometry, motion, last forces.
template <class Ar, class S>
  requires state_of<S, Wall>
void motion(Ar& ar, S& w) {
  std::visit([&ar](auto& g) { fields(ar, g); }, w.geom);
  ar.pod(w.velocity);
  ar.pod(w.radial_velocity);
  ar.pod(w.force);
  ar.u64(w.contacts);
  ar.pod(w.normal_force);
  ar.pod(w.stiffness);
}

// A list of whole walls (loading: replaces the list).
template <class Ar, class V>
  requires state_of<V, std::vector<Wall>>
void wall_list(Ar& ar, V& walls) {
  ar.items(walls, [&ar](auto& w) {
    identity(ar, w);
    motion(ar, w);
  });
}

template <class Ar, class S>
  requires state_of<S, DemRestartState>
void fields(Ar& ar, S& st) {
  ar.pod(st.time);
  ar.pod(st.steps);
  ar.pod(st.list_builds);
  ar.flag(st.needs_rebuild);
  ar.pod(st.max_disp);
  ar.pod(st.list_extra);
  ar.vec(st.pairs.start);
  ar.vec(st.pairs.j);
  ar.vec(st.ft);
  ar.vec(st.state);
  ar.vec(st.wall_i);
  ar.vec(st.wall_w);
  ar.vec(st.wall_f);
  ar.vec(st.wall_ft);
  ar.vec(st.wall_state);
  ar.vec(st.build_ids);
  ar.vec(st.r_build);
  wall_list(ar, st.walls_build);
}

// Every entry of the contact table, row by row.
std::vector<ContactParams> table_entries(const ContactTable& table) {
  std::vector<ContactParams> params;
  for (std::size_t a = 0; a < table.materials(); ++a)
    for (std::size_t b = 0; b < table.materials(); ++b)
      params.push_back(table(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b)));
  return params;
}

void check_table(LoadArchive& ar, const ContactTable& table, const std::vector<ContactParams>& params) {
  const std::size_t nm = table.materials();
  if (params.size() != nm * nm)
    ar.fail(fmt::format("the checkpoint has {} contact-table entries, this engine {} ({} materials)", params.size(),
                        nm * nm, nm));
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b) {
      const ContactParams& here = table(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b));
      if (std::memcmp(&here, &params[a * nm + b], sizeof here) != 0)
        ar.fail(fmt::format("contact parameters of materials {} and {} differ from the checkpoint's", a, b));
    }
}

// The engine's walls as the checkpoint names them (same number, and for each
// a wall of the same name, type and material), then their motion, in the
// checkpoint's order: the wall contacts are booked by wall index, and a
// specimen's engine may list its walls in another order than the
// container's (S4: the rest stage appends its platen after the plate and
// the mantle, so an engine configured from the scenario alone, as a restart
// or a cached specimen configures it, had them in another order and was
// refused: "wall 'mantle' ... in the checkpoint, 'zmax' ... in this engine").
void load_walls(LoadArchive& ar, std::vector<Wall>& walls) {
  const auto nw = ar.reader().get<std::uint64_t>();
  if (nw != walls.size()) ar.fail(fmt::format("the checkpoint has {} walls, this engine {}", nw, walls.size()));
  const auto describe = [](const Wall& w) {
    return fmt::format("'{}' ({}, material {})", w.name, geom_name(w.geom.index()), w.material);
  };
  std::vector<Wall> ordered;
  ordered.reserve(walls.size());
  std::vector<bool> taken(walls.size(), false);
  for (std::uint64_t n = 0; n < nw; ++n) {
    Wall k;
    identity(ar, k);
    std::size_t j = 0;
    while (j < walls.size() && (taken[j] || k.name != walls[j].name || k.geom.index() != walls[j].geom.index() ||
                                k.material != walls[j].material))
      ++j;
    if (j == walls.size()) {
      std::string here;
      for (const Wall& w : walls) here += (here.empty() ? "" : ", ") + describe(w);
      ar.fail(fmt::format("wall {} in the checkpoint has no match in this engine, whose walls are {}", describe(k),
                          here));
    }
    taken[j] = true;
    Wall w = walls[j];
    motion(ar, w);
    ordered.push_back(std::move(w));
  }
  walls = std::move(ordered);
}

}  // namespace

void save_engine(BinaryWriter& out, const DemEngine& e) {
  SaveArchive ar(out);
  ar.begin("dem");
  ar.begin("dem.format");
  ar.pod(kDemFormat);
  ar.end();
  ar.begin("dem.settings");
  fields(ar, e.settings);
  ar.vec(table_entries(e.contact_table()));
  ar.end();
  ar.begin("dem.particles");
  fields(ar, e.particles);
  ar.end();
  ar.begin("dem.walls");
  wall_list(ar, e.walls);
  ar.end();
  ar.begin("dem.lists");
  const DemRestartState st = e.restart_state();
  fields(ar, st);
  ar.end();
  ar.end();
}

void load_engine(BinaryReader& in, DemEngine& e) {
  LoadArchive ar(in);
  ar.begin("dem");
  if (in.peek_section() != "dem.format")
    in.fail(fmt::format(
        "its DEM state has format 1 (written by dfmdem {}), this build reads format {} only "
        "(exact neighbour lists); restart from a checkpoint written by this build",
        in.written_by(), kDemFormat));
  ar.begin("dem.format");
  const auto format = in.get<std::uint32_t>();
  if (format != kDemFormat)
    in.fail(fmt::format("its DEM state has format {} (written by dfmdem {}), this build reads format {} only", format,
                        in.written_by(), kDemFormat));
  ar.end();

  ar.begin("dem.settings");
  fields(ar, e.settings);
  std::vector<ContactParams> params;
  ar.vec(params);
  ar.end();

  ar.begin("dem.particles");
  fields(ar, e.particles);
  ar.end();
  if (!e.prepared()) {
    const std::vector<double> eta = e.particles.eta;  // prepare() recomputes damping
    try {
      e.prepare();  // checks the particles against the materials (a damaged file: named as such)
    } catch (const std::invalid_argument& err) {
      in.fail(err.what());
    }
    e.particles.eta = eta;
  }
  check_table(ar, e.contact_table(), params);

  ar.begin("dem.walls");
  load_walls(ar, e.walls);
  ar.end();

  ar.begin("dem.lists");
  DemRestartState st;
  fields(ar, st);
  ar.end();
  try {
    e.restore(std::move(st));
  } catch (const std::invalid_argument& err) {
    in.fail(err.what());
  }
  ar.end();
}

}  // namespace dfmdem
