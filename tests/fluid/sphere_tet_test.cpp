// vertex_ball_in_tet (exact ball ∩ tetrahedron at a vertex) against closed
// forms and an independent numerical integration.
//
// Reference (shares nothing with the closed form): for a sphere of radius rho
// about a centre p, the area inside a tetrahedron (4 half-spaces m.x <= c) is
//   S(rho) = rho ∫_{-rho}^{rho} Phi(z) dz        (Archimedes: dA = rho dphi dz),
// Phi(z) the angle of the latitude circle at height z that lies inside all
// four half-spaces (each half-space removes one arc, found with acos; the
// arcs' union is measured exactly). The ball volume is V(r) = ∫_0^r S(rho) drho.
// Both 1D integrals are split at every point where the integrand is not
// analytic (z: extremes of the plane circles and sphere ∩ edge-line points;
// rho: distances of p to the planes, edge lines and vertices); each piece is
// mapped by z = z0 + dz (3 s^2 - 2 s^3), which removes the square-root end
// singularities, and integrated by globally adaptive Gauss-Kronrod 7-15 to an
// estimated relative accuracy of 1e-11 (inner) and 1e-10 (outer); checked
// against a 50-digit evaluation it is good to ~1e-11 relative or better (see
// kRefRel for the tolerance).
#include "fluid/sphere_tet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

using namespace dfmdem;
using namespace dfmdem::fluid;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * kPi;

// ---- adaptive Gauss-Kronrod 7-15 ------------------------------------------------
constexpr double kXgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr double kWgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kWg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                           0.381830050505118944950369775488975,
                           0.417959183673469387755102040816327};

struct GK {
  double value, error;
};

template <class F>
GK gk15(const F& f, double lo, double hi) {
  const double c = 0.5 * (lo + hi), hw = 0.5 * (hi - lo);
  const double fc = f(c);
  double k = fc * kWgk[7], g = fc * kWg[3];
  for (int j = 0; j < 7; ++j) {
    const double x = hw * kXgk[j];
    const double s = f(c - x) + f(c + x);
    k += kWgk[j] * s;
    if (j % 2 == 1) g += kWg[j / 2] * s;
  }
  return {k * hw, std::abs(k - g) * hw};
}

// ∫ f over [brk.front(), brk.back()], brk sorted; each piece smooth inside,
// possibly with (x - x0)^{k/2} behaviour at its ends (removed by the map
// x = x0 + dx (3 s^2 - 2 s^3)). Globally adaptive (QUADPACK style): the
// interval with the largest error estimate is bisected until the summed
// estimate is below rel_tol times the integral (or max_intervals is reached),
// so round-off noise in tiny regions (near tangencies) costs nothing.
template <class F>
double integrate_pieces(const F& f, const std::vector<double>& brk, double rel_tol,
                        int max_intervals = 2000) {
  struct Interval {
    double x0, dx, lo, hi;
    GK est;
  };
  const auto eval = [&f](double x0, double dx, double lo, double hi) {
    return gk15(
        [&f, x0, dx](double s) { return f(x0 + dx * s * s * (3 - 2 * s)) * dx * 6 * s * (1 - s); },
        lo, hi);
  };
  const auto worse = [](const Interval& p, const Interval& q) { return p.est.error < q.est.error; };
  std::vector<Interval> heap;
  double value = 0, error = 0;
  for (std::size_t i = 0; i + 1 < brk.size(); ++i) {
    const double x0 = brk[i], dx = brk[i + 1] - brk[i];
    if (!(dx > 0)) continue;
    heap.push_back({x0, dx, 0.0, 1.0, eval(x0, dx, 0.0, 1.0)});
    value += heap.back().est.value;
    error += heap.back().est.error;
  }
  std::make_heap(heap.begin(), heap.end(), worse);
  while (!heap.empty() && error > rel_tol * std::abs(value) &&
         static_cast<int>(heap.size()) < max_intervals) {
    std::pop_heap(heap.begin(), heap.end(), worse);
    const Interval w = heap.back();
    heap.pop_back();
    const double mid = 0.5 * (w.lo + w.hi);
    const Interval a{w.x0, w.dx, w.lo, mid, eval(w.x0, w.dx, w.lo, mid)};
    const Interval b{w.x0, w.dx, mid, w.hi, eval(w.x0, w.dx, mid, w.hi)};
    value += a.est.value + b.est.value - w.est.value;
    error += a.est.error + b.est.error - w.est.error;
    heap.push_back(a);
    std::push_heap(heap.begin(), heap.end(), worse);
    heap.push_back(b);
    std::push_heap(heap.begin(), heap.end(), worse);
  }
  double sum = 0;
  for (const auto& iv : heap) sum += iv.est.value;
  return sum;
}

