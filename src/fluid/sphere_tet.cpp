// Exact part of a vertex ball inside a tetrahedron.
//
// Derivation. Let u = b - a, v = c - a, w = d - a, T the triangle (b, c, d),
// Omega the solid angle of the tet at a (Van Oosterom & Strackee 1983), h the
// distance of a from the plane of T, F the foot of the perpendicular, and for
// a point of that plane s its distance from F and rho = sqrt(h^2 + s^2) its
// distance from a. The tet is the cone K from a through T cut by the plane of
// T. A direction of K meets the plane at distance rho; the solid-angle element
// of a plane element dA is dOmega = h dA / rho^3. Hence
//   |K ∩ ball|        = Omega r^3 / 3,          sphere in K = Omega r^2,
//   V_beyond = ∫_{dirs, rho<r} (r^3 - rho^3)/3 dOmega
//            = (h/3) ∫_{T∩D} (r^3/rho^3 - 1) dA = (r^3/3) Omega_D - (h/3) A_D,
//   S_beyond = r^2 ∫_{T∩D} h/rho^3 dA = r^2 Omega_D,
// with D the disc s <= R = sqrt(r^2 - h^2) about F (empty if r <= h), A_D the
// area of T ∩ D and Omega_D its solid angle seen from a. So with
// Omega_rem = Omega - Omega_D (directions of K that leave the ball before
// reaching the plane):
//   volume  = (r^3/3) Omega_rem + (h/3) A_D,      surface = r^2 Omega_rem.
//
// T is split into the three signed triangles (F, P, Q) of its edges PQ (sign
// sigma = orientation relative to T; this also covers F outside T). For one
// edge, let p be the distance of F from the edge line and t the coordinate
// along the line from the foot of that perpendicular, so P, Q are at
// t_P < t_Q = t_P + |PQ|; in polar angle phi about F (phi = atan(t/p)) the
// triangle reaches out to s_edge(phi) = p / cos(phi). In direction phi the
// integrand of the cone solid angle is ∫_0^{s} h s'/rho'^3 ds' = 1 - h/rho(s):
//   Omega   = sum sigma ∫ (1 - h/rho_edge(phi)) dphi,
//   Omega_D = sum sigma ∫ (1 - h/sqrt(h^2 + min(R, s_edge)^2)) dphi,
// so Omega_rem = sum sigma ∫_{disc-bounded phi} (h/r - h/rho_edge(phi)) dphi,
// where "disc-bounded" are the angles with s_edge > R, i.e. the parts of the
// edge with t^2 > t_c^2 = R^2 - p^2 (the whole edge if p >= R): at most two
// intervals [t1, t2] per edge, cut at t = -t_c and t = +t_c. The
// antiderivatives are elementary:
//   ∫ dphi                        = atan2(t, p),
//   ∫ h/rho_edge dphi = ∫ h cos(phi)/sqrt(h^2 cos^2 phi + p^2) dphi
//                     = asin(h sin(phi)/sqrt(h^2 + p^2))
//                     = atan2(h t, p rho(t)),   rho(t) = sqrt(h^2 + p^2 + t^2),
//   A_D = sum sigma [ sum_disc-bounded (R^2/2) dphi + sum_edge-bounded p dt/2 ]
//   (the latter from ∫ p^2/(2 cos^2 phi) dphi = p^2 tan(phi)/2 = p t/2).
// Differences of the atan2s are taken as one atan2 (both angles lie in
// (-pi/2, pi/2) since p > 0, so the difference needs no branch cut). rho at an
// interval end is |u|, |v| or |w| at a vertex, r at t = ±t_c.
//
// Robustness: Omega_rem is computed directly (no Omega - Omega_D
// cancellation when the ball covers most of T); every term is O(h), so flat
// (sliver) cells need no special case and volume -> 0 as h -> 0; an edge
// whose line passes through F (p = 0) contributes exactly 0. Fast paths:
// r <= h (ball does not reach the plane): Omega r^3/3, Omega r^2;
// r >= max(|u|, |v|, |w|) (ball contains the tet): V_tet, 0. The result is
// finally clamped to the bounds 0 <= volume <= min(V_tet, Omega r^3/3),
// 0 <= surface <= Omega r^2 (only rounding can cross them).
#include "fluid/sphere_tet.hpp"

#include <algorithm>
#include <cmath>

