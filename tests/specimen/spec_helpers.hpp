#pragma once
// Independent checks of a generated specimen, computed from positions and
// radii alone (brute force; no engine contact lists).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "scenario/specimen_scenario.hpp"
#include "sim/specimen_generate.hpp"

namespace dfmdem::test {

struct Checked {
  double porosity = 0;          // 1 - sum V_i / V_container
  double fines_content = 0;     // by mass, densities from the materials
  double max_overlap_rel = 0;   // pairs and walls, relative to the smaller radius
  std::vector<double> layer_share;  // fines mass per layer, bottom up
  std::size_t coarse = 0, fine = 0;
  std::size_t touching_pairs = 0;  // pairs with d < r_i + r_j
};

inline Checked check_specimen(const Specimen& s, const SpecimenScenario& sc, int layers = 5) {
  Checked c;
  const auto& P = s.engine.particles;
  const auto& M = s.engine.materials;
  const double V = sc.container.volume(), H = sc.container.hi().z;
  double vs = 0, mf = 0, mt = 0;
  c.layer_share.assign(layers, 0.0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double v = 4.0 / 3.0 * std::numbers::pi * std::pow(P.r[i], 3);
    const double m = M[P.mat[i]].density * v;
    vs += v;
    mt += m;
    if (P.kind[i] == Kind::Fine) {
      ++c.fine;
      mf += m;
      c.layer_share[std::clamp(static_cast<int>(P.x[i].z / H * layers), 0, layers - 1)] += m;
    } else {
      ++c.coarse;
    }
    // Walls: base z = 0, lid z = H, and the mantle or the box sides.
    std::vector<double> gaps = {P.x[i].z - P.r[i], H - P.x[i].z - P.r[i]};
    if (sc.container.shape == ContainerSpec::Shape::Cylinder) {
      gaps.push_back(0.5 * sc.container.diameter - std::hypot(P.x[i].x, P.x[i].y) - P.r[i]);
    } else {
      for (int k = 0; k < 2; ++k) {
        gaps.push_back(P.x[i][k] - P.r[i]);
        gaps.push_back(sc.container.size[k] - P.x[i][k] - P.r[i]);
      }
    }
    for (double g : gaps) c.max_overlap_rel = std::max(c.max_overlap_rel, -g / P.r[i]);
    for (std::size_t j = i + 1; j < P.size(); ++j) {
      const double rs = P.r[i] + P.r[j];
      const double d2 = norm2(P.x[j] - P.x[i]);
      if (d2 >= rs * rs) continue;
      ++c.touching_pairs;
      c.max_overlap_rel = std::max(c.max_overlap_rel, (rs - std::sqrt(d2)) / std::min(P.r[i], P.r[j]));
    }
  }
  for (double& f : c.layer_share) f /= mf;
  c.porosity = 1 - vs / V;
  c.fines_content = mf / mt;
  return c;
}

inline SpecimenScenario scenario_from(const std::string& text, const std::string& name = "test.toml") {
  auto r = ScenarioReader::from_string(text, name);
  return read_specimen_scenario(r);
}

}  // namespace dfmdem::test
