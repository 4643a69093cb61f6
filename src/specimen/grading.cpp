#include "specimen/grading.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace dfmdem {

namespace {

constexpr double kSixthPi = std::numbers::pi / 6.0;

bool single_size(const GradingClass& c) { return c.d_max <= c.d_min * (1 + 1e-12); }

}  // namespace

const char* size_law_name(SizeLaw law) {
  switch (law) {
    case SizeLaw::Number: return "number";
    case SizeLaw::Mass: return "mass";
    case SizeLaw::LogMass: return "log-mass";
  }
  return "?";
}

double class_mass_cdf(const GradingClass& c, double d) {
  const double a = c.d_min, b = c.d_max;
  if (d < a) return 0.0;
  if (d >= b) return 1.0;
  if (single_size(c)) return 1.0;
  switch (c.law) {
    case SizeLaw::Number: return (std::pow(d, 4) - std::pow(a, 4)) / (std::pow(b, 4) - std::pow(a, 4));
    case SizeLaw::Mass: return (d - a) / (b - a);
    case SizeLaw::LogMass: return std::log(d / a) / std::log(b / a);
  }
  return 0.0;
}

double grading_mass_cdf(const Grading& g, double d) {
  double s = 0;
  for (const auto& c : g.classes) s += c.mass_fraction * class_mass_cdf(c, d);
  return s;
}

double grading_diameter_at(const Grading& g, double p) {
  double lo = 1e300, hi = 0;
  for (const auto& c : g.classes) {
    lo = std::min(lo, c.d_min);
    hi = std::max(hi, c.d_max);
  }
  // Bisection in log d: the CDF is monotone (flat in gaps between classes).
  double a = std::log(lo), b = std::log(hi);
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    if (grading_mass_cdf(g, std::exp(m)) < p) a = m;
    else b = m;
  }
  return std::exp(0.5 * (a + b));
}

double grading_fines_content(const Grading& g) {
  double f = 0;
  for (const auto& c : g.classes)
    if (c.kind == Kind::Fine) f += c.mass_fraction;
  return f;
}

double class_mean_volume(const GradingClass& c) {
  const double a = c.d_min, b = c.d_max;
  if (single_size(c)) return kSixthPi * a * a * a;
  switch (c.law) {
    case SizeLaw::Number:  // E[d^3] for d uniform in [a, b]
      return kSixthPi * (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a));
    case SizeLaw::Mass: {  // count per unit solid volume = (6/pi) int f_m / d^3
      const double per_volume = (1.0 / (b - a)) * 0.5 * (1 / (a * a) - 1 / (b * b)) / kSixthPi;
      return 1.0 / per_volume;
    }
    case SizeLaw::LogMass: {
      const double per_volume = (1.0 / std::log(b / a)) * (1 / (a * a * a) - 1 / (b * b * b)) / 3.0 / kSixthPi;
      return 1.0 / per_volume;
    }
  }
  return 0.0;
}

double class_mean_diameter(const GradingClass& c) {
  const double a = c.d_min, b = c.d_max;
  if (single_size(c)) return a;
  switch (c.law) {
    case SizeLaw::Number: return 0.5 * (a + b);
    case SizeLaw::Mass:  // number density ~ d^-3
      return (1 / a - 1 / b) / (0.5 * (1 / (a * a) - 1 / (b * b)));
    case SizeLaw::LogMass:  // ~ d^-4
      return (0.5 * (1 / (a * a) - 1 / (b * b))) / ((1 / (a * a * a) - 1 / (b * b * b)) / 3.0);
  }
  return a;
}

double class_sample_diameter(const GradingClass& c, double u) {
  const double a = c.d_min, b = c.d_max;
  if (single_size(c)) return a;
  double d = a;
  switch (c.law) {
    case SizeLaw::Number: d = a + u * (b - a); break;
    case SizeLaw::Mass: {  // F_n = (a^-2 - d^-2) / (a^-2 - b^-2)
      const double ia = 1 / (a * a), ib = 1 / (b * b);
      d = 1.0 / std::sqrt(ia - u * (ia - ib));
      break;
    }
    case SizeLaw::LogMass: {  // F_n = (a^-3 - d^-3) / (a^-3 - b^-3)
      const double ia = 1 / (a * a * a), ib = 1 / (b * b * b);
      d = 1.0 / std::cbrt(ia - u * (ia - ib));
      break;
    }
  }
  return std::clamp(d, a, b);
}

std::vector<double> expected_counts(const Grading& g, double solid_volume) {
  std::vector<double> n;
  for (const auto& c : g.classes) n.push_back(c.mass_fraction * solid_volume / class_mean_volume(c));
  return n;
}

