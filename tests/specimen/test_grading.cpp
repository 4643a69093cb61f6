// Grading sampler (issue 3): the sampled mass distribution matches the
// requested curve (Kolmogorov-Smirnov distance, d10/d30/d60), tables
// interpolate log-linearly, particle counts follow from (1 - n0) V.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "specimen/grading.hpp"

namespace dfmdem {
namespace {

GradingClass cls(double a, double b, double f, Kind k, SizeLaw law) {
  GradingClass c;
  c.d_min = a;
  c.d_max = b;
  c.mass_fraction = f;
  c.kind = k;
  c.law = law;
  return c;
}

// KS distance between the mass-weighted empirical CDF of a sample and the
// grading's mass CDF, evaluated on both sides of every sampled diameter.
double ks_mass(const Grading& g, std::vector<SampledParticle> s) {
  std::sort(s.begin(), s.end(), [](auto& a, auto& b) { return a.d < b.d; });
  double total = 0;
  for (auto& p : s) total += p.d * p.d * p.d;
  double acc = 0, ks = 0;
  for (auto& p : s) {
    const double F = grading_mass_cdf(g, p.d);
    ks = std::max(ks, std::abs(acc / total - F));  // just below d
    acc += p.d * p.d * p.d;
    ks = std::max(ks, std::abs(acc / total - F));  // at d
  }
  return ks;
}

double sample_d_at(std::vector<SampledParticle> s, double p) {
  std::sort(s.begin(), s.end(), [](auto& a, auto& b) { return a.d < b.d; });
  double total = 0, acc = 0;
  for (auto& q : s) total += q.d * q.d * q.d;
  for (auto& q : s) {
    acc += q.d * q.d * q.d;
    if (acc >= p * total) return q.d;
  }
  return s.back().d;
}

// Independent check of the analytic mass CDFs: numerical integration of
// (number density) x d^3 with the midpoint rule.
TEST(Grading, MassCdfMatchesNumericalIntegrationOfTheNumberDensity) {
  const double a = 4e-3, b = 5e-3;
  struct Case { SizeLaw law; double (*density)(double); };
  const Case cases[] = {{SizeLaw::Number, [](double) { return 1.0; }},
                        {SizeLaw::Mass, [](double d) { return std::pow(d, -3); }},
                        {SizeLaw::LogMass, [](double d) { return std::pow(d, -4); }}};
  for (const auto& c : cases) {
    const GradingClass g = cls(a, b, 1, Kind::Coarse, c.law);
    auto mass = [&](double hi) {
      const int n = 20000;
      double s = 0;
      for (int k = 0; k < n; ++k) {
        const double d = a + (hi - a) * (k + 0.5) / n;
        s += c.density(d) * d * d * d;
      }
      return s * (hi - a) / n;
    };
    for (double d : {4.2e-3, 4.5e-3, 4.9e-3})
      EXPECT_NEAR(class_mass_cdf(g, d), mass(d) / mass(b), 1e-6) << size_law_name(c.law) << " at " << d;
    // Mean volume: total solid volume over count, both integrated.
    const int n = 20000;
    double cnt = 0, vol = 0;
    for (int k = 0; k < n; ++k) {
      const double d = a + (b - a) * (k + 0.5) / n;
      cnt += c.density(d);
      vol += c.density(d) * std::numbers::pi / 6 * d * d * d;
    }
    EXPECT_NEAR(class_mean_volume(g) / (vol / cnt), 1.0, 1e-6) << size_law_name(c.law);
  }
}

TEST(Grading, SampledMassDistributionMatchesTheCurve) {
  for (SizeLaw law : {SizeLaw::Number, SizeLaw::Mass, SizeLaw::LogMass}) {
    Grading g;
    g.classes = {cls(4e-3, 5e-3, 0.75, Kind::Coarse, law), cls(0.6e-3, 1.0e-3, 0.25, Kind::Fine, law)};
    const auto s = sample_particles(g, 2e-4, 7);  // ~3000 coarse, ~100000 fines
    EXPECT_LT(ks_mass(g, s), 0.02) << size_law_name(law);
    for (double p : {0.1, 0.3, 0.6})
      EXPECT_NEAR(sample_d_at(s, p) / grading_diameter_at(g, p), 1.0, 0.02) << size_law_name(law) << " d" << p * 100;
  }
}

// The test can fail: diameters uniform by count do not give a mass passing
// linear in d (the "mass" law), and the KS distance sees it.
TEST(Grading, KsDistanceTellsNumberFromMassUniform) {
  Grading by_number, by_mass;
  by_number.classes = {cls(1e-3, 4e-3, 1, Kind::Coarse, SizeLaw::Number)};
  by_mass.classes = {cls(1e-3, 4e-3, 1, Kind::Coarse, SizeLaw::Mass)};
  const auto s = sample_particles(by_number, 2e-4, 3);  // ~18000 particles
  EXPECT_LT(ks_mass(by_number, s), 0.02);
  EXPECT_GT(ks_mass(by_mass, s), 0.1);
}

TEST(Grading, FinesContentAndCountsOfTheS4Cases) {
  // S4: cylinder D 25 mm, H 50 mm, n0 = 0.40, coarse 4-5 mm, fines 0.8 mm.
  const double V = std::numbers::pi * 0.0125 * 0.0125 * 0.05;
  const std::pair<double, double> cases[] = {{0.15, 8504}, {0.20, 11236}, {0.25, 13966}, {0.30, 16701}};
  for (auto [fc, thesis] : cases) {
    Grading g;
    g.classes = {cls(4e-3, 5e-3, 1 - fc, Kind::Coarse, SizeLaw::Number), cls(0.8e-3, 0.8e-3, fc, Kind::Fine, SizeLaw::Number)};
    EXPECT_DOUBLE_EQ(grading_fines_content(g), fc);
    const auto n = expected_counts(g, 0.6 * V);
    EXPECT_NEAR((n[0] + n[1]) / thesis, 1.0, 0.03) << "FC " << fc;
    const auto s = sample_particles(g, 0.6 * V, 1);
    EXPECT_NEAR(s.size() / thesis, 1.0, 0.03) << "FC " << fc;
    double vf = 0, vt = 0;
    for (auto& p : s) {
      vt += p.d * p.d * p.d;
      if (p.cls == 1) vf += p.d * p.d * p.d;
    }
    EXPECT_NEAR(vf / vt, fc, 0.003);
    EXPECT_NEAR(vt * std::numbers::pi / 6 / (0.6 * V), 1.0, 1e-3);  // solid volume, so porosity
  }
}

TEST(Grading, SameSeedSameSampleOtherSeedOtherSample) {
  Grading g;
  g.classes = {cls(1.6e-3, 1.8e-3, 0.95, Kind::Coarse, SizeLaw::Number), cls(0.26e-3, 0.34e-3, 0.05, Kind::Fine, SizeLaw::Number)};
  const auto a = sample_particles(g, 1e-6, 5), b = sample_particles(g, 1e-6, 5), c = sample_particles(g, 1e-6, 6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].d, b[k].d);
  bool differs = a.size() != c.size();
  for (std::size_t k = 0; !differs && k < a.size(); ++k) differs = a[k].d != c[k].d;
  EXPECT_TRUE(differs);
}

TEST(GradingTable, InterpolatesLogLinearlyAndSplitsAtTheCut) {
  const std::vector<GradingPoint> pts = {{0.5e-3, 0.0}, {1e-3, 0.2}, {4e-3, 1.0}};
  const Grading g = grading_from_table(pts, 0.7e-3, 0, 1);
  EXPECT_NEAR(grading_mass_cdf(g, std::sqrt(0.5e-3 * 1e-3)), 0.1, 1e-12);  // log midpoint
  EXPECT_NEAR(grading_mass_cdf(g, 2e-3), 0.6, 1e-12);
  for (const auto& p : pts) EXPECT_NEAR(grading_mass_cdf(g, p.d), p.passing, 1e-12);
  // The cut at 0.7 mm: fines = mass passing 0.7 mm, log-linearly 0.2 log(1.4)/log(2).
  EXPECT_NEAR(grading_fines_content(g), 0.2 * std::log(1.4) / std::log(2.0), 1e-12);
  const auto s = sample_particles(g, 2e-4, 11);
  for (double p : {0.1, 0.3, 0.6})
    EXPECT_NEAR(sample_d_at(s, p) / grading_diameter_at(g, p), 1.0, 0.02) << "d" << p * 100;
  EXPECT_LT(ks_mass(g, s), 0.02);
}

TEST(GradingTable, ReadsCsvAndRejectsBadTables) {
  const auto dir = std::filesystem::temp_directory_path() / "dfmdem_test_grading";
  std::filesystem::create_directories(dir);
  const std::string ok = (dir / "ok.csv").string(), bad = (dir / "bad.csv").string();
  std::ofstream(ok) << "size_mm,percent_passing\n0.1,0\n1,20\n10,100\n";
  std::ofstream(bad) << "size,passing\n0.1,0\n";
  const auto pts = read_grading_table(ok);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_DOUBLE_EQ(pts[1].d, 1e-3);
  EXPECT_DOUBLE_EQ(pts[1].passing, 0.2);
  try {
    read_grading_table(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("size_mm,percent_passing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(grading_from_table({{1e-3, 0.0}, {0.5e-3, 1.0}}, 0.7e-3, 0, 0), std::invalid_argument);
  EXPECT_THROW(grading_from_table({{1e-3, 0.0}, {2e-3, 0.9}}, 1.5e-3, 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace dfmdem
