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

// A signed sum of angles, each the argument atan2(y, x) in (0, pi) of a
// complex number with y > 0, taken as the argument of the product of those
// numbers (conjugated where the sign is negative): one atan2 for the whole
// sum instead of one per angle. The product's argument fixes the sum modulo
// 2 pi; the whole turns come from a coarse sum of the same angles, each from
// the rational pseudo-angle (pi/2)(1 - x/(|x| + y)) (within 0.0711 rad of
// the angle), so the branch is exact while fewer than 44 angles are summed
// (44 x 0.0711 < pi; the sums below have at most 24). Each factor is scaled
// to |x| + |y| = 1, so its modulus lies in [1/sqrt(2), 1] and a product of
// 24 factors in [2^-12, 1]: neither overflows nor underflows, whatever the
// lengths' unit. A factor (0, 0) (an angle lost to underflow) adds nothing.
class AngleSum {
 public:
  void add(double x, double y, double sigma) {
    if (!(std::abs(x) + y > 0)) return;
    const double w = 1.0 / (std::abs(x) + y);
    x *= w;
    y *= sigma * w;
    coarse_ += sigma * kHalfPi - kHalfPi * x * sigma;
    const double re = re_ * x - im_ * y;
    im_ = re_ * y + im_ * x;
    re_ = re;
  }
  double value() const {
    const double a = std::atan2(im_, re_);
    return a + kTwoPi * std::nearbyint((coarse_ - a) / kTwoPi);
  }

 private:
  static constexpr double kHalfPi = 1.5707963267948966, kTwoPi = 6.283185307179586;
  double re_ = 1, im_ = 0, coarse_ = 0;
};

// The sums of one cone (vertex_ball_in_tet) or of the four signed cones of
// ball_in_tet, which share psi: its coefficient (r^3/3 in the volume, r^2 in
// the sphere area) is the same in every cone, so the cones' psi angles, each
// taken with its cone's sign, make one product (at most 4 x 3 x 2 = 24
// angles: the coarse sum stays within 24 x 0.0711 = 1.71 rad < pi).
struct Sums {
  AngleSum phi;           // this cone's signed disc-bounded polar angles dphi [rad]
  AngleSum* psi;          // signed antiderivative differences of h/rho_edge [rad]
  double cone_sign = 1;   // this cone's sign in psi
  double area = 0;        // edge-bounded part of the area of T ∩ D [m^2]
};

// One disc-bounded interval [t1, t2] of an edge at distance p from F, with
// rho1, rho2 the distances from a of its end points: its dphi and dpsi (both
// in (0, pi), as t2 > t1 and t/rho(t) increases with t) join the sums.
inline void disc_interval(double t1, double rho1, double t2, double rho2, double p, double h,
                          double sigma, Sums& s) {
  s.phi.add(p * p + t1 * t2, p * (t2 - t1), sigma);
  s.psi->add(p * p * rho1 * rho2 + h * h * t1 * t2, h * p * (t2 * rho1 - t1 * rho2), sigma * s.cone_sign);
}

// Contribution of the signed triangle (F, P, Q); u = P - a, v = Q - a,
// lu = |u|, lv = |v|.
inline void edge_part(const Vec3& u, double lu, const Vec3& v, double lv, const Vec3& nhat,
                      double h, double r, double R2, Sums& s) {
  const Vec3 e = v - u;
  const double inv_L = 1.0 / norm(e);
  // Signed distance of F from the edge line: n.(P_F x e)/L = n.(u x v)/L (the
  // normal components of u, v drop out).
  const double cs = dot(nhat, cross(u, v)) * inv_L;
  if (cs == 0) return;  // F on the edge line: zero-area triangle
  const double sigma = cs > 0 ? 1.0 : -1.0;
  const double p = std::abs(cs);
  const double tP = dot(u, e) * inv_L;
  const double tQ = dot(v, e) * inv_L;
  const double tc2 = R2 - p * p;
  if (tc2 <= 0) {  // edge line misses the disc: all disc-bounded
    disc_interval(tP, lu, tQ, lv, p, h, sigma, s);
    return;
  }
  const double tc = std::sqrt(tc2);
  if (tP < -tc) disc_interval(tP, lu, std::min(tQ, -tc), tQ < -tc ? lv : r, p, h, sigma, s);
  if (tQ > tc) disc_interval(std::max(tP, tc), tP > tc ? lu : r, tQ, lv, p, h, sigma, s);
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
  AngleSum psi;
  Sums s{{}, &psi};
  edge_part(u, lu, v, lv, nhat, h, r, R2, s);
  edge_part(v, lv, w, lw, nhat, h, r, R2, s);
  edge_part(w, lw, u, lu, nhat, h, r, R2, s);

  const double phi = s.phi.value();
  const double omega_rem = std::clamp((h / r) * phi - psi.value(), 0.0, omega);
  const double area = std::max(s.area + 0.5 * R2 * phi, 0.0);
  const double vol = r3 / 3.0 * omega_rem + h * area / 3.0;
  return {std::clamp(vol, 0.0, std::min(vtet, omega * r3 / 3.0)), r2 * omega_rem};
}

