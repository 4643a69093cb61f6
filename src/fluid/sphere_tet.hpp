#pragma once
// Exact (closed-form) part of a vertex ball inside a tetrahedron: the volume
// of ball(a, r) ∩ tet(a, b, c, d) and the area of the sphere |x - a| = r
// inside the tetrahedron. Pure function, no allocation; see sphere_tet.cpp
// for the derivation.
#include "dem/vec3.hpp"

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

}  // namespace dfmdem::fluid