void sort_unique(std::vector<double>& v, double lo, double hi) {
  for (double& x : v) x = std::clamp(x, lo, hi);
  v.push_back(lo);
  v.push_back(hi);
  std::sort(v.begin(), v.end());
  const double eps = 1e-14 * (hi - lo);
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > eps) out.push_back(x);
  out.back() = hi;
  v = out;
}

// ---- reference: sphere / ball about p inside a tetrahedron ---------------------
struct RefTet {
  std::array<Vec3, 4> x;
  std::array<Vec3, 4> m;  // outward unit normals
  std::array<double, 4> c;
  Vec3 e1, e2, e3;  // generic frame (no face normal along e3)

  RefTet(const Vec3& a, const Vec3& b, const Vec3& cc, const Vec3& d) : x{a, b, cc, d} {
    for (int l = 0; l < 4; ++l) {
      const Vec3 &p0 = x[(l + 1) % 4], &p1 = x[(l + 2) % 4], &p2 = x[(l + 3) % 4];
      Vec3 n = cross(p1 - p0, p2 - p0);
      n = n / norm(n);
      if (dot(n, x[l] - p0) > 0) n = -n;
      m[l] = n;
      c[l] = dot(n, p0);
    }
    e3 = Vec3{0.2718281828, 0.5772156649, 0.7071067812};
    e3 = e3 / norm(e3);
    e1 = cross(e3, Vec3{1, 0, 0});
    e1 = e1 / norm(e1);
    e2 = cross(e3, e1);
  }

