#include "analysis/layers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dfmdem {

std::vector<LayerShare> fines_by_layer(const std::vector<Vec3>& x, const std::vector<double>& mass,
                                       const std::vector<Kind>& kind, double z_lo, double z_hi,
                                       int layers, bool top_down) {
  if (layers < 1 || !(z_hi > z_lo))
    throw std::invalid_argument("fines_by_layer: need layers >= 1 and z_hi > z_lo");
  std::vector<LayerShare> out(layers);
  const double h = (z_hi - z_lo) / layers;
  for (int k = 0; k < layers; ++k) {
    // Index k counts from the bottom; the number follows the convention.
    out[k].layer = top_down ? layers - k : k + 1;
    out[k].z_min = z_lo + k * h;
    out[k].z_max = z_lo + (k + 1) * h;
  }
  double total = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (kind[i] != Kind::Fine || !(x[i].z >= z_lo && x[i].z <= z_hi)) continue;  // NaN: not counted
    const int k = std::min(layers - 1, static_cast<int>(std::floor((x[i].z - z_lo) / h)));
    out[k].fines_mass += mass[i];
    total += mass[i];
  }
  for (auto& l : out) l.share = total > 0 ? l.fines_mass / total : 0.0;
  std::sort(out.begin(), out.end(),
            [](const LayerShare& a, const LayerShare& b) { return a.layer < b.layer; });
  return out;
}

}  // namespace dfmdem
