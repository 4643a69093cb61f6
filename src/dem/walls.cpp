#include "dem/walls.hpp"

#include <cmath>
#include <limits>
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

// In-plane offsets of x from the centre of the nearest hole, and its height.
struct PlateLocal {
  double h, du, dv;
  bool over_hole;
};

PlateLocal plate_local(const PlateGeom& g, const Vec3& x) {
  const Vec3 d = x - g.point;
  const double u = dot(d, g.e1), v = dot(d, g.e2);
  const double du = u - std::round(u / g.pitch) * g.pitch;
  const double dv = v - std::round(v / g.pitch) * g.pitch;
  const double half = 0.5 * g.hole;
  return {dot(d, g.normal), du, dv, std::abs(du) < half && std::abs(dv) < half};
}

WallPoint from_offset(const Vec3& offset, const Vec3& normal) {  // offset: closest solid point -> centre
  const double dist = norm(offset);
  if (dist == 0.0) return {0.0, -normal, {}};
  return {dist, -offset / dist, {}};
}

constexpr WallPoint kNoFeature{std::numeric_limits<double>::infinity(), {0, 0, -1}, {}};

WallPoint plate_feature(const PlateGeom& g, const Vec3& x, int f) {
  const PlateLocal l = plate_local(g, x);
  const double half = 0.5 * g.hole;
  const Vec3 face = l.h * g.normal;
  if (f == 0) return l.over_hole ? kNoFeature : from_offset(face, g.normal);
  if (!l.over_hole) return kNoFeature;
  // The edge's point nearest the centre: the foot of the perpendicular,
  // inside the edge since the centre is over the (convex) hole.
  switch (f) {
    case 1: return from_offset(face + (l.du - half) * g.e1, g.normal);
    case 2: return from_offset(face + (l.du + half) * g.e1, g.normal);
    case 3: return from_offset(face + (l.dv - half) * g.e2, g.normal);
    case 4: return from_offset(face + (l.dv + half) * g.e2, g.normal);
    default: return kNoFeature;
  }
}

WallPoint closest(const PlateGeom& g, const Vec3& x) {
  const PlateLocal l = plate_local(g, x);
  if (!l.over_hole) return plate_feature(g, x, 0);
  // Over a hole: the nearest edge.
  const double half = 0.5 * g.hole;
  const double mu = half - std::abs(l.du), mv = half - std::abs(l.dv);
  if (mu <= mv) return plate_feature(g, x, l.du >= 0 ? 1 : 2);
  return plate_feature(g, x, l.dv >= 0 ? 3 : 4);
}

}  // namespace

WallPoint wall_closest(const Wall& w, const Vec3& x) {
  WallPoint p = std::visit([&](const auto& g) { return closest(g, x); }, w.geom);
  p.vel = w.velocity;
  if (w.radial_velocity != 0.0 && std::holds_alternative<CylinderGeom>(w.geom))
    p.vel += w.radial_velocity * p.n;
  return p;
}

int wall_features(const Wall& w) { return std::holds_alternative<PlateGeom>(w.geom) ? kPlateFeatures : 1; }

WallPoint wall_feature(const Wall& w, const Vec3& x, int feature) {
  const auto* pl = std::get_if<PlateGeom>(&w.geom);
  if (!pl) return feature == 0 ? wall_closest(w, x) : kNoFeature;
  WallPoint p = plate_feature(*pl, x, feature);
  p.vel = w.velocity;
  return p;
}

bool wall_over_hole(const Wall& w, const Vec3& x) {
  const auto* pl = std::get_if<PlateGeom>(&w.geom);
  return pl && plate_local(*pl, x).over_hole;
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