  // Area of the sphere |y - p| = rho inside the tet.
  double sphere_area(const Vec3& p, double rho) const {
    if (!(rho > 0)) return 0;
    double m1[4], m2[4], m3[4], off[4];
    for (int l = 0; l < 4; ++l) {
      m1[l] = dot(m[l], e1);
      m2[l] = dot(m[l], e2);
      m3[l] = dot(m[l], e3);
      off[l] = c[l] - dot(m[l], p);  // signed distance p -> plane (>0 inside)
    }
    const auto phi = [&](double z) {
      const double rxy = std::sqrt(std::max(0.0, rho * rho - z * z));
      double lo[8], hi[8];
      int k = 0;
      for (int l = 0; l < 4; ++l) {
        const double A = rxy * m1[l], B = rxy * m2[l], C = off[l] - z * m3[l];
        const double M = std::hypot(A, B);
        if (C >= M) continue;     // whole circle allowed
        if (C <= -M) return 0.0;  // whole circle outside
        const double al = std::acos(C / M), ph0 = std::atan2(B, A);
        double l0 = std::fmod(ph0 - al, kTwoPi);
        if (l0 < 0) l0 += kTwoPi;
        const double h0 = l0 + 2 * al;
        if (h0 > kTwoPi) {
          lo[k] = l0, hi[k++] = kTwoPi;
          lo[k] = 0, hi[k++] = h0 - kTwoPi;
        } else {
          lo[k] = l0, hi[k++] = h0;
        }
      }
      if (k == 0) return kTwoPi;
      for (int i = 1; i < k; ++i)  // insertion sort by lo
        for (int j = i; j > 0 && lo[j] < lo[j - 1]; --j)
          std::swap(lo[j], lo[j - 1]), std::swap(hi[j], hi[j - 1]);
      double covered = 0, cl = lo[0], ch = hi[0];
      for (int i = 1; i < k; ++i) {
        if (lo[i] <= ch) {
          ch = std::max(ch, hi[i]);
        } else {
          covered += ch - cl;
          cl = lo[i], ch = hi[i];
        }
      }
      covered += ch - cl;
      return std::max(0.0, kTwoPi - covered);
    };
    std::vector<double> brk;
    for (int l = 0; l < 4; ++l) {
      const double del = off[l];
      if (std::abs(del) < rho) {
        const double rc = std::sqrt(rho * rho - del * del);
        const double sn = std::sqrt(std::max(0.0, 1 - m3[l] * m3[l]));
        // The plane's circle has its centre at p + del m: z = del m3 ± rc sqrt(1 - m3^2).
        brk.push_back(del * m3[l] + rc * sn);
        brk.push_back(del * m3[l] - rc * sn);
      }
    }
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const Vec3 q = x[i] - p, e = x[j] - x[i];
        const double A = dot(e, e), B = 2 * dot(q, e), C = dot(q, q) - rho * rho;
        const double disc = B * B - 4 * A * C;
        if (disc < 0) continue;
        for (double sg : {-1.0, 1.0}) {
          const double t = (-B + sg * std::sqrt(disc)) / (2 * A);
          brk.push_back(dot(e3, q + t * e));
        }
      }
    sort_unique(brk, -rho, rho);
    return rho * integrate_pieces(phi, brk, 1e-11);
  }

  // Volume of the ball |y - p| <= r inside the tet.
  double ball_volume(const Vec3& p, double r) const {
    if (!(r > 0)) return 0;
    std::vector<double> brk;
    for (int l = 0; l < 4; ++l) brk.push_back(std::abs(c[l] - dot(m[l], p)));
    for (int i = 0; i < 4; ++i) {
      brk.push_back(norm(x[i] - p));
      for (int j = i + 1; j < 4; ++j) {
        const Vec3 q = p - x[i], e = x[j] - x[i];
        brk.push_back(norm(cross(q, e)) / norm(e));
      }
    }
    sort_unique(brk, 0.0, r);
    return integrate_pieces([&](double rho) { return sphere_area(p, rho); }, brk, 1e-10);
  }
};

// ---- helpers ---------------------------------------------------------------------
// Solid angle at a by Girard's theorem (sum of the dihedral angles at the
// three edges through a, minus pi): independent of Van Oosterom & Strackee.
double girard_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 e[3] = {b - a, c - a, d - a};
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 k = e[i] / norm(e[i]);
    const Vec3 p = e[(i + 1) % 3] - dot(e[(i + 1) % 3], k) * k;
    const Vec3 q = e[(i + 2) % 3] - dot(e[(i + 2) % 3], k) * k;
    sum += std::atan2(norm(cross(p, q)), dot(p, q));
  }
  return sum - kPi;
}

double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return std::abs(dot(b - a, cross(c - a, d - a))) / 6.0;
}

double height(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 n = cross(c - b, d - b);
  return std::abs(dot(n, a - b)) / norm(n);
}

double max_vertex_distance(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return std::max({norm(b - a), norm(c - a), norm(d - a)});
}

double max_edge(const std::array<Vec3, 4>& x) {
  double m = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) m = std::max(m, norm(x[i] - x[j]));
  return m;
}

// Foot of the perpendicular from a on the plane of (b, c, d) is inside the triangle?
bool foot_inside(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 n = cross(c - b, d - b);
  const Vec3 f = a - dot(n, a - b) / dot(n, n) * n;
  const double s1 = dot(n, cross(c - b, f - b)), s2 = dot(n, cross(d - c, f - c)),
               s3 = dot(n, cross(b - d, f - d));
  return s1 >= 0 && s2 >= 0 && s3 >= 0;
}

