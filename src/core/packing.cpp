#include "core/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace dfmdem {

static Kind parse_kind(const std::string& s, const std::string& where) {
  if (s == "coarse" || s == "0") return Kind::Coarse;
  if (s == "fine" || s == "1") return Kind::Fine;
  if (s == "boundary" || s == "2") return Kind::Boundary;
  throw std::invalid_argument(
      fmt::format("{}: kind '{}' is not coarse, fine, boundary (or 0, 1, 2)", where, s));
}

Packing read_packing(const std::string& path, double fine_radius_cut) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("cannot open packing file {}", path));
  Packing p;
  const double inf = std::numeric_limits<double>::infinity();
  p.lo = {inf, inf, inf};
  p.hi = {-inf, -inf, -inf};
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ss(line);
    std::vector<std::string> tok;
    for (std::string t; ss >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    const std::string where = fmt::format("{}:{}", path, lineno);
    if (tok.size() < 4 || tok.size() > 6)
      throw std::invalid_argument(
          fmt::format("{}: expected 'x y z r [kind] [material]' (4 to 6 columns), found {}", where,
                      tok.size()));
    PackingRecord rec;
    double v[4];
    for (int k = 0; k < 4; ++k) {
      std::size_t used = 0;
      try {
        v[k] = std::stod(tok[k], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != tok[k].size() || !std::isfinite(v[k]))
        throw std::invalid_argument(
            fmt::format("{}: column {} ('{}') is not a finite number", where, k + 1, tok[k]));
    }
    rec.x = {v[0], v[1], v[2]};
    rec.r = v[3];
    if (!(rec.r > 0))
      throw std::invalid_argument(fmt::format("{}: radius {} m must be > 0", where, rec.r));
    if (tok.size() >= 5) {
      rec.kind = parse_kind(tok[4], where);
      rec.has_kind = true;
    }
    if (tok.size() == 6) {
      char* end = nullptr;
      const long m = std::strtol(tok[5].c_str(), &end, 10);
      if (*end != '\0' || m < 0 || m > 65535)
        throw std::invalid_argument(
            fmt::format("{}: material '{}' must be an integer in [0, 65535]", where, tok[5]));
      rec.material = static_cast<std::uint16_t>(m);
    }
    for (int k = 0; k < 3; ++k) {
      p.lo[k] = std::min(p.lo[k], rec.x[k] - rec.r);
      p.hi[k] = std::max(p.hi[k], rec.x[k] + rec.r);
    }
    p.spheres.push_back(rec);
    p.lines.push_back(lineno);
  }
  if (p.spheres.empty())
    throw std::invalid_argument(fmt::format("packing file {} holds no spheres", path));
  if (fine_radius_cut > 0)
    for (auto& s : p.spheres)
      if (!s.has_kind) s.kind = s.r <= fine_radius_cut ? Kind::Fine : Kind::Coarse;
  return p;
}

void write_packing(const std::string& path, const std::vector<PackingRecord>& spheres,
                   const std::string& header_comment) {
  write_atomically(path, [&](std::ostream& out) {
    out << "# dfmdem packing: x y z r [m], kind, material\n";
    if (!header_comment.empty()) out << "# " << header_comment << "\n";
    for (const auto& s : spheres)
      out << fmt::format("{:.12e} {:.12e} {:.12e} {:.12e} {} {}\n", s.x.x, s.x.y, s.x.z, s.r,
                         kind_name(s.kind), s.material);
  });
}

double bimodal_radius_cut(const std::vector<PackingRecord>& spheres) {
  std::vector<double> r;
  r.reserve(spheres.size());
  for (const auto& s : spheres) r.push_back(s.r);
  std::sort(r.begin(), r.end());
  double best_ratio = 1.0, cut = 0.0;
  for (std::size_t k = 1; k < r.size(); ++k) {
    const double ratio = r[k] / r[k - 1];
    if (ratio > best_ratio) {
      best_ratio = ratio;
      cut = std::sqrt(r[k] * r[k - 1]);
    }
  }
  return best_ratio >= 1.5 ? cut : 0.0;
}

}  // namespace dfmdem