Grading grading_from_table(const std::vector<GradingPoint>& pts, double cut, std::uint16_t coarse_material,
                           std::uint16_t fine_material) {
  if (pts.size() < 2) throw std::invalid_argument("grading table: needs at least two points");
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (!(pts[k].d > 0)) throw std::invalid_argument(fmt::format("grading table point {}: size must be > 0", k + 1));
    if (!(pts[k].passing >= 0 && pts[k].passing <= 1))
      throw std::invalid_argument(fmt::format("grading table point {}: percent passing must be in [0, 100]", k + 1));
    if (k > 0 && !(pts[k].d > pts[k - 1].d))
      throw std::invalid_argument(fmt::format("grading table point {}: sizes must increase strictly", k + 1));
    if (k > 0 && pts[k].passing < pts[k - 1].passing)
      throw std::invalid_argument(fmt::format("grading table point {}: percent passing must not decrease", k + 1));
  }
  if (std::abs(pts.front().passing) > 1e-9)
    throw std::invalid_argument("grading table: the first (smallest) size must have 0 % passing");
  if (std::abs(pts.back().passing - 1.0) > 1e-9)
    throw std::invalid_argument("grading table: the last (largest) size must have 100 % passing");
  Grading g;
  auto add = [&](double a, double b, double frac) {
    if (frac <= 0) return;
    GradingClass c;
    c.d_min = a;
    c.d_max = b;
    c.mass_fraction = frac;
    c.law = SizeLaw::LogMass;
    c.kind = b <= cut * (1 + 1e-12) ? Kind::Fine : Kind::Coarse;
    c.material = c.kind == Kind::Fine ? fine_material : coarse_material;
    g.classes.push_back(c);
  };
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const double a = pts[k].d, b = pts[k + 1].d;
    const double pa = pts[k].passing, pb = pts[k + 1].passing;
    if (cut > a && cut < b) {  // split at the cut, log-linearly
      const double pc = pa + (pb - pa) * std::log(cut / a) / std::log(b / a);
      add(a, cut, pc - pa);
      add(cut, b, pb - pc);
    } else {
      add(a, b, pb - pa);
    }
  }
  return g;
}

std::vector<GradingPoint> read_grading_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open grading table {}", path));
  std::string line;
  std::vector<GradingPoint> pts;
  int lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    line.erase(0, line.find_first_not_of(" \t\r"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      std::string h;
      for (char ch : line)
        if (ch != ' ' && ch != '\t') h += ch;
      if (h != "size_mm,percent_passing")
        throw std::runtime_error(fmt::format("{}:{}: header must be 'size_mm,percent_passing'", path, lineno));
      header = true;
      continue;
    }
    std::istringstream ss(line);
    std::string a, b;
    if (!std::getline(ss, a, ',') || !std::getline(ss, b) )
      throw std::runtime_error(fmt::format("{}:{}: expected 'size_mm,percent_passing'", path, lineno));
    try {
      std::size_t ua = 0, ub = 0;
      const double d = std::stod(a, &ua), p = std::stod(b, &ub);
      if (a.find_first_not_of(" \t", ua) != std::string::npos || b.find_first_not_of(" \t", ub) != std::string::npos)
        throw std::invalid_argument("trailing text");
      pts.push_back({d * 1e-3, p / 100.0});
    } catch (const std::exception&) {
      throw std::runtime_error(fmt::format("{}:{}: '{}' is not two numbers", path, lineno, line));
    }
  }
  if (!header) throw std::runtime_error(fmt::format("{}: empty grading table", path));
  return pts;
}

std::vector<SampledParticle> sample_particles(const Grading& g, double solid_volume, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<SampledParticle> out;
  for (std::size_t c = 0; c < g.classes.size(); ++c) {
    const GradingClass& k = g.classes[c];
    const double target = k.mass_fraction * solid_volume;
    double vol = 0;
    for (;;) {
      const double d = class_sample_diameter(k, unit_uniform(rng()));
      const double v = kSixthPi * d * d * d;
      if (vol + v > target) break;
      vol += v;
      out.push_back({d, static_cast<std::uint16_t>(c)});
    }
    // Closing particle: the diameter in the class range that brings the class
    // volume nearest to its target (one particle of the class; keeps the
    // porosity and the fines content exact to the class's size resolution).
    const double deficit = target - vol;
    const double d_fit = std::clamp(std::cbrt(deficit / kSixthPi), k.d_min, k.d_max);
    const double v_fit = kSixthPi * d_fit * d_fit * d_fit;
    if (std::abs(vol + v_fit - target) < deficit) out.push_back({d_fit, static_cast<std::uint16_t>(c)});
  }
  return out;
}

}  // namespace dfmdem