struct Worst {
  double vol = 0, surf = 0;
  void report(const char* what) const {
    std::printf("[ %s ] worst error vs reference: volume %.3e, surface %.3e (relative)\n", what,
                vol, surf);
  }
};

// Van Oosterom & Strackee solid angle at a, for the bound checks (the same
// formula as the implementation's, so the bounds hold to round-off).
double vo_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double lu = norm(u), lv = norm(v), lw = norm(w);
  return 2 * std::atan2(std::abs(dot(u, cross(v, w))),
                        lu * lv * lw + dot(u, v) * lw + dot(u, w) * lv + dot(v, w) * lu);
}

// Tolerance against the reference: relative 1e-9 (the reference itself is
// good to ~1e-12 relative, but only to ~1e-14 absolute of the scale of the
// integrands), where results below 1e-4 of their natural scale (Omega r^2 for
// the surface, min(V_tet, Omega r^3 / 3) for the volume) are measured
// against 1e-4 of that scale instead (i.e. absolutely, to 1e-13 of it).
constexpr double kRefRel = 1e-9;
constexpr double kRefFloor = 1e-4;

// Compares vertex_ball_in_tet with the reference for one (tet, r); records the
// errors in the metric above.
void compare(const std::array<Vec3, 4>& x, double r, Worst& worst) {
  const RefTet ref(x[0], x[1], x[2], x[3]);
  const VertexBallPart got = vertex_ball_in_tet(x[0], x[1], x[2], x[3], r);
  const double vref = ref.ball_volume(x[0], r), sref = ref.sphere_area(x[0], r);
  const double om = vo_solid_angle(x[0], x[1], x[2], x[3]);
  const double vnat = std::min(tet_volume(x[0], x[1], x[2], x[3]), om * r * r * r / 3.0);
  const double vscale = std::max(std::abs(vref), kRefFloor * vnat);
  const double sscale = std::max(std::abs(sref), kRefFloor * om * r * r);
  const double ev = std::abs(got.volume - vref) / vscale,
               es = std::abs(got.surface - sref) / sscale;
  worst.vol = std::max(worst.vol, ev);
  worst.surf = std::max(worst.surf, es);
  EXPECT_LE(ev, kRefRel) << "r " << r << " volume " << got.volume << " ref " << vref;
  EXPECT_LE(es, kRefRel) << "r " << r << " surface " << got.surface << " ref " << sref;
}

void check_bounds(const std::array<Vec3, 4>& x, double r) {
  const VertexBallPart got = vertex_ball_in_tet(x[0], x[1], x[2], x[3], r);
  const double om = vo_solid_angle(x[0], x[1], x[2], x[3]);
  const double vt = tet_volume(x[0], x[1], x[2], x[3]);
  const double slack = 1 + 1e-14;
  EXPECT_GE(got.volume, 0.0);
  EXPECT_GE(got.surface, 0.0);
  EXPECT_LE(got.volume, std::min(vt, om * r * r * r / 3.0) * slack);
  EXPECT_LE(got.surface, om * r * r * slack);
}

std::array<Vec3, 4> regular_tet() {
  return {Vec3{1, 1, 1}, Vec3{1, -1, -1}, Vec3{-1, 1, -1}, Vec3{-1, -1, 1}};
}
std::array<Vec3, 4> corner_tet() {
  return {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
}

std::vector<std::array<Vec3, 4>> sample_tets() {
  return {regular_tet(),
          corner_tet(),
          {Vec3{0.1, 0.2, 0.3}, Vec3{1.3, 0.1, -0.2}, Vec3{0.4, 1.1, 0.5}, Vec3{-0.3, 0.2, 1.4}},
          // obtuse at a: foot outside the opposite face
          {Vec3{0, 0, 0.3}, Vec3{1, 0, 0}, Vec3{2, 1, 0}, Vec3{1.5, -1, 0}}};
}

}  // namespace

