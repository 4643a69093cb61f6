#include "sim/checkpoint_fluid.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace dfmdem {

namespace {

void save_container(BinaryWriter& out, const fluid::Container& c) {
  out.pod(c.shape);
  out.pod(c.lo);
  out.pod(c.hi);
  out.pod(c.axis_xy);
  out.pod(c.radius);
}

bool same(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

void check_container(BinaryReader& in, const fluid::Container& c) {
  fluid::Container k;
  in.pod(k.shape);
  in.pod(k.lo);
  in.pod(k.hi);
  in.pod(k.axis_xy);
  in.pod(k.radius);
  if (k.shape != c.shape || !same(k.lo, c.lo) || !same(k.hi, c.hi) || !same(k.axis_xy, c.axis_xy) ||
      k.radius != c.radius)
    in.fail(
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
// Darcy-only).
constexpr std::uint32_t kFluidFormat = 5;

void save_solver(BinaryWriter& out, const fluid::SolverState& s, bool pattern_is_network) {
  out.begin_section("fluid.solver");
  out.pod(static_cast<std::int32_t>(s.requested));
  out.pod(static_cast<std::int32_t>(s.backend));
  out.pod(s.cg_tolerance);
  out.pod(static_cast<std::int32_t>(s.stale_factor_iterations));
  out.pod(static_cast<std::int32_t>(s.cells));
  out.pod(static_cast<std::uint8_t>(pattern_is_network));
  out.vec(s.face_a);
  out.vec(s.face_b);
  out.pod(static_cast<std::uint8_t>(s.have_factor));
  out.vec(s.factored);
  out.pod(static_cast<std::uint8_t>(s.refactor_next));
  out.pod(static_cast<std::int32_t>(s.analyses));
  out.pod(static_cast<std::int32_t>(s.factorizations));
  out.pod(s.direct_balance);
  out.vec(s.order);
  out.pod(static_cast<std::uint8_t>(s.order_origin));
  out.pod(static_cast<std::uint8_t>(s.had_pattern));
  out.pod(s.metis_fill);
  out.vec(s.carry_key);
  out.end_section();
}

void load_solver(BinaryReader& in, fluid::SolverState& s, bool& pattern_is_network, std::uint32_t format) {
  in.begin_section("fluid.solver");
  const auto backend = [&in]() {
    const std::int32_t b = in.get<std::int32_t>();
    if (b < 0 || b > static_cast<std::int32_t>(fluid::LinearBackend::ConjugateGradient))
      in.fail(fmt::format("unknown linear backend {} in the fluid solver state", b));
    return static_cast<fluid::LinearBackend>(b);
  };
  s.requested = backend();
  s.backend = backend();
  in.pod(s.cg_tolerance);
  s.stale_factor_iterations = in.get<std::int32_t>();
  s.cells = in.get<std::int32_t>();
  pattern_is_network = in.get<std::uint8_t>() != 0;
  in.vec(s.face_a);
  in.vec(s.face_b);
  s.have_factor = in.get<std::uint8_t>() != 0;
  in.vec(s.factored);
  s.refactor_next = in.get<std::uint8_t>() != 0;
  s.analyses = in.get<std::int32_t>();
  s.factorizations = in.get<std::int32_t>();
  if (format >= 3) in.pod(s.direct_balance);
  if (format >= 4) {
    in.vec(s.order);
    const auto origin = in.get<std::uint8_t>();
    if (origin > static_cast<std::uint8_t>(fluid::OrderOrigin::Carried))
      in.fail(fmt::format("unknown order origin {} in the fluid solver state", origin));
    s.order_origin = static_cast<fluid::OrderOrigin>(origin);
    s.had_pattern = in.get<std::uint8_t>() != 0;
    in.pod(s.metis_fill);
    in.vec(s.carry_key);
  } else {
    s.had_pattern = s.cells >= 0;
  }
  in.end_section();
}

}  // namespace

void save_fluid(BinaryWriter& out, const fluid::DfmFluid& fluid) {
  const fluid::DfmState s = fluid.export_state();
  out.begin_section("fluid");
  out.pod(kFluidFormat);
  save_container(out, fluid.setup().container);
  out.vec(s.rebuild_vx);
  out.vec(s.rebuild_vr);
  out.vec(s.rebuild_fx);
  out.vec(s.rebuild_fr);
  out.pod(static_cast<std::uint8_t>(s.moved));
  out.vec(s.move_vx);
  out.vec(s.move_fx);
  out.vec(s.move_fr);
  out.vec(s.move_hints);
  out.vec(s.fine_cells);
  out.pod(static_cast<std::int32_t>(s.cells));
  out.vec(s.p);
  out.vec(s.vp_previous);
  out.vec(s.vc_previous);
  out.pod(s.transfer);
  out.vec(s.kept_cells);
  out.vec(s.kept_neighbour);
  out.vec(s.kept_hints);
  out.pod(static_cast<std::int32_t>(s.rebuilds_kept));
  out.vec(s.g_solved);
  out.vec(s.bg_solved);
  save_solver(out, s.solver, s.solver_pattern_is_network);
  out.end_section();
}

void load_fluid(BinaryReader& in, fluid::DfmFluid& fluid) {
  fluid::DfmState s;
  in.begin_section("fluid");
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
  check_container(in, fluid.setup().container);
  in.vec(s.rebuild_vx);
  in.vec(s.rebuild_vr);
  in.vec(s.rebuild_fx);
  in.vec(s.rebuild_fr);
  s.moved = in.get<std::uint8_t>() != 0;
  in.vec(s.move_vx);
  in.vec(s.move_fx);
  in.vec(s.move_fr);
  in.vec(s.move_hints);
  in.vec(s.fine_cells);
  s.cells = in.get<std::int32_t>();
  in.vec(s.p);
  in.vec(s.vp_previous);
  in.vec(s.vc_previous);
  in.pod(s.transfer);
  if (format >= 3) {
    in.vec(s.kept_cells);
    in.vec(s.kept_neighbour);
    in.vec(s.kept_hints);
    s.rebuilds_kept = in.get<std::int32_t>();
  }
  if (format >= 5) {
    in.vec(s.g_solved);
    in.vec(s.bg_solved);
  }
  load_solver(in, s.solver, s.solver_pattern_is_network, format);
  in.end_section();
  try {
    fluid.restore(s);
  } catch (const std::runtime_error& err) {
    in.fail(err.what());
  }
}

}  // namespace dfmdem