VertexBallPart ball_in_tet(const Vec3& a, double r, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                           const Vec3& p3) {
  const Vec3 p[4] = {p0, p1, p2, p3};
  const double vol6 = std::abs(dot(p1 - p0, cross(p2 - p0, p3 - p0)));
  if (!(r > 0) || !(vol6 > 0)) return {};
  // The four cones of vertex_ball_in_tet from a, evaluated together: the
  // vertices' offsets and distances from a are computed once, the psi sums
  // of the cones that reach their face make one product, and so do the
  // solid angles Omega of those that do not (each 2 atan2(det, den), in
  // (0, 2 pi); both enter with r^3/3 and r^2). Per cone only its phi needs
  // an atan2 of its own.
  const Vec3 q[4] = {p0 - a, p1 - a, p2 - a, p3 - a};
  const double l[4] = {norm(q[0]), norm(q[1]), norm(q[2]), norm(q[3])};
  if (r >= std::max({l[0], l[1], l[2], l[3]})) return {vol6 / 6.0, 0.0};  // the ball contains the tet
  const double r2 = r * r, r3 = r2 * r;
  AngleSum psi, omega_short;  // omega_short: half the solid angles of the cones whose face the ball misses
  double volume = 0, surface = 0;
  for (int i = 0; i < 4; ++i) {
    const int ix = (i + 1) % 4, iy = (i + 2) % 4, iz = (i + 3) % 4;
    const Vec3 n = cross(p[iy] - p[ix], p[iz] - p[ix]);  // right-handed normal of the traversal x -> y -> z
    const double side_a = -dot(n, q[ix]), side_in = dot(n, p[i] - p[ix]);
    if (side_a == 0.0) continue;  // a on the face's plane: a flat cone
    const double sign = (side_a > 0) == (side_in > 0) ? 1.0 : -1.0;
    const Vec3 &u = q[ix], &v = q[iy], &w = q[iz];
    const double lu = l[ix], lv = l[iy], lw = l[iz];
    const double det = std::abs(side_a);  // |u.(v x w)|
    if (r >= std::max({lu, lv, lw})) {  // the ball contains the cone's tet
      volume += sign * det / 6.0;
      continue;
    }
    const double nn = norm(n);
    const double h = det / nn;
    if (r <= h) {  // the ball stays below the face's plane: Omega r^3/3, Omega r^2
      const double den = lu * lv * lw + dot(u, v) * lw + dot(u, w) * lv + dot(v, w) * lu;
      omega_short.add(den, det, sign);
      omega_short.add(den, det, sign);
      continue;
    }
    const Vec3 nhat = n / nn;
    const double R2 = (r - h) * (r + h);
    Sums s{{}, &psi, sign};
    edge_part(u, lu, v, lv, nhat, h, r, R2, s);
    edge_part(v, lv, w, lw, nhat, h, r, R2, s);
    edge_part(w, lw, u, lu, nhat, h, r, R2, s);
    const double phi = s.phi.value();
    const double area = std::max(s.area + 0.5 * R2 * phi, 0.0);
    volume += sign * (r3 / 3.0 * (h / r) * phi + h * area / 3.0);
    surface += sign * r2 * (h / r) * phi;
  }
  const double shared = omega_short.value() - psi.value();
  volume += r3 / 3.0 * shared;
  surface += r2 * shared;
  return {std::clamp(volume, 0.0, vol6 / 6.0), std::clamp(surface, 0.0, 4.0 * 3.141592653589793 * r * r)};
}

}  // namespace dfmdem::fluid