TEST(SphereTet, TinyRadiusIsConeSector) {
  for (const auto& x : sample_tets()) {
    for (int k = 0; k < 4; ++k) {  // every vertex as a (also the other orientation)
      const Vec3 &a = x[k], &b = x[(k + 1) % 4], &c = x[(k + 2) % 4], &d = x[(k + 3) % 4];
      const double om = girard_solid_angle(a, b, c, d);
      const double h = height(a, b, c, d);
      for (double r : {1e-9 * h, 1e-3 * h, 0.5 * h, h}) {
        const VertexBallPart p = vertex_ball_in_tet(a, b, c, d, r);
        EXPECT_NEAR(p.volume, om * r * r * r / 3.0, 1e-12 * om * r * r * r / 3.0);
        EXPECT_NEAR(p.surface, om * r * r, 1e-12 * om * r * r);
        const VertexBallPart q = vertex_ball_in_tet(a, c, b, d, r);  // other orientation
        EXPECT_NEAR(q.volume, p.volume, 1e-14 * p.volume);
        EXPECT_NEAR(q.surface, p.surface, 1e-14 * p.surface);
      }
      // Just past the plane the clipped closed form must join the sector
      // continuously: what it cuts is at most the cap beyond the plane,
      // pi (r - h)^2 (2 r + h) / 3 and 2 pi r (r - h).
      const double r = h * (1 + 1e-10);
      const VertexBallPart p = vertex_ball_in_tet(a, b, c, d, r);
      EXPECT_NEAR(p.volume, om * r * r * r / 3.0,
                  kPi * (r - h) * (r - h) * (2 * r + h) / 3.0 + 1e-12 * om * r * r * r);
      EXPECT_NEAR(p.surface, om * r * r, 2 * kPi * r * (r - h) + 1e-12 * om * r * r);
      EXPECT_LE(p.surface, om * r * r * (1 + 1e-12));
    }
  }
}

TEST(SphereTet, ZeroAndDegenerate) {
  const auto x = corner_tet();
  EXPECT_EQ(vertex_ball_in_tet(x[0], x[1], x[2], x[3], 0.0).volume, 0.0);
  EXPECT_EQ(vertex_ball_in_tet(x[0], x[1], x[2], x[3], -1.0).surface, 0.0);
  EXPECT_EQ(vertex_ball_in_tet(x[0], x[1], x[2], x[3], std::nan("")).volume, 0.0);
  // Flat: a in the plane of (b, c, d), inside and outside the triangle; and a
  // repeated vertex.
  for (const Vec3& a : {Vec3{0.2, 0.2, 0}, Vec3{2, 2, 0}}) {
    const VertexBallPart p =
        vertex_ball_in_tet(a, Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, 0.7);
    EXPECT_EQ(p.volume, 0.0);
    EXPECT_EQ(p.surface, 0.0);
  }
  EXPECT_EQ(vertex_ball_in_tet(x[0], x[1], x[1], x[3], 0.5).volume, 0.0);
}

TEST(SphereTet, BallContainingTheTetIsTheTet) {
  for (const auto& x : sample_tets()) {
    for (int k = 0; k < 4; ++k) {
      const Vec3 &a = x[k], &b = x[(k + 1) % 4], &c = x[(k + 2) % 4], &d = x[(k + 3) % 4];
      const double vt = tet_volume(a, b, c, d), rm = max_vertex_distance(a, b, c, d);
      for (double r : {rm, rm * (1 + 1e-12), 1.5 * rm, 1e3 * rm}) {
        const VertexBallPart p = vertex_ball_in_tet(a, b, c, d, r);
        EXPECT_NEAR(p.volume, vt, 1e-12 * vt);
        EXPECT_EQ(p.surface, 0.0);
      }
      // Just inside the farthest vertex, the clipped closed form is as close.
      const double r = rm * (1 - 1e-12);
      const VertexBallPart p = vertex_ball_in_tet(a, b, c, d, r);
      EXPECT_NEAR(p.volume, vt, 1e-9 * vt);
      EXPECT_NEAR(p.surface, 0.0, 1e-9 * rm * rm);
    }
  }
}

