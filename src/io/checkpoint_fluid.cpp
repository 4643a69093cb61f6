#include "io/checkpoint_fluid.hpp"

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

}  // namespace

void save_fluid(BinaryWriter& out, const fluid::DfmFluid& fluid) {
  const fluid::DfmState s = fluid.export_state();
  out.begin_section("fluid");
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
  out.end_section();
}

void load_fluid(BinaryReader& in, fluid::DfmFluid& fluid) {
  fluid::DfmState s;
  in.begin_section("fluid");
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
  in.end_section();
  try {
    fluid.restore(s);
  } catch (const std::runtime_error& err) {
    in.fail(err.what());
  }
}

}  // namespace dfmdem
