#pragma once
// Walls (docs/theory/dem.md "Walls"): contact partners of infinite mass with a material, the
// same contact law as particle pairs. Each wall type answers one question:
// where is its closest point to a sphere centre.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "core/vec3.hpp"

namespace dfmdem {

// Half-space boundary: particles live on the side `normal` points to.
struct PlaneGeom {
  Vec3 point;   // a point of the plane [m]
  Vec3 normal;  // unit normal into the domain
};

// Inner surface of an infinite circular cylinder: particles live inside.
struct CylinderGeom {
  Vec3 axis_point;    // a point on the axis [m]
  Vec3 axis;          // unit axis direction
  double radius = 0;  // [m]
};

// Zero-thickness perforated plate: square holes hole x hole at pitch x pitch,
// hole centres at point + i pitch e1 + j pitch e2. Spheres touch the solid
// part only (hole edges included), from either side.
struct PlateGeom {
  Vec3 point;        // centre of one hole, on the plate [m]
  Vec3 normal;       // unit plate normal
  Vec3 e1, e2;       // unit in-plane axes of the hole lattice
  double hole = 0;   // hole side a [m]
  double pitch = 0;  // hole centre spacing p [m], > hole
};

using WallGeom = std::variant<PlaneGeom, CylinderGeom, PlateGeom>;

struct Wall {
  std::string name;
  WallGeom geom;
  std::uint16_t material = 0;
  Vec3 velocity;               // translation velocity [m/s]
  double radial_velocity = 0;  // cylinder only: dR/dt [m/s]
  Vec3 force;                  // sum of the particles' forces on the wall, last step [N]
  std::size_t contacts = 0;    // touching particles, last step
  double normal_force = 0;     // sum of the contacts' normal forces on the wall, last step [N]
  double stiffness = 0;        // sum of the contacts' k_n + c_n / dt (spring and dashpot per step), last step [N/m]
};

// Closest-point query of one wall for a sphere centre x.
struct WallPoint {
  double dist = 0;  // centre-to-surface distance [m] (negative: behind a plane)
  Vec3 n;           // unit normal from the centre towards the wall
  Vec3 vel;         // wall velocity at that point [m/s]
};
WallPoint wall_closest(const Wall& w, const Vec3& x);

// Contact features. A sphere can touch one wall at several points at once: a
// sphere over a plate's hole rests on up to four of its edges (a coarse grain
// on all four; a fine wedged into a hole corner on two). Each feature is its
// own contact, with its own tangential spring. Planes and cylinders have one
// feature (their closest point); a plate has kPlateFeatures: 0 its face,
// which applies while the centre is over the solid part, and 1-4 the edges
// (+e1, -e1, +e2, -e2) of the hole the centre is over, which apply while it
// is over that hole. Where a feature does not apply its distance is +inf.
// wall_closest is the nearest feature.
inline constexpr int kPlateFeatures = 5;
int wall_features(const Wall& w);
WallPoint wall_feature(const Wall& w, const Vec3& x, int feature);
// Over a hole of the plate (the plate features 1-4 apply), false for other walls.
bool wall_over_hole(const Wall& w, const Vec3& x);

// Moves the wall by its velocities over dt [s].
void advance_wall(Wall& w, double dt);
// Displacement magnitude between two states of the same wall [m] (for neighbour-list skins).
double wall_shift(const Wall& now, const Wall& then);

// Convenience constructors.
Wall make_plane(const std::string& name, const Vec3& point, const Vec3& inward_normal,
                std::uint16_t material);
// Six planes bounding [lo, hi], named xmin, xmax, ymin, ymax, zmin, zmax.
std::vector<Wall> make_box(const Vec3& lo, const Vec3& hi, std::uint16_t material);
Wall make_cylinder(const std::string& name, const Vec3& axis_point, const Vec3& axis, double radius,
                   std::uint16_t material);
// Horizontal plate at height z with a hole centred on (x0, y0).
Wall make_plate_z(const std::string& name, double z, double x0, double y0, double hole,
                  double pitch, std::uint16_t material);

}  // namespace dfmdem