TEST(SphereTet, RegularAndCornerSweepMatchIntegration) {
  for (int which = 0; which < 2; ++which) {
    const auto x = which == 0 ? regular_tet() : corner_tet();
    Worst worst;
    const double rm = max_vertex_distance(x[0], x[1], x[2], x[3]);
    for (int i = 1; i <= 30; ++i) {  // r from rm/30 to 1.1 rm, through h and the edge distances
      const double r = 1.1 * rm * i / 30.0;
      compare(x, r, worst);
      check_bounds(x, r);
    }
    worst.report(which == 0 ? "regular tet" : "corner tet");
  }
}

TEST(SphereTet, RandomTetsIncludingSliversAndObtuse) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const auto rnd_point = [&] { return Vec3{U(rng), U(rng), U(rng)}; };
  Worst worst[3];
  int foot_outside = 0;
  for (int it = 0; it < 200; ++it) {
    std::array<Vec3, 4> x;
    const int kind = it % 3;  // 0: random, 1: sliver, 2: obtuse at a (foot outside T)
    do {
      for (auto& p : x) p = rnd_point();
      if (kind == 1) {
        // Move one vertex (a itself or another) to within 1e-3 (times the
        // size) of the plane of the other three.
        const int k = static_cast<int>(U(rng) * 4) % 4;
        const Vec3 &p0 = x[(k + 1) % 4], &p1 = x[(k + 2) % 4], &p2 = x[(k + 3) % 4];
        const Vec3 n = cross(p1 - p0, p2 - p0) / norm(cross(p1 - p0, p2 - p0));
        const double off = (U(rng) < 0.5 ? -1 : 1) * 1e-3 * max_edge(x) * (0.01 + 0.99 * U(rng));
        x[k] = x[k] - dot(x[k] - p0, n) * n + off * n;
      } else if (kind == 2) {
        // a above a point of the plane of (b, c, d) outside the triangle.
        const Vec3 &b = x[1], &c = x[2], &d = x[3];
        // Barycentric weights (wb, wc, wd), wb < 0.
        const double wb = -0.2 - 1.5 * U(rng), wc = U(rng) * (1 - wb), wd = 1 - wb - wc;
        const Vec3 f = wb * b + wc * c + wd * d;
        const Vec3 n = cross(c - b, d - b) / norm(cross(c - b, d - b));
        x[0] = f + (0.05 + 0.5 * U(rng)) * max_edge(x) * n;
      }
    } while (tet_volume(x[0], x[1], x[2], x[3]) < 1e-9 * std::pow(max_edge(x), 3) ||
             (kind == 2 && foot_inside(x[0], x[1], x[2], x[3])));
    if (!foot_inside(x[0], x[1], x[2], x[3])) ++foot_outside;
    const double r = 1.5 * max_edge(x) * U(rng);
    compare(x, r, worst[kind]);
    check_bounds(x, r);
  }
  worst[0].report("random");
  worst[1].report("slivers");
  worst[2].report("obtuse");
  EXPECT_GE(foot_outside, 67);
}

