#include "dem/servo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <variant>

namespace dfmdem {

namespace {

std::optional<std::size_t> find_wall(const DemEngine& e, const std::string& name) {
  for (std::size_t k = 0; k < e.walls.size(); ++k)
    if (e.walls[k].name == name) return k;
  return std::nullopt;
}

const PlaneGeom& plane(const DemEngine& e, std::size_t k) { return std::get<PlaneGeom>(e.walls[k].geom); }

double clamp_speed(double v, double cap) { return std::clamp(v, -cap, cap); }

constexpr double kLead = 0.2;    // isotropic loading: largest lead of one axis' stress over the other's [-]
constexpr double kFloor = 0.25;  // ... plus this share of the target: both start from zero (with 0.1 the test's loose
                                 // cylinder packing was at 2 % of its target after 0.25 s: small errors, small speeds)

}  // namespace

WallServo::WallServo(const DemEngine& e, ServoSettings s) : s_(s) {
  if (!(s_.axial_stress >= 0) || !(s_.lateral_stress >= 0))
    throw std::invalid_argument("servo: target stresses must be >= 0 Pa");
  if (!(s_.alpha > 0 && s_.alpha < 1)) throw std::invalid_argument("servo: alpha must lie in (0, 1)");
  if (!(s_.max_speed > 0)) throw std::invalid_argument("servo: max_speed must be > 0 m/s");
  if (s_.feed_forward && s_.follow > 0) throw std::invalid_argument("servo: feed_forward and follow exclude each other");
  auto base = find_wall(e, "plate");
  if (!base) base = find_wall(e, "zmin");
  if (!base) throw std::invalid_argument("servo: no base wall (\"zmin\" or \"plate\")");
  base_ = *base;
  top_ = find_wall(e, "zmax");
  mantle_ = find_wall(e, "mantle");
  xmin_ = find_wall(e, "xmin");
  xmax_ = find_wall(e, "xmax");
  ymin_ = find_wall(e, "ymin");
  ymax_ = find_wall(e, "ymax");
  const bool box = xmin_ && xmax_ && ymin_ && ymax_;
  if (!top_ || !std::holds_alternative<PlaneGeom>(e.walls[*top_].geom))
    throw std::invalid_argument("servo: no top platen (a plane wall \"zmax\")");
  if (!mantle_ && !box) throw std::invalid_argument("servo: no side walls (a cylinder \"mantle\" or four box planes)");
  if (mantle_ && !std::holds_alternative<CylinderGeom>(e.walls[*mantle_].geom))
    throw std::invalid_argument("servo: wall \"mantle\" is not a cylinder");
  controlled_.assign(e.walls.size(), 0);
  if (s_.axial_stress > 0) controlled_[*top_] = 1;
  if (s_.lateral_stress > 0)
    for (const auto& k : {mantle_, xmin_, xmax_, ymin_, ymax_})
      if (k) controlled_[*k] = 1;
}

double WallServo::base_z(const DemEngine& e) const {
  const Wall& b = e.walls[base_];
  if (const auto* p = std::get_if<PlaneGeom>(&b.geom)) return p->point.z;
  if (const auto* p = std::get_if<PlateGeom>(&b.geom)) return p->point.z;
  return 0.0;
}

ServoReading WallServo::measure(const DemEngine& e) const {
  ServoReading r;
  const double top = plane(e, *top_).point.z;
  r.height = top - base_z(e);
  double top_area = 0;
  if (mantle_) {
    const double R = std::get<CylinderGeom>(e.walls[*mantle_].geom).radius;
    top_area = std::numbers::pi * R * R;
    const double side = 2 * std::numbers::pi * R * r.height;
    r.lateral = side > 0 ? e.walls[*mantle_].normal_force / side : 0.0;
    r.lateral_x = r.lateral_y = r.lateral;
  } else {
    const double wx = plane(e, *xmax_).point.x - plane(e, *xmin_).point.x;
    const double wy = plane(e, *ymax_).point.y - plane(e, *ymin_).point.y;
    top_area = wx * wy;
    const double ax = wy * r.height, ay = wx * r.height;
    r.lateral_x = ax > 0 ? 0.5 * (e.walls[*xmin_].normal_force + e.walls[*xmax_].normal_force) / ax : 0.0;
    r.lateral_y = ay > 0 ? 0.5 * (e.walls[*ymin_].normal_force + e.walls[*ymax_].normal_force) / ay : 0.0;
    r.lateral = 0.5 * (r.lateral_x + r.lateral_y);
  }
  r.axial = top_area > 0 ? e.walls[*top_].normal_force / top_area : 0.0;
  r.platen_area = top_area;
  r.volume = top_area * r.height;
  return r;
}

// alpha A / (dt sum k_w) [m/(s Pa)] over the wall's contacts, k_w = k_n +
// c_n / dt: one step of wall motion dx changes a contact's force by k_n dx
// through its spring and by c_n dx / dt through its dashpot (c_n = 2 zeta
// sqrt(m k_n)), which the measured stress includes; without the dashpot term
// a servo pressing into dashpot contacts overshoots every step (loop gain
// alpha c_n / (k_n dt): 2.5 on a lattice with restitution 0.3). A wall
// without contacts: infinite (the speed cap applies).
double WallServo::gain(const DemEngine& e, std::size_t wall, double area) const {
  const Wall& w = e.walls[wall];
  if (w.contacts == 0 || !(w.stiffness > 0)) return std::numeric_limits<double>::infinity();
  return s_.alpha * area / (w.stiffness * e.settings.dt);
}

ServoReading WallServo::update(DemEngine& e) {
  const ServoReading r = measure(e);
  // Speed caps: max_speed, and max_strain_rate times the wall's distance
  // from the specimen's centre, so that a wall far from its target loads
  // the specimen at the same strain rate on every axis (the mantle of S4
  // would otherwise strain it 8x faster radially than the platen axially,
  // and a loose specimen fails in extension under the lateral stress).
  const auto cap_for = [&](double half_size) {
    return s_.max_strain_rate > 0 ? std::min(s_.max_speed, s_.max_strain_rate * half_size) : s_.max_speed;
  };
  // Speed into the specimen for a stress error (target - measured) on a
  // wall of that area; a wall without contacts approaches at the cap.
  // The grains' speeds towards the controlled walls, in one pass (feed_forward).
  const std::vector<double> grains = s_.feed_forward ? e.wall_contact_speeds(controlled_) : std::vector<double>{};
  const auto speed = [&](std::size_t wall, double area, double target, double measured, double cap) {
    const double G = gain(e, wall, area);
    if (!std::isfinite(G)) return cap;
    const double with_grains = s_.feed_forward ? -grains[wall] : 0.0;  // grains moving away: follow
    return clamp_speed(G * (target - measured) + with_grains, cap);
  };
  // Loading (lead_guard) with both the platen and the sides under control:
  // neither leads the other by more than kLead of its stress plus kFloor of
  // the target: each aims at min(target, (1 + kLead) x the other's stress +
  // kFloor x target). Otherwise the sides, with 8x the platen's reach in
  // strain (S4: the mantle's radius is a quarter of the height), reach
  // their target first and squeeze a loose specimen into extension failure
  // (measured: lateral 100 kPa, axial 39 kPa, volumetric strain 1.6 % and
  // growing). Not while holding (the run): there a platen that loses stress
  // would pull the sides back with it (measured on S4 under seepage: both
  // fell to 3 % and 27 % of p' within 1 ms).
  double axial_target = s_.axial_stress, lateral_target = s_.lateral_stress;
  if (s_.lead_guard && s_.axial_stress > 0 && s_.lateral_stress > 0) {
    axial_target = std::min(s_.axial_stress, (1 + kLead) * r.lateral + kFloor * s_.axial_stress);
    lateral_target = std::min(s_.lateral_stress, (1 + kLead) * r.axial + kFloor * s_.lateral_stress);
  }
  // A wall's speed with the running mean of its own (ServoSettings::follow).
  const double w = s_.follow > 0 ? std::min(1.0, e.settings.dt / s_.follow) : 0.0;
  const auto follow = [&](double& mean, double v, double cap) {
    if (w == 0) return v;
    const double out = clamp_speed(v + mean, cap);
    mean += w * (out - mean);
    return out;
  };
  if (s_.axial_stress > 0)
    e.walls[*top_].velocity =
        plane(e, *top_).normal * follow(follow_.top, speed(*top_, r.platen_area, axial_target, r.axial, cap_for(r.height)),
                                        cap_for(r.height));
  if (s_.lateral_stress > 0) {
    if (mantle_) {
      const double R = std::get<CylinderGeom>(e.walls[*mantle_].geom).radius;
      e.walls[*mantle_].radial_velocity =
          -follow(follow_.mantle, speed(*mantle_, 2 * std::numbers::pi * R * r.height, lateral_target, r.lateral, cap_for(R)),
                  cap_for(R));
    } else {
      const double wx = plane(e, *xmax_).point.x - plane(e, *xmin_).point.x;
      const double wy = plane(e, *ymax_).point.y - plane(e, *ymin_).point.y;
      // Each pair moves symmetrically, at the slower of its two walls' speeds.
      const double cx = cap_for(0.5 * wx), cy = cap_for(0.5 * wy);
      const double vx = follow(follow_.x, std::min(speed(*xmin_, wy * r.height, lateral_target, r.lateral_x, cx),
                                                   speed(*xmax_, wy * r.height, lateral_target, r.lateral_x, cx)), cx);
      const double vy = follow(follow_.y, std::min(speed(*ymin_, wx * r.height, lateral_target, r.lateral_y, cy),
                                                   speed(*ymax_, wx * r.height, lateral_target, r.lateral_y, cy)), cy);
      for (const auto& [k, v] : {std::pair{*xmin_, vx}, {*xmax_, vx}, {*ymin_, vy}, {*ymax_, vy}})
        e.walls[k].velocity = plane(e, k).normal * v;
    }
  }
  return r;
}

void WallServo::stop(DemEngine& e) const {
  for (const auto& k : {top_, mantle_, xmin_, xmax_, ymin_, ymax_})
    if (k) {
      e.walls[*k].velocity = Vec3{};
      e.walls[*k].radial_velocity = 0;
    }
}

}  // namespace dfmdem
