#include "sim/monitors.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>

#include "analysis/layers.hpp"

namespace dfmdem {

std::vector<ContactSample> collect_contacts(const DemEngine& e) {
  std::vector<ContactSample> out;
  const auto& P = e.particles;
  e.for_each_contact([&](const ContactView& c) {
    ContactSample s;
    s.i = c.i;
    s.j = c.j;
    s.kind_i = P.kind[c.i];
    s.kind_j = c.j >= 0 ? P.kind[c.j] : Kind::Boundary;
    s.n = c.n;
    s.fn = c.fn;
    s.ft = norm(c.ft);
    s.delta = c.delta;
    s.kn = c.params->kn;
    s.kt = c.params->kt;
    out.push_back(s);
  });
  return out;
}

ContactStats engine_contact_stats(DemEngine& e) {
  e.refresh_lists();  // after removals in this step
  return contact_stats(collect_contacts(e), e.particles.kind);
}

const std::vector<std::string>& layer_columns() {
  static const std::vector<std::string> kColumns = {"time_s",  "layer",         "z_min_m",
                                                    "z_max_m", "fines_mass_kg", "fines_share"};
  return kColumns;
}

void layer_rows(CsvWriter& out, double t, const ParticleStore& P, const ContainerGeometry& box, int layers,
                bool top_down) {
  for (const auto& l : fines_by_layer(P.x, P.m, P.kind, box.lo().z, box.hi().z, layers, top_down))
    out.row({t, static_cast<double>(l.layer), l.z_min, l.z_max, l.fines_mass, l.share});
}

static double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Progress::Progress(std::string label, double total_time, double every_s)
    : label_(std::move(label)), total_(total_time), every_(every_s), start_(now_s()) {}

double Progress::elapsed() const {
  return now_s() - start_;
}

void Progress::update(double t, std::uint64_t steps, const std::string& extra, bool force) {
  const double now = now_s();
  if (!started_) {
    started_ = true;
    steps0_ = steps;
  }
  if (!force && now - last_ < every_) return;
  last_ = now;
  const double el = now - start_;
  const double rate = el > 0 ? (steps - steps0_) / el : 0.0;
  const double frac = total_ > 0 ? t / total_ : 1.0;
  const double eta = frac > 0 ? el * (1 - frac) / frac : 0.0;
  fmt::print(stderr, "{}: t = {:.4g} s / {:.4g} s ({:.1f} %), {:.3g} steps/s, ETA {:.0f} s{}{}\n",
             label_, t, total_, 100 * frac, rate, eta, extra.empty() ? "" : ", ", extra);
  std::fflush(stderr);
}

}  // namespace dfmdem