TEST(SphereTet, FourSubTetsAddUpToTheBall) {
  const std::array<Vec3, 4> big = {Vec3{0, 0, 0}, Vec3{2.1, 0.1, 0}, Vec3{0.3, 1.9, 0.2},
                                   Vec3{0.4, 0.5, 2.2}};
  const RefTet ref(big[0], big[1], big[2], big[3]);
  for (const Vec3& a : {Vec3{0.6, 0.55, 0.6}, Vec3{0.2, 0.15, 0.1}}) {
    double amin = 1e300;  // distance of a to the nearest face
    for (int l = 0; l < 4; ++l) {
      const Vec3 &b = big[(l + 1) % 4], &c = big[(l + 2) % 4], &d = big[(l + 3) % 4];
      amin = std::min(amin, height(a, b, c, d));
    }
    const auto sum = [&](double r) {
      VertexBallPart s;
      for (int l = 0; l < 4; ++l) {
        const VertexBallPart p =
            vertex_ball_in_tet(a, big[(l + 1) % 4], big[(l + 2) % 4], big[(l + 3) % 4], r);
        s.volume += p.volume;
        s.surface += p.surface;
      }
      return s;
    };
    // Ball inside the big tet: the whole ball.
    for (double r : {0.3 * amin, amin}) {
      const VertexBallPart s = sum(r);
      EXPECT_NEAR(s.volume, 4.0 / 3.0 * kPi * r * r * r, 1e-12 * 4.0 / 3.0 * kPi * r * r * r);
      EXPECT_NEAR(s.surface, 4.0 * kPi * r * r, 1e-12 * 4.0 * kPi * r * r);
    }
    // Ball crossing faces, edges, vertices, up to containing the big tet.
    Worst worst;
    for (int i = 1; i <= 12; ++i) {
      const double r = amin + (3.0 - amin) * i / 12.0;
      const VertexBallPart s = sum(r);
      const double vref = ref.ball_volume(a, r), sref = ref.sphere_area(a, r);
      const double ev = std::abs(s.volume - vref) / std::max(vref, 1e-12 * r * r * r);
      const double es = std::abs(s.surface - sref) / std::max(sref, 1e-12 * r * r);
      worst.vol = std::max(worst.vol, ev);
      worst.surf = std::max(worst.surf, es);
      EXPECT_LE(ev, kRefRel) << "r " << r;
      EXPECT_LE(es, kRefRel) << "r " << r;
    }
    worst.report("4 sub-tets");
  }
}

// ball_in_tet: a ball about any point, inside or outside the tetrahedron
// (the signed sum of the cones from it to the four faces), against the
// reference integration; the cases of the mesh's walk (centre beyond one
// face, beyond an edge, beyond a vertex; ball meeting the tet or missing it).
TEST(SphereTet, BallAboutAnyPointMatchesIntegration) {
  const std::array<Vec3, 4> t = {Vec3{0, 0, 0}, Vec3{2.1, 0.1, 0}, Vec3{0.3, 1.9, 0.2}, Vec3{0.4, 0.5, 2.2}};
  const RefTet ref(t[0], t[1], t[2], t[3]);
  const Vec3 inside{0.6, 0.55, 0.6};
  const Vec3 beyond_face{0.8, 0.7, -0.4}, beyond_edge{1.4, 1.4, -0.3}, beyond_vertex{-0.4, -0.3, -0.3};
  Worst worst;
  for (const Vec3& a : {inside, beyond_face, beyond_edge, beyond_vertex}) {
    for (int i = 1; i <= 10; ++i) {
      const double r = 0.3 * i;
      const VertexBallPart got = ball_in_tet(a, r, t[0], t[1], t[2], t[3]);
      const double vref = ref.ball_volume(a, r), sref = ref.sphere_area(a, r);
      // The metric of compare(), the natural scales being the whole ball and
      // sphere (the four cones' round-off where the ball barely meets the tet).
      const double ev = std::abs(got.volume - vref) / std::max(vref, kRefFloor * 4.0 / 3.0 * kPi * r * r * r);
      const double es = std::abs(got.surface - sref) / std::max(sref, kRefFloor * 4.0 * kPi * r * r);
      worst.vol = std::max(worst.vol, ev);
      worst.surf = std::max(worst.surf, es);
      EXPECT_LE(ev, kRefRel) << "centre (" << a.x << ", " << a.y << ", " << a.z << ") r " << r;
      EXPECT_LE(es, kRefRel) << "centre (" << a.x << ", " << a.y << ", " << a.z << ") r " << r;
    }
  }
  worst.report("any centre");
  // A ball that misses the tetrahedron: nothing (to round-off).
  const VertexBallPart miss = ball_in_tet(Vec3{5, 5, 5}, 1.0, t[0], t[1], t[2], t[3]);
  EXPECT_LT(miss.volume, 1e-14);
  EXPECT_LT(miss.surface, 1e-14);
}