namespace dfmdem::fluid {

namespace {

struct Sums {
  double omega_rem = 0;  // solid angle of directions leaving the ball inside the cone [sr]
  double area = 0;       // area of T ∩ D [m^2]
};

// One disc-bounded interval [t1, t2] of an edge at distance p from F, with
// rho1, rho2 the distances from a of its end points.
inline void disc_interval(double t1, double rho1, double t2, double rho2, double p, double h,
                          double r, double R2, double sigma, Sums& s) {
  const double dphi = std::atan2(p * (t2 - t1), p * p + t1 * t2);
  const double dpsi =
      std::atan2(h * p * (t2 * rho1 - t1 * rho2), p * p * rho1 * rho2 + h * h * t1 * t2);
  s.omega_rem += sigma * ((h / r) * dphi - dpsi);
  s.area += sigma * 0.5 * R2 * dphi;
}

// Contribution of the signed triangle (F, P, Q); u = P - a, v = Q - a,
// lu = |u|, lv = |v|.
inline void edge_part(const Vec3& u, double lu, const Vec3& v, double lv, const Vec3& nhat,
                      double h, double r, double R2, Sums& s) {
  const Vec3 e = v - u;
  const double L = norm(e);
  // Signed distance of F from the edge line: n.(P_F x e)/L = n.(u x v)/L (the
  // normal components of u, v drop out).
  const double cs = dot(nhat, cross(u, v)) / L;
  if (cs == 0) return;  // F on the edge line: zero-area triangle
  const double sigma = cs > 0 ? 1.0 : -1.0;
  const double p = std::abs(cs);
  const double tP = dot(u, e) / L;
  const double tQ = dot(v, e) / L;
  const double tc2 = R2 - p * p;
  if (tc2 <= 0) {  // edge line misses the disc: all disc-bounded
    disc_interval(tP, lu, tQ, lv, p, h, r, R2, sigma, s);
    return;
  }
  const double tc = std::sqrt(tc2);
  if (tP < -tc) disc_interval(tP, lu, std::min(tQ, -tc), tQ < -tc ? lv : r, p, h, r, R2, sigma, s);
  if (tQ > tc) disc_interval(std::max(tP, tc), tP > tc ? lu : r, tQ, lv, p, h, r, R2, sigma, s);
  const double e1 = std::max(tP, -tc), e2 = std::min(tQ, tc);
  if (e2 > e1) s.area += sigma * 0.5 * p * (e2 - e1);  // edge-bounded part
}

}  // namespace

VertexBallPart vertex_ball_in_tet(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                                  double r) {
  if (!(r > 0)) return {};
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double det = std::abs(dot(u, cross(v, w)));
  if (!(det > 0)) return {};  // degenerate (or non-finite) tetrahedron
  const double vtet = det / 6.0;
  const double lu = norm(u), lv = norm(v), lw = norm(w);
  if (r >= std::max({lu, lv, lw})) return {vtet, 0.0};  // the ball contains the tet
  // Van Oosterom & Strackee: tan(Omega/2) = |u.(v x w)| / (|u||v||w| + ...).
  const double den = lu * lv * lw + dot(u, v) * lw + dot(u, w) * lv + dot(v, w) * lu;
  const double omega = 2.0 * std::atan2(det, den);
  const double r2 = r * r, r3 = r2 * r;
  const Vec3 n = cross(c - b, d - b);  // n.u = det(u, v, w)
  const double nn = norm(n);
  const double h = det / nn;
  if (r <= h) return {omega * r3 / 3.0, omega * r2};  // the ball stays below the plane of T

  const Vec3 nhat = n / nn;
  const double R2 = (r - h) * (r + h);
  Sums s;
  edge_part(u, lu, v, lv, nhat, h, r, R2, s);
  edge_part(v, lv, w, lw, nhat, h, r, R2, s);
  edge_part(w, lw, u, lu, nhat, h, r, R2, s);

  const double omega_rem = std::clamp(s.omega_rem, 0.0, omega);
  const double area = std::max(s.area, 0.0);
  const double vol = r3 / 3.0 * omega_rem + h * area / 3.0;
  return {std::clamp(vol, 0.0, std::min(vtet, omega * r3 / 3.0)), r2 * omega_rem};
}

VertexBallPart ball_in_tet(const Vec3& a, double r, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                           const Vec3& p3) {
  const Vec3 p[4] = {p0, p1, p2, p3};
  const auto orient = [](const Vec3& x, const Vec3& y, const Vec3& z, const Vec3& w) {
    return dot(y - x, cross(z - x, w - x));
  };
  const double vol6 = std::abs(orient(p0, p1, p2, p3));
  if (!(r > 0) || !(vol6 > 0)) return {};
  VertexBallPart out;
  for (int i = 0; i < 4; ++i) {
    const Vec3 &x = p[(i + 1) % 4], &y = p[(i + 2) % 4], &z = p[(i + 3) % 4];
    const double side_a = orient(x, y, z, a), side_in = orient(x, y, z, p[i]);
    if (side_a == 0.0) continue;  // a on the face's plane: a flat cone
    const double sign = (side_a > 0) == (side_in > 0) ? 1.0 : -1.0;
    const VertexBallPart cone = vertex_ball_in_tet(a, x, y, z, r);
    out.volume += sign * cone.volume;
    out.surface += sign * cone.surface;
  }
  out.volume = std::clamp(out.volume, 0.0, vol6 / 6.0);
  out.surface = std::clamp(out.surface, 0.0, 4.0 * 3.141592653589793 * r * r);
  return out;
}

}  // namespace dfmdem::fluid

