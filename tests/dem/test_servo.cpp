// Servo walls (issue 15, V12's mechanics): stress-controlled walls reach and
// hold their target. On a simple cubic lattice of equal spheres the
// equilibrium is known in closed form: every column carries sigma (2r)^2,
// so each of its m - 1 sphere contacts and its two wall contacts closes by
// delta = sigma (2r)^2 / k (k the series stiffness k_n / 2), and the platen
// stops at 2 r m - (m + 1) delta. On a random packing in a cylinder the
// servo must hold the top and the mantle at the target stress.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem/servo.hpp"
#include "helpers.hpp"

namespace dfmdem {
namespace {

constexpr double kR = 1e-3;    // sphere radius [m]
constexpr double kKn = 1e6;    // particle stiffness [N/m]: series 5e5 N/m per contact
constexpr double kStress = 1e4;  // target [Pa]

struct Held {
  double axial = 0, lateral_x = 0, lateral_y = 0;  // means over the last window [Pa]
  double top = 0, width_x = 0, width_y = 0;        // final platen height and box widths [m]
};

// n x n x m lattice touching the base and the sides at zero overlap; the
// top platen starts `gap` above the lattice.
DemEngine lattice(int n, int m, double gap) {
  DemEngine e;
  // Frictionless: with friction the moving walls' shear springs would carry
  // part of the load and the closed form would not hold.
  e.materials = {test::material(kKn, 0.5 * kKn, 0.0, 0.3)};
  const double w = 2 * kR * n;
  e.walls = make_box({0, 0, 0}, {w, w, 2 * kR * m + gap}, 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < m; ++k) e.particles.add({kR * (2 * i + 1), kR * (2 * j + 1), kR * (2 * k + 1)}, kR, 2650, 0);
  e.settings.gravity = {0, 0, 0};
  e.settings.damping_fraction = 0.05;
  e.settings.dt = 0;
  e.prepare();
  return e;
}

const PlaneGeom& plane_of(const DemEngine& e, const char* name) {
  for (const Wall& w : e.walls)
    if (w.name == name) return std::get<PlaneGeom>(w.geom);
  throw std::runtime_error(name);
}

Held hold(DemEngine& e, const ServoSettings& s, double t_end, double window) {
  WallServo servo(e, s);
  Held h;
  std::size_t n = 0;
  while (e.time() < t_end) {
    const ServoReading r = servo.update(e);
    if (e.time() > t_end - window) {
      h.axial += r.axial;
      h.lateral_x += r.lateral_x;
      h.lateral_y += r.lateral_y;
      ++n;
    }
    e.step();
  }
  h.axial /= static_cast<double>(n);
  h.lateral_x /= static_cast<double>(n);
  h.lateral_y /= static_cast<double>(n);
  h.top = plane_of(e, "zmax").point.z;
  h.width_x = plane_of(e, "xmax").point.x - plane_of(e, "xmin").point.x;
  h.width_y = plane_of(e, "ymax").point.y - plane_of(e, "ymin").point.y;
  return h;
}

TEST(Servo, TopPlatenReachesTheLatticeEquilibrium) {
  const int n = 3, m = 4;
  DemEngine e = lattice(n, m, 0.1e-3);
  ServoSettings s;
  s.axial_stress = kStress;
  s.max_speed = 0.02;
  const Held h = hold(e, s, 0.03, 0.005);
  const double delta = kStress * 4 * kR * kR / (0.5 * kKn);
  const double top = 2 * kR * m - (m + 1) * delta;
  std::printf("K0 lattice: axial %.6g Pa (target %.6g), platen at %.9g m (closed form %.9g m, compression %.3g m)\n",
              h.axial, kStress, h.top, top, (m + 1) * delta);
  EXPECT_NEAR(h.axial / kStress, 1.0, 0.02);
  EXPECT_NEAR(h.top, top, 0.02 * (m + 1) * delta);
  EXPECT_NEAR(h.width_x, 2 * kR * n, 1e-15);  // the sides stay (K0)
}

TEST(Servo, IsotropicBoxReachesTheLatticeEquilibriumOnEveryAxis) {
  const int n = 3, m = 3;
  DemEngine e = lattice(n, m, 0.05e-3);
  ServoSettings s;
  s.axial_stress = s.lateral_stress = kStress;
  s.max_speed = 0.02;
  const Held h = hold(e, s, 0.03, 0.005);
  const double delta = kStress * 4 * kR * kR / (0.5 * kKn);
  const double side = 2 * kR * n - (n + 1) * delta;
  std::printf("isotropic lattice: axial %.6g, lateral x %.6g, y %.6g Pa; width %.9g m (closed form %.9g m)\n", h.axial,
              h.lateral_x, h.lateral_y, h.width_x, side);
  EXPECT_NEAR(h.axial / kStress, 1.0, 0.02);
  EXPECT_NEAR(h.lateral_x / kStress, 1.0, 0.02);
  EXPECT_NEAR(h.lateral_y / kStress, 1.0, 0.02);
  EXPECT_NEAR(h.width_x, side, 0.02 * (n + 1) * delta);
  EXPECT_NEAR(h.width_y, side, 0.02 * (n + 1) * delta);
  EXPECT_NEAR(h.top, 2 * kR * m - (m + 1) * delta, 0.02 * (m + 1) * delta);
}

TEST(Servo, CylinderHoldsTopAndMantleOnARandomPacking) {
  DemEngine e;
  e.materials = {test::material(kKn, 0.5 * kKn, 0.3, 0.3)};
  const double R = 6e-3, H = 12e-3;
  e.walls = {make_plane("zmin", {0, 0, 0}, {0, 0, 1}, 0), make_plane("zmax", {0, 0, H}, {0, 0, -1}, 0),
             make_cylinder("mantle", {0, 0, 0}, {0, 0, 1}, R, 0)};
  // Random spheres in the inscribed box, then the servo packs them.
  const double a = R / std::sqrt(2.0);
  test::random_spheres(e, 120, 0.7e-3, 0.9e-3, {-a, -a, 0}, {a, a, H}, 7);
  e.settings.gravity = {0, 0, -9.81};
  e.settings.damping_fraction = 0.05;
  e.settings.dt = 0;
  e.prepare();
  ServoSettings s;
  s.axial_stress = s.lateral_stress = kStress;
  s.max_speed = 0.05;
  WallServo servo(e, s);
  double axial = 0, lateral = 0;
  std::size_t n = 0;
  const double t_end = 0.25, window = 0.01;
  while (e.time() < t_end) {
    const ServoReading r = servo.update(e);
    if (e.time() > t_end - window) {
      axial += r.axial;
      lateral += r.lateral;
      ++n;
    }
    e.step();
  }
  axial /= static_cast<double>(n);
  lateral /= static_cast<double>(n);
  const double Rn = std::get<CylinderGeom>(e.walls[2].geom).radius;
  std::printf("cylinder: axial %.6g Pa, lateral %.6g Pa over the last %.3g s; radius %.6g mm, height %.6g mm\n", axial,
              lateral, window, 1e3 * Rn, 1e3 * std::get<PlaneGeom>(e.walls[1].geom).point.z);
  EXPECT_NEAR(axial / kStress, 1.0, 0.02);
  EXPECT_NEAR(lateral / kStress, 1.0, 0.02);
  EXPECT_LT(Rn, R);  // the mantle closed in
}

std::size_t wall_index(const DemEngine& e, const char* name) {
  for (std::size_t k = 0; k < e.walls.size(); ++k)
    if (e.walls[k].name == name) return k;
  throw std::runtime_error(name);
}

// A specimen that moves away from its platen (the lattice on a base that
// sinks at u, after the platen reached equilibrium): the proportional law
// alone lags it by the stress error u / G, G = alpha A / (k_sum dt) from the
// platen's contact stiffness (dem/servo.hpp); with the feed-forward the
// platen moves with the grains it touches (DemEngine::wall_contact_speeds
// reads -u: they move away from it) and holds the target.
TEST(Servo, FeedForwardHoldsTheStressOnASpecimenMovingAway) {
  const double u = 1e-3;  // [m/s]
  double error[2] = {0, 0};
  for (int ff = 0; ff < 2; ++ff) {
    DemEngine e = lattice(3, 4, 0.1e-3);
    ServoSettings s;
    s.axial_stress = kStress;
    s.max_speed = 0.02;
    s.feed_forward = ff == 1;
    WallServo servo(e, s);
    const std::size_t top = wall_index(e, "zmax"), base = wall_index(e, "zmin");
    std::vector<std::uint8_t> platen(e.walls.size(), 0);
    platen[top] = 1;
    double axial = 0, grains = 0, stiffness = 0;
    std::size_t n = 0;
    const double t_sink = 0.03, t_end = 0.05, window = 0.005;
    while (e.time() < t_end) {
      if (e.time() >= t_sink) e.walls[base].velocity = {0, 0, -u};
      const ServoReading r = servo.update(e);
      if (e.time() > t_end - window) {
        axial += r.axial;
        grains += e.wall_contact_speeds(platen)[top];
        stiffness += e.walls[top].stiffness;
        ++n;
      }
      e.step();
    }
    axial /= static_cast<double>(n);
    grains /= static_cast<double>(n);
    stiffness /= static_cast<double>(n);
    const double area = 36 * kR * kR;
    const double lag = u * stiffness * e.dt() / (s.alpha * area);  // u / G [Pa]
    error[ff] = axial / kStress - 1;
    std::printf("base sinking at %.3g m/s, feed-forward %s: axial %.6g Pa (target %.6g; u / G = %.6g Pa), grains' "
                "speed towards the platen %.6g m/s\n",
                u, ff ? "on" : "off", axial, kStress, lag, grains);
    EXPECT_NEAR(grains, -u, 0.01 * u);
    if (ff == 0) EXPECT_NEAR((kStress - axial) / lag, 1.0, 0.1);  // the proportional law's lag
  }
  EXPECT_LT(error[0], -0.05);               // without: more than 5 % low (u / G: 10 %)
  EXPECT_NEAR(error[1], 0.0, 0.02);         // with: within V12's 2 %
}

TEST(Servo, MissingWallsAndBadSettingsAreNamed) {
  DemEngine e;
  e.materials = {test::material(kKn, 0.5 * kKn, 0.3)};
  e.walls = {make_plane("zmin", {0, 0, 0}, {0, 0, 1}, 0)};
  ServoSettings s;
  s.axial_stress = kStress;
  try {
    WallServo servo(e, s);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("zmax"), std::string::npos) << err.what();
  }
  e.walls = make_box({0, 0, 0}, {1e-2, 1e-2, 1e-2}, 0);
  s.alpha = 1.5;
  EXPECT_THROW(WallServo(e, s), std::invalid_argument);
  s.alpha = 0.5;
  s.follow = 1e-3;
  s.feed_forward = true;  // the two would count the grains' motion twice
  EXPECT_THROW(WallServo(e, s), std::invalid_argument);
}

}  // namespace
}  // namespace dfmdem