// ball_in_tet evaluates its four cones together (shared offsets, one
// product of angles for their psi sums and one for the solid angles of the
// cones that miss their face). Against the cones one by one
// (vertex_ball_in_tet, its own atan2 per angle), on 20,000 random cases:
// regular and sliver tetrahedra, centres inside and out, balls from a
// fraction of the tet to beyond it. The two agree to round-off.
TEST(SphereTet, FourConesTogetherEqualTheConesOneByOne) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const auto orient = [](const Vec3& x, const Vec3& y, const Vec3& z, const Vec3& w) {
    return dot(y - x, cross(z - x, w - x));
  };
  double worst_v = 0, worst_s = 0;
  int met = 0;
  for (int k = 0; k < 20000; ++k) {
    std::array<Vec3, 4> t;
    for (auto& p : t) p = Vec3{U(rng), U(rng), U(rng)};
    if (k % 4 == 0) {  // a sliver: the fourth vertex within 1e-3 of the others' plane
      const Vec3 n = cross(t[1] - t[0], t[2] - t[0]);
      const Vec3 nh = n / norm(n);
      t[3] = t[3] - nh * (dot(t[3] - t[0], nh) - 1e-3 * U(rng));
    }
    const Vec3 a{1.2 * U(rng), 1.2 * U(rng), 1.2 * U(rng)};
    const double r = 0.05 + 1.5 * (0.5 + 0.5 * U(rng));
    const VertexBallPart got = ball_in_tet(a, r, t[0], t[1], t[2], t[3]);
    VertexBallPart ref;
    for (int i = 0; i < 4; ++i) {
      const Vec3 &x = t[(i + 1) % 4], &y = t[(i + 2) % 4], &z = t[(i + 3) % 4];
      const double side_a = orient(x, y, z, a), side_in = orient(x, y, z, t[i]);
      if (side_a == 0.0) continue;
      const double sign = (side_a > 0) == (side_in > 0) ? 1.0 : -1.0;
      const VertexBallPart cone = vertex_ball_in_tet(a, x, y, z, r);
      ref.volume += sign * cone.volume;
      ref.surface += sign * cone.surface;
    }
    const double vtet = std::abs(orient(t[0], t[1], t[2], t[3])) / 6.0;
    ref.volume = std::clamp(ref.volume, 0.0, vtet);
    ref.surface = std::clamp(ref.surface, 0.0, 4.0 * kPi * r * r);
    const double ev = std::abs(got.volume - ref.volume) / (4.0 / 3.0 * kPi * r * r * r);
    const double es = std::abs(got.surface - ref.surface) / (4.0 * kPi * r * r);
    worst_v = std::max(worst_v, ev);
    worst_s = std::max(worst_s, es);
    met += ref.volume > 1e-6 * vtet && ref.volume < (1 - 1e-6) * vtet;
    ASSERT_LE(ev, 1e-12) << "case " << k;
    ASSERT_LE(es, 1e-12) << "case " << k;
  }
  EXPECT_GT(met, 5000);  // most cases cut the tetrahedron (neither empty nor whole)
  std::printf("four cones together vs one by one: worst %.2e (volume), %.2e (surface), of the ball's; %d cutting\n",
              worst_v, worst_s, met);
}
