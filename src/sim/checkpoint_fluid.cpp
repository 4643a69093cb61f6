#include "sim/checkpoint_fluid.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "io/archive.hpp"

namespace dfmdem {

namespace {

template <class Ar, class S>
  requires state_of<S, fluid::Container>
void fields(Ar& ar, S& c) {
  ar.pod(c.shape);
  ar.pod(c.lo);
  ar.pod(c.hi);
  ar.pod(c.axis_xy);
  ar.pod(c.radius);
}

bool same(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

void check_container(LoadArchive& ar, const fluid::Container& c) {
  fluid::Container k;
  fields(ar, k);
  if (k.shape != c.shape || !same(k.lo, c.lo) || !same(k.hi, c.hi) || !same(k.axis_xy, c.axis_xy) ||
      k.radius != c.radius)
    ar.fail(
        fmt::format("fluid container differs: checkpoint [{}, {}, {}]..[{}, {}, {}], this "
                    "model [{}, {}, {}]..[{}, {}, {}]",
                    k.lo.x, k.lo.y, k.lo.z, k.hi.x, k.hi.y, k.hi.z, c.lo.x, c.lo.y, c.lo.z, c.hi.x,
                    c.hi.y, c.hi.z));
}

// Layout of section "fluid" (a u32 first; format 1, before the solver state,
// began with the container's u8 shape 0 or 1). Format 3 adds the kept cell
// order, its counter and the solver's last direct balance; format 2 is read
// as "fresh order, no direct solve yet", which is what it meant. Format 4
// adds the solver's order of the unknowns (METIS or carried over rebuilds)
// and what steers the next one; 2 and 3 are read as "the factorization's
// own order", which is what they had. Format 5 adds the conductances of the
// last solve of a Forchheimer network (empty for Darcy; earlier formats are
// Darcy-only). Writers use kFluidFormat; the visitors below take the
// format, so a field of a later format is left at its default when reading
// an older file.
constexpr std::uint32_t kFluidFormat = 5;

// The pressure solver's state; `pattern_is_network` (DfmState's) is stored
// among its fields.
template <class Ar, class S, class B>
  requires state_of<S, fluid::SolverState> && state_of<B, bool>
void fields(Ar& ar, S& s, B& pattern_is_network, std::uint32_t format) {
  constexpr auto kLastBackend = fluid::LinearBackend::ConjugateGradient;
  ar.template enumerated<std::int32_t>(s.requested, kLastBackend, "linear backend");
  ar.template enumerated<std::int32_t>(s.backend, kLastBackend, "linear backend");
  ar.pod(s.cg_tolerance);
  ar.i32(s.stale_factor_iterations);
  ar.i32(s.cells);
  ar.flag(pattern_is_network);
  ar.vec(s.face_a);
  ar.vec(s.face_b);
  ar.flag(s.have_factor);
  ar.vec(s.factored);
  ar.flag(s.refactor_next);
  ar.i32(s.analyses);
  ar.i32(s.factorizations);
  if (format >= 3) ar.pod(s.direct_balance);
  if (format >= 4) {
    ar.vec(s.order);
    ar.template enumerated<std::uint8_t>(s.order_origin, fluid::OrderOrigin::Carried, "order origin");
    ar.flag(s.had_pattern);
    ar.pod(s.metis_fill);
    ar.vec(s.carry_key);
  } else if constexpr (Ar::loading) {
    s.had_pattern = s.cells >= 0;
  }
}

template <class Ar, class S>
  requires state_of<S, fluid::DfmState>
void fields(Ar& ar, S& s, std::uint32_t format) {
  ar.vec(s.rebuild_vx);
  ar.vec(s.rebuild_vr);
  ar.vec(s.rebuild_fx);
  ar.vec(s.rebuild_fr);
  ar.flag(s.moved);
  ar.vec(s.move_vx);
  ar.vec(s.move_fx);
  ar.vec(s.move_fr);
  ar.vec(s.move_hints);
  ar.vec(s.fine_cells);
  ar.i32(s.cells);
  ar.vec(s.p);
  ar.vec(s.vp_previous);
  ar.vec(s.vc_previous);
  ar.pod(s.transfer);
  if (format >= 3) {
    ar.vec(s.kept_cells);
    ar.vec(s.kept_neighbour);
    ar.vec(s.kept_hints);
    ar.i32(s.rebuilds_kept);
  }
  if (format >= 5) {
    ar.vec(s.g_solved);
    ar.vec(s.bg_solved);
  }
  ar.begin("fluid.solver");
  fields(ar, s.solver, s.solver_pattern_is_network, format);
  ar.end();
}

}  // namespace

void save_fluid(BinaryWriter& out, const fluid::DfmFluid& fluid) {
  const fluid::DfmState s = fluid.export_state();
  SaveArchive ar(out);
  ar.begin("fluid");
  ar.pod(kFluidFormat);
  fields(ar, fluid.setup().container);
  fields(ar, s, kFluidFormat);
  ar.end();
}

void load_fluid(BinaryReader& in, fluid::DfmFluid& fluid, bool container_follows) {
  LoadArchive ar(in);
  ar.begin("fluid");
  const auto format = in.get<std::uint32_t>();
  if (format < 2 || format > kFluidFormat) {
    if ((format & 0xffu) <= 1u)
      in.fail(fmt::format(
          "fluid section of format 1 (written by dfmdem {}, without the pressure solver's state): "
          "this dfmdem reads fluid formats 2 to {} only; restart that run from its start or with the dfmdem "
          "that wrote it",
          in.written_by(), kFluidFormat));
    in.fail(fmt::format("unsupported fluid section format {} (this dfmdem reads formats 2 to {})", format, kFluidFormat));
  }
  if (container_follows) {
    fluid::Container k;
    fields(ar, k);
    if (k.shape != fluid.setup().container.shape) ar.fail("fluid container of another shape");
    fluid.set_container(k);
  } else {
    check_container(ar, fluid.setup().container);
  }
  fluid::DfmState s;
  fields(ar, s, format);
  ar.end();
  try {
    fluid.restore(s);
  } catch (const std::runtime_error& err) {
    in.fail(err.what());
  }
}

}  // namespace dfmdem
