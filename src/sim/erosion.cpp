#include "sim/erosion.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace dfmdem {

const std::vector<std::string>& Erosion::columns() {
  static const std::vector<std::string> kColumns = {"id",   "time_s", "diameter_m", "mass_kg",
                                                    "x0_m", "y0_m",   "z0_m",       "kind"};
  return kColumns;
}

void Erosion::check(DemEngine& e, const std::vector<Vec3>& x0_by_id, const std::string& run_dir) {
  ParticleStore& P = e.particles;
  const Vec3 lo = box_.lo(), hi = box_.hi();
  const bool box = box_.shape == ContainerGeometry::Shape::Box;
  const double r_cyl = 0.5 * box_.diameter;
  const double t = e.time();
  for (std::size_t i = P.size(); i-- > 0;) {
    const Vec3& x = P.x[i];
    const double r = P.r[i];
    if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z)))
      throw std::runtime_error(fmt::format(
          "t = {:.6g} s: {} particle id {} has a non-finite position: the run became unstable (reduce [dem] dt, "
          "or check the fluid forces); the last checkpoint in {}/checkpoints is before this",
          t, kind_name(P.kind[i]), P.id[i], run_dir));
    // Fully through the outlet plate, or (a numerical escape) outside the container.
    const bool through = x.z + r < lo.z;
    const bool outside = x.z - r > hi.z ||
                         (box ? (x.x + r < lo.x || x.x - r > hi.x || x.y + r < lo.y || x.y - r > hi.y)
                              : std::hypot(x.x, x.y) - r > r_cyl);
    if (!through && !outside) continue;
    const ErodedRecord rec{P.id[i], t, 2 * r, P.m[i], x0_by_id[P.id[i]], P.kind[i]};
    eroded_.push_back(rec);
    if (csv_)
      csv_->row({static_cast<double>(rec.id), rec.time, rec.diameter, rec.mass, rec.x0.x, rec.x0.y, rec.x0.z,
                 static_cast<double>(static_cast<int>(rec.kind))});
    if (P.kind[i] == Kind::Fine && through) {
      fines_mass_ += P.m[i];
      ++fines_;
    } else {
      ++escaped_;
      fmt::print(stderr, "warning: t = {:.6g} s: {} particle id {} (d = {:.4g} mm) left the container at "
                 "({:.4g}, {:.4g}, {:.4g}) mm; logged in eroded.csv, not counted as eroded fines\n",
                 t, kind_name(P.kind[i]), P.id[i], 2e3 * r, 1e3 * x.x, 1e3 * x.y, 1e3 * x.z);
    }
    e.remove_particle(i);
  }
}

}  // namespace dfmdem
