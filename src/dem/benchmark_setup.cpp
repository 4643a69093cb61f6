#include "dem/benchmark_setup.hpp"

#include "core/packing.hpp"

namespace dfmdem {

DemEngine make_protocol_engine(const std::string& packing, const ProtocolOptions& opt) {
  const Packing p = read_packing(packing, 0.0);
  const double cut = bimodal_radius_cut(p.spheres);
  DemEngine e;
  Material m;
  m.name = "protocol";
  m.density = 2650;
  m.kn = 1e6;
  m.kt = 5e5;
  m.friction = 0.5;
  e.materials = {m};
  for (const auto& s : p.spheres)
    e.particles.add(s.x, s.r, m.density, 0, (cut > 0 && s.r <= cut) ? Kind::Fine : Kind::Coarse);
  const Vec3 lo = opt.box ? Vec3{0, 0, 0} : p.lo;
  const Vec3 hi = opt.box ? *opt.box : p.hi;
  e.walls = make_box(lo, hi, 0);
  e.settings.dt = 1e-7;
  e.settings.gravity = {0, 0, -9.81};
  e.settings.threads = opt.threads;
  e.settings.skin = opt.skin;
  e.settings.sort_every = opt.sort_every;
  e.settings.damping_fraction = 0;
  e.prepare();
  ContactParams cp;  // the protocol: same springs for every pair, no series rule
  cp.kn = 1e6;
  cp.kt = 5e5;
  cp.mu = 0.5;
  e.contact_table().set(0, 0, cp);
  e.refresh_time_step();
  return e;
}

}  // namespace dfmdem
