#include "analysis/contact_stats.hpp"

#include <cmath>

namespace dfmdem {

double fabric_anisotropy(const std::array<double, 9>& F) {
  double s = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const double d = 7.5 * (F[3 * a + b] - (a == b ? 1.0 / 3.0 : 0.0));
      s += d * d;
    }
  return std::sqrt(1.5 * s);
}

ContactStats contact_stats(const std::vector<ContactSample>& contacts, const std::vector<Kind>& kinds) {
  ContactStats st;
  double sum_fn = 0;
  for (const auto& c : contacts) {
    st.strain_energy_n += 0.5 * c.fn * c.delta;
    if (c.kt > 0) st.strain_energy_t += c.ft * c.ft / (2.0 * c.kt);
    if (c.j < 0) {
      ++st.wall_contacts;
      continue;
    }
    ++st.contacts;
    sum_fn += c.fn;
  }
  if (st.contacts == 0) return st;
  st.mean_fn = sum_fn / st.contacts;
  std::vector<std::uint8_t> fine_strong(kinds.size(), 0);
  std::size_t cc = 0;
  for (const auto& c : contacts) {
    if (c.j < 0) continue;
    const int fines = (c.kind_i == Kind::Fine) + (c.kind_j == Kind::Fine);
    const bool strong = c.fn > st.mean_fn;
    std::size_t* counts[2][3] = {{&st.weak_cc, &st.weak_cf, &st.weak_ff},
                                 {&st.strong_cc, &st.strong_cf, &st.strong_ff}};
    ++*counts[strong][fines];
    (strong ? st.strong : st.weak) += 1;
    cc += fines == 0 && c.kind_i == Kind::Coarse && c.kind_j == Kind::Coarse;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double nn = c.n[a] * c.n[b];
        st.fabric[3 * a + b] += nn;
        if (strong) st.fabric_strong[3 * a + b] += nn;
      }
    if (strong) {
      if (c.kind_i == Kind::Fine) fine_strong[c.i] = 1;
      if (c.kind_j == Kind::Fine) fine_strong[c.j] = 1;
    }
  }
  for (auto& f : st.fabric) f /= st.contacts;
  if (st.strong > 0)
    for (auto& f : st.fabric_strong) f /= st.strong;
  st.anisotropy = fabric_anisotropy(st.fabric);
  st.anisotropy_strong = st.strong > 0 ? fabric_anisotropy(st.fabric_strong) : 0.0;
  std::size_t n_fine = 0, n_coarse = 0, fs = 0;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    n_fine += kinds[k] == Kind::Fine;
    n_coarse += kinds[k] == Kind::Coarse;
    fs += fine_strong[k];
  }
  st.fines_in_strong_share = n_fine > 0 ? static_cast<double>(fs) / n_fine : 0.0;
  st.coordination = kinds.empty() ? 0.0 : 2.0 * st.contacts / kinds.size();
  st.coordination_coarse = n_coarse > 0 ? 2.0 * cc / n_coarse : 0.0;
  return st;
}

}  // namespace dfmdem
