#include "sim/specimen_report.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dfmdem {

OverlapStats overlap_stats(const DemEngine& e, int kind) {
  OverlapStats s;
  double sum = 0;
  const auto& P = e.particles;
  e.for_each_contact([&](const ContactView& c) {
    if (kind >= 0 && static_cast<int>(P.kind[c.i]) != kind &&
        (c.j < 0 || static_cast<int>(P.kind[static_cast<std::size_t>(c.j)]) != kind))
      return;
    const double rs = c.j >= 0 ? std::min(P.r[c.i], P.r[static_cast<std::size_t>(c.j)]) : P.r[c.i];
    const double rel = std::max(c.delta, 0.0) / rs;
    s.max_rel = std::max(s.max_rel, rel);
    sum += rel;
    ++s.contacts;
  });
  s.mean_rel = s.contacts ? sum / static_cast<double>(s.contacts) : 0.0;
  return s;
}

SpecimenReport measure_specimen(const DemEngine& e, const ContainerSpec& c, int layers, double fluid_density,
                                double balance_density) {
  SpecimenReport r;
  const auto& P = e.particles;
  const double H = c.hi().z - c.lo().z, z0 = c.lo().z;
  r.fines_share_layers.assign(static_cast<std::size_t>(layers), 0.0);
  double vs = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    vs += 4.0 / 3.0 * std::numbers::pi * P.r[i] * P.r[i] * P.r[i];
    r.height = std::max(r.height, P.x[i].z + P.r[i]);
    if (P.kind[i] == Kind::Fine) {
      ++r.count_fine;
      r.mass_fine += P.m[i];
      const int k = std::clamp(static_cast<int>(std::floor((P.x[i].z - z0) / H * layers)), 0, layers - 1);
      r.fines_share_layers[static_cast<std::size_t>(k)] += P.m[i];
    } else {
      ++r.count_coarse;
      r.mass_coarse += P.m[i];
    }
  }
  for (double& f : r.fines_share_layers) f = r.mass_fine > 0 ? f / r.mass_fine : 0.0;
  const double V = c.volume();
  r.porosity = 1.0 - vs / V;
  const double top = std::min(r.height, H + z0) - z0;
  r.porosity_below_top = top > 0 ? 1.0 - vs / (V * top / H) : 1.0;
  r.fines_content = (r.mass_fine + r.mass_coarse) > 0 ? r.mass_fine / (r.mass_fine + r.mass_coarse) : 0.0;
  std::size_t pairs = 0, cc = 0;
  e.for_each_contact([&](const ContactView& v) {
    if (v.j < 0) return;
    ++pairs;
    if (P.kind[v.i] != Kind::Fine && P.kind[static_cast<std::size_t>(v.j)] != Kind::Fine) ++cc;
  });
  r.coordination = P.size() ? 2.0 * static_cast<double>(pairs) / static_cast<double>(P.size()) : 0.0;
  r.coordination_coarse = r.count_coarse ? 2.0 * static_cast<double>(cc) / static_cast<double>(r.count_coarse) : 0.0;
  r.overlap = overlap_stats(e);
  // Contacts per particle; stress of the middle layer; weight above it.
  std::vector<int> nc(P.size(), 0);
  const double z_mid = z0 + 0.5 * std::min(r.height - z0, H), half = 0.1 * std::min(r.height - z0, H);
  const auto in_layer = [&](std::size_t i) { return std::abs(P.x[i].z - z_mid) <= half; };
  double s[3] = {0, 0, 0};  // xx, yy, zz
  // The stress profile: slices of the specimen's height, by particle centre.
  const int n_slices = SpecimenReport::kProfileSlices;
  const double h_slice = std::min(r.height - z0, H) / n_slices;
  const auto slice = [&](std::size_t i) {
    return std::clamp(static_cast<int>(std::floor((P.x[i].z - z0) / h_slice)), 0, n_slices - 1);
  };
  std::vector<double> szz(n_slices, 0.0), sh(n_slices, 0.0), w_slice(n_slices, 0.0);
  const auto add = [&](std::size_t i, const Vec3& n, double fn, double arm) {
    const int k = slice(i);
    szz[k] += fn * arm * n.z * n.z;
    sh[k] += 0.5 * fn * arm * (n.x * n.x + n.y * n.y);
    if (!in_layer(i)) return;
    s[0] += fn * arm * n.x * n.x;
    s[1] += fn * arm * n.y * n.y;
    s[2] += fn * arm * n.z * n.z;
  };
  e.for_each_contact([&](const ContactView& v) {
    ++nc[v.i];
    add(v.i, v.n, v.fn, P.r[v.i] - 0.5 * v.delta);
    if (v.j >= 0) {
      const auto j = static_cast<std::size_t>(v.j);
      ++nc[j];
      add(j, v.n, v.fn, P.r[j] - 0.5 * v.delta);
    }
  });
  std::size_t free = 0, under_two = 0;
  double weight_above = 0;
  const double g = norm(e.settings.gravity);
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] == Kind::Fine) {
      free += nc[i] == 0;
      under_two += nc[i] < 2;
    }
    const double rho_s = P.m[i] / (4.0 / 3.0 * std::numbers::pi * P.r[i] * P.r[i] * P.r[i]);
    const double weight = P.m[i] * g * (rho_s > 0 ? 1.0 - fluid_density / rho_s : 1.0);  // buoyant
    if (P.x[i].z > z_mid) weight_above += weight;
    w_slice[slice(i)] += weight;
  }
  if (r.count_fine > 0) {
    r.fines_no_contact_share = static_cast<double>(free) / static_cast<double>(r.count_fine);
    r.fines_under_two_contacts_share = static_cast<double>(under_two) / static_cast<double>(r.count_fine);
  }
  const double v_layer = c.volume() / H * 2 * half;
  if (v_layer > 0) {
    r.vertical_stress_mid = s[2] / v_layer;
    r.lateral_stress_mid = 0.5 * (s[0] + s[1]) / v_layer;
    r.mean_stress_mid = (s[0] + s[1] + s[2]) / (3 * v_layer);
    r.earth_pressure_mid = r.vertical_stress_mid > 0 ? r.lateral_stress_mid / r.vertical_stress_mid : 0.0;
  }
  r.geostatic_stress_mid = weight_above / (c.volume() / H);
  // The profile: stresses per slice, and the weight above each slice's mid-height.
  const double area = c.volume() / H, v_slice = area * h_slice;
  r.profile_geostatic.assign(n_slices, 0.0);
  double above = 0;
  for (int k = n_slices - 1; k >= 0; --k) {
    r.profile_geostatic[k] = (above + 0.5 * w_slice[k]) / area;
    above += w_slice[k];
  }
  for (int k = 0; k < n_slices; ++k) {
    r.profile_z.push_back(z0 + (k + 0.5) * h_slice);
    r.profile_vertical.push_back(v_slice > 0 ? szz[k] / v_slice : 0.0);
    r.profile_lateral.push_back(v_slice > 0 ? sh[k] / v_slice : 0.0);
  }
  r.unbalanced_force_ratio = e.unbalanced_force_ratio(balance_density);
  r.kinetic_energy = e.kinetic_energy();
  return r;
}

}  // namespace dfmdem
