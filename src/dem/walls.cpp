#include "dem/walls.hpp"

#include <cmath>
#include <stdexcept>

namespace dfmdem {

namespace {

WallPoint closest(const PlaneGeom& g, const Vec3& x) {
  return {dot(x - g.point, g.normal), -g.normal, {}};
}

WallPoint closest(const CylinderGeom& g, const Vec3& x) {
  const Vec3 d = x - g.axis_point;
  const Vec3 radial = d - dot(d, g.axis) * g.axis;
  const double rho = norm(radial);
  if (rho == 0.0) return {g.radius, {1, 0, 0}, {}};
  return {g.radius - rho, radial / rho, {}};
}

WallPoint closest(const PlateGeom& g, const Vec3& x) {
  const Vec3 d = x - g.point;
  const double h = dot(d, g.normal);
  const double u = dot(d, g.e1), v = dot(d, g.e2);
  const double du = u - std::round(u / g.pitch) * g.pitch;
  const double dv = v - std::round(v / g.pitch) * g.pitch;
  const double half = 0.5 * g.hole;
  Vec3 offset = h * g.normal;  // from the closest solid point to the centre
  if (std::abs(du) < half && std::abs(dv) < half) {
    // Over a hole: the closest solid point lies on the nearest hole edge.
    const double mu = half - std::abs(du), mv = half - std::abs(dv);
    if (mu <= mv)
      offset -= std::copysign(mu, du) * g.e1;
    else
      offset -= std::copysign(mv, dv) * g.e2;
  }
  const double dist = norm(offset);
  if (dist == 0.0) return {0.0, -g.normal, {}};
  return {dist, -offset / dist, {}};
}

}  // namespace

WallPoint wall_closest(const Wall& w, const Vec3& x) {
  WallPoint p = std::visit([&](const auto& g) { return closest(g, x); }, w.geom);
  p.vel = w.velocity;
  if (w.radial_velocity != 0.0 && std::holds_alternative<CylinderGeom>(w.geom))
    p.vel += w.radial_velocity * p.n;
  return p;
}

void advance_wall(Wall& w, double dt) {
  const Vec3 dx = w.velocity * dt;
  std::visit(
      [&](auto& g) {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, CylinderGeom>) {
          g.axis_point += dx;
          g.radius += w.radial_velocity * dt;
        } else {
          g.point += dx;
        }
      },
      w.geom);
}

double wall_shift(const Wall& now, const Wall& then) {
  return std::visit(
      [&](const auto& g) -> double {
        using G = std::decay_t<decltype(g)>;
        const G& o = std::get<G>(then.geom);
        if constexpr (std::is_same_v<G, CylinderGeom>)
          return norm(g.axis_point - o.axis_point) + std::abs(g.radius - o.radius);
        else
          return norm(g.point - o.point);
      },
      now.geom);
}

static Vec3 unit(const Vec3& a) {
  const double n = norm(a);
  if (!(n > 0)) throw std::invalid_argument("wall direction must be a non-zero vector");
  return a / n;
}

Wall make_plane(const std::string& name, const Vec3& point, const Vec3& inward_normal,
                std::uint16_t material) {
  Wall w;
  w.name = name;
  w.geom = PlaneGeom{point, unit(inward_normal)};
  w.material = material;
  return w;
}

std::vector<Wall> make_box(const Vec3& lo, const Vec3& hi, std::uint16_t material) {
  return {
      make_plane("xmin", lo, {1, 0, 0}, material), make_plane("xmax", hi, {-1, 0, 0}, material),
      make_plane("ymin", lo, {0, 1, 0}, material), make_plane("ymax", hi, {0, -1, 0}, material),
      make_plane("zmin", lo, {0, 0, 1}, material), make_plane("zmax", hi, {0, 0, -1}, material)};
}

Wall make_cylinder(const std::string& name, const Vec3& axis_point, const Vec3& axis, double radius,
                   std::uint16_t material) {
  if (!(radius > 0)) throw std::invalid_argument("cylinder radius must be > 0");
  Wall w;
  w.name = name;
  w.geom = CylinderGeom{axis_point, unit(axis), radius};
  w.material = material;
  return w;
}

Wall make_plate_z(const std::string& name, double z, double x0, double y0, double hole,
                  double pitch, std::uint16_t material) {
  if (!(hole > 0 && pitch > hole))
    throw std::invalid_argument("perforated plate: need 0 < hole < pitch");
  Wall w;
  w.name = name;
  w.geom = PlateGeom{{x0, y0, z}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, hole, pitch};
  w.material = material;
  return w;
}

}  // namespace dfmdem
