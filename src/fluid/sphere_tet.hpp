#pragma once
// Exact (closed-form) part of a vertex ball inside a tetrahedron: the volume
// of ball(a, r) ∩ tet(a, b, c, d) and the area of the sphere |x - a| = r
// inside the tetrahedron. Pure function, no allocation; see sphere_tet.cpp
// for the derivation.
#include "core/vec3.hpp"

namespace dfmdem::fluid {

struct VertexBallPart {
  double volume = 0;   // |ball(a, r) ∩ tet| [m^3]
  double surface = 0;  // area of the sphere of radius r about a inside the tet [m^2]
};

// The part of the ball of radius r centred at tetrahedron vertex a that lies
// inside the tetrahedron (a, b, c, d) (any orientation): its volume [m^3] and
// the area of the sphere surface inside the tetrahedron [m^2]. Exact (closed
// form), for any r >= 0, also when the ball reaches beyond the opposite face
// (b, c, d) or contains the whole tetrahedron, and for flat (sliver)
// tetrahedra. Degenerate (zero-volume) tetrahedra, r <= 0 and r = NaN give 0.
// Always 0 <= volume <= min(V_tet, Omega r^3 / 3) and
// 0 <= surface <= Omega r^2, Omega the solid angle at a.
VertexBallPart vertex_ball_in_tet(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                                  double r);

// The part of the ball of radius r centred at any point a (inside or outside)
// that lies in the tetrahedron (p0, p1, p2, p3), volume and sphere area: exact, from the signed decomposition of the
// tetrahedron into the four cones from a to its faces (each face's cone
// counts +1 where a lies on the tetrahedron's side of that face's plane,
// -1 where beyond it; their indicator functions add up to the tetrahedron's),
// each a vertex_ball_in_tet. Clamped to [0, V_tet] and [0, 4 pi r^2].
VertexBallPart ball_in_tet(const Vec3& a, double r, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                           const Vec3& p3);

}  // namespace dfmdem::fluid
