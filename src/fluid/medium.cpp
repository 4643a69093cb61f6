// Porosity, permeability and conductances (docs/theory/fluid.md §2–3).
#include "fluid/medium.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <omp.h>

#include "fluid/locate.hpp"
#include "fluid/sphere_tet.hpp"
#include "fluid/threads.hpp"

namespace dfmdem::fluid {

namespace {
// Mehta & Hawley's wall factor is bounded per cell (K >= KC / 4): in the
// flat cells along a wall S_wall / V diverges, and their vanishing
// conductance turned the pore-volume change of a grain moving there into
// squeeze pressures that the coupling, explicit over a fluid step, cannot
// follow (the S3 specimen blew apart within 0.5 ms of settling; with the
// bound 2 it settles as without the wall surface).
constexpr double kMaxWallFactor = 2.0;

struct BallPart {
  double volume = 0, surface = 0;
};

// Squared distance from x to the triangle (a, b, c) (Ericson, Real-Time
// Collision Detection, 2005, §5.1.5: the Voronoi regions of the triangle).
double triangle_distance2(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ax = x - a;
  const double d1 = dot(ab, ax), d2 = dot(ac, ax);
  if (d1 <= 0 && d2 <= 0) return norm2(ax);
  const Vec3 bx = x - b;
  const double d3 = dot(ab, bx), d4 = dot(ac, bx);
  if (d3 >= 0 && d4 <= d3) return norm2(bx);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm2(ax - ab * (d1 / (d1 - d3)));
  const Vec3 cx = x - c;
  const double d5 = dot(ab, cx), d6 = dot(ac, cx);
  if (d6 >= 0 && d5 <= d6) return norm2(cx);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm2(ax - ac * (d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return norm2(bx - (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double denom = 1.0 / (va + vb + vc);
  return norm2(ax - ab * (vb * denom) - ac * (vc * denom));
}

// Whether no two of the regions beyond the planes (unit normals n, pointing
// inside; x at signed distances h) that a ball of radius r about x crosses
// meet inside the ball. The distance from x to the wedge beyond planes j and
// l: 0 if x lies in it, else that to its projection on one plane where this
// lies beyond the other, or that to the planes' common line (the edge).
bool caps_disjoint(const std::array<Vec3, 4>& n, const std::array<double, 4>& h, double r) {
  for (int j = 0; j < 4; ++j) {
    if (h[j] >= r) continue;
    for (int l = j + 1; l < 4; ++l) {
      if (h[l] >= r) continue;
      if (h[j] < 0 && h[l] < 0) return false;
      const double cjl = dot(n[j], n[l]);
      double d2 = std::numeric_limits<double>::infinity();
      if (h[l] - h[j] * cjl <= 0) d2 = std::min(d2, h[j] * h[j]);
      if (h[j] - h[l] * cjl <= 0) d2 = std::min(d2, h[l] * h[l]);
      const double s2 = 1.0 - cjl * cjl;
      if (s2 > 1e-12) d2 = std::min(d2, (h[j] * h[j] + h[l] * h[l] - 2.0 * h[j] * h[l] * cjl) / s2);
      if (d2 < r * r) return false;
    }
  }
  return true;
}

// The part of ball(x, r) in cell c of m, exact. The ball meets the cell's
// face planes at signed distances h_j (positive inside); where no two of the
// regions beyond the planes it crosses meet inside the ball, the part is the
// ball less its caps beyond those planes (volume pi t^2 (3 r - t) / 3, sphere
// area 2 pi r t, t = r - h_j; inclusion-exclusion with empty pairs), else
// the closed form of ball_in_tet (solid angles, ~10x the cost).
BallPart ball_part(const TetMesh& m, int c, const Vec3& x, double r) {
  const auto& cv = m.cells[c];
  std::array<Vec3, 4> n;
  std::array<double, 4> h;
  for (int k = 0; k < 4; ++k) {
    const auto loc = face_locals(k);
    const Vec3& a = m.x[cv[loc[0]]];
    Vec3 nk = cross(m.x[cv[loc[1]]] - a, m.x[cv[loc[2]]] - a);
    const double len = norm(nk);
    if (!(len > 0)) {  // a flat cell: no volume
      return {};
    }
    nk = nk * (1.0 / len);
    if (dot(m.x[cv[k]] - a, nk) < 0) nk = nk * -1.0;
    n[k] = nk;
    h[k] = dot(x - a, nk);
    if (h[k] <= -r) return {};  // the ball lies beyond this face
  }
  const double pi = std::numbers::pi;
  if (!caps_disjoint(n, h, r)) {
    // The ball may miss the cell although it crosses its planes: then the
    // nearest point of the cell (on a face whose plane x lies beyond) is at
    // least r away.
    double d2 = std::numeric_limits<double>::infinity();
    bool outside = false;
    for (int k = 0; k < 4; ++k) {
      if (h[k] >= 0) continue;
      outside = true;
      const auto loc = face_locals(k);
      d2 = std::min(d2, triangle_distance2(x, m.x[cv[loc[0]]], m.x[cv[loc[1]]], m.x[cv[loc[2]]]));
    }
    if (outside && d2 >= r * r) return {};
    const VertexBallPart e = ball_in_tet(x, r, m.x[cv[0]], m.x[cv[1]], m.x[cv[2]], m.x[cv[3]]);
    return {e.volume, e.surface};
  }
  BallPart part{4.0 / 3.0 * pi * r * r * r, 4.0 * pi * r * r};
  for (int j = 0; j < 4; ++j) {
    if (h[j] >= r) continue;
    const double t = r - h[j];
    part.volume -= pi * t * t * (3.0 * r - t) / 3.0;
    part.surface -= 2.0 * pi * r * t;
  }
  part.volume = std::max(part.volume, 0.0);
  part.surface = std::max(part.surface, 0.0);
  return part;
}

}  // namespace

std::vector<int> matching_cells(const TetMesh& from, const TetMesh& to) {
  const int nv = std::min(from.vertex_count(), to.vertex_count());
  std::vector<char> same(nv);
  for (int v = 0; v < nv; ++v) same[v] = from.x[v] == to.x[v];
  std::vector<std::pair<std::array<int, 4>, int>> keys(to.cell_count());
  for (int c = 0; c < to.cell_count(); ++c) keys[c] = {to.cells[c], c};
  std::sort(keys.begin(), keys.end());
  std::vector<int> out(from.cell_count(), -1);
  for (int c = 0; c < from.cell_count(); ++c) {
    const std::array<int, 4>& k = from.cells[c];
    const bool placed = std::all_of(k.begin(), k.end(), [&](int v) { return v < nv && same[v]; });
    if (!placed) continue;
    const auto it = std::lower_bound(keys.begin(), keys.end(), std::pair{k, -1});
    if (it == keys.end() || it->first != k) continue;
    // The same hull faces (the hull moves with the vertices off it).
    bool same_hull = true;
    for (int f = 0; f < 4; ++f) same_hull = same_hull && (from.neighbour[c][f] < 0) == (to.neighbour[it->second][f] < 0);
    if (same_hull) out[c] = it->second;
  }
  return out;
}

FinesBooking book_fines(const TetMesh& m, const std::vector<Vec3>& centres, const std::vector<double>& radii,
                        std::vector<int>& hint, FinesBookingRule rule, const BookingReuse* reuse) {
  FinesBooking b;
  b.volume.assign(m.cell_count(), 0.0);
  b.surface.assign(m.cell_count(), 0.0);
  b.outside = locate_all(m, centres, hint);
  const std::size_t n = centres.size();
  const FinesBooking* earlier = reuse != nullptr && reuse->cell_map != nullptr && rule == FinesBookingRule::Overlap &&
                                        reuse->earlier != nullptr && reuse->earlier->visit_start.size() == n + 1
                                    ? reuse->earlier
                                    : nullptr;
  // The parts of fines [lo, hi) in fine order (one list per thread).
  struct Parts {
    std::vector<int> start, cell, visit_start, visit_cell;
    std::vector<double> volume, surface;
    int reused = 0;
  };
  const auto book_range = [&](std::size_t lo, std::size_t hi, Parts& out) {
    std::vector<int> cells;
    std::vector<BallPart> parts;
    out.start.reserve(hi - lo);
    out.cell.reserve(hi - lo);
    out.volume.reserve(hi - lo);
    out.surface.reserve(hi - lo);
    const auto book = [&out](int cell, double volume, double surface) {
      out.cell.push_back(cell);
      out.volume.push_back(volume);
      out.surface.push_back(surface);
    };
    // Fine i's parts from the earlier booking, where every cell its walk
    // examined there is a cell of this mesh too (the same vertices in the
    // same order, at the same places) and its centre lies in the same one:
    // this mesh's walk would examine the same cells in the same order and
    // compute the same parts to the bit, so they are copied.
    const auto carry = [&](std::size_t i, int c) {
      const std::vector<int>& map = *reuse->cell_map;
      const int v0 = earlier->visit_start[i], v1 = earlier->visit_start[i + 1];
      if (v1 <= v0) return false;
      for (int q = v0; q < v1; ++q) {
        const int e = earlier->visit_cell[q];
        if (e < 0 || e >= static_cast<int>(map.size()) || map[e] < 0) return false;
      }
      if (map[earlier->visit_cell[v0]] != c) return false;
      for (int q = v0; q < v1; ++q) out.visit_cell.push_back(map[earlier->visit_cell[q]]);
      for (int q = earlier->part_start[i]; q < earlier->part_start[i + 1]; ++q)
        book(map[earlier->part_cell[q]], earlier->part_volume[q], earlier->part_surface[q]);
      ++out.reused;
      return true;
    };
    for (std::size_t i = lo; i < hi; ++i) {
      out.start.push_back(static_cast<int>(out.cell.size()));
      out.visit_start.push_back(static_cast<int>(out.visit_cell.size()));
      const double r = radii[i];
      const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
      const double s = 4.0 * std::numbers::pi * r * r;
      const Vec3& x = centres[i];
      const int c = hint[i];
      if (rule == FinesBookingRule::Centre) {
        book(c, v, s);
        continue;
      }
      if (earlier != nullptr && carry(i, c)) continue;
      // By overlap: the cells reached from the centre's across faces whose
      // planes the ball crosses, each with its exact part. What lies beyond
      // the hull is outside the fluid (as for the coarse): a fine leaving
      // through the outlet takes its volume out of the mesh as it goes, and one
      // wholly outside (its centre booked to the nearest hull cell) books nothing.
      // The centre's own part comes last: where the ball reaches no hull face
      // of the cells it meets, it lies wholly inside, and the centre's cell
      // holds the rest of it (this saves the dearest evaluation: the centre's
      // cell is where most crossed planes meet).
      cells.assign(1, c);
      parts.assign(1, BallPart{});
      bool reaches_hull = false;
      for (std::size_t q = 0; q < cells.size(); ++q) {
        const int cell = cells[q];
        if (q > 0) {
          parts.push_back(ball_part(m, cell, x, r));
          if (parts.back().volume <= 0) continue;
        }
        const auto& cv = m.cells[cell];
        for (int k = 0; k < 4; ++k) {
          const int nb = m.neighbour[cell][k];
          if (nb >= 0 && std::find(cells.begin(), cells.end(), nb) != cells.end()) continue;
          const auto loc = face_locals(k);
          const Vec3& a = m.x[cv[loc[0]]];
          const Vec3 nk = cross(m.x[cv[loc[1]]] - a, m.x[cv[loc[2]]] - a);
          const double side = dot(x - a, nk), n2 = norm2(nk);
          if (!(side * side < r * r * n2) && n2 > 0) continue;  // |side| / |nk| >= r: the plane is out of reach
          if (nb >= 0)
            cells.push_back(nb);
          else
            reaches_hull = true;
        }
      }
      out.visit_cell.insert(out.visit_cell.end(), cells.begin(), cells.end());
      if (reaches_hull) {
        parts[0] = ball_part(m, c, x, r);
      } else {
        parts[0] = {v, s};
        for (std::size_t q = 1; q < parts.size(); ++q) {
          parts[0].volume -= parts[q].volume;
          parts[0].surface -= parts[q].surface;
        }
        parts[0].volume = std::max(parts[0].volume, 0.0);
        parts[0].surface = std::max(parts[0].surface, 0.0);
      }
      for (std::size_t q = 0; q < cells.size(); ++q)
        if (parts[q].volume > 0 || parts[q].surface > 0) book(cells[q], parts[q].volume, parts[q].surface);
    }
  };
  // The fines' parts are independent: computed in contiguous ranges on the
  // process's threads, then joined and summed into the cells in fine order,
  // so the booking is bitwise that of one thread.
  const int T = loop_threads(n);
  std::vector<Parts> by_thread(T);
#pragma omp parallel num_threads(T) if (T > 1)
  {
    // Every range is booked even when the team is smaller than asked for.
    for (int t = omp_get_thread_num(); t < T; t += omp_get_num_threads())
      book_range(n * t / T, n * (t + 1) / T, by_thread[t]);
  }
  std::size_t total = 0, visits = 0;
  for (const Parts& p : by_thread) {
    total += p.cell.size();
    visits += p.visit_cell.size();
  }
  b.part_start.reserve(n + 1);
  b.part_cell.reserve(total);
  b.part_volume.reserve(total);
  b.part_surface.reserve(total);
  if (rule == FinesBookingRule::Overlap) {
    b.visit_start.reserve(n + 1);
    b.visit_cell.reserve(visits);
  }
  for (const Parts& p : by_thread) {
    const int offset = static_cast<int>(b.part_cell.size());
    for (int st : p.start) b.part_start.push_back(offset + st);
    for (std::size_t q = 0; q < p.cell.size(); ++q) {
      b.volume[p.cell[q]] += p.volume[q];
      b.surface[p.cell[q]] += p.surface[q];
    }
    b.part_cell.insert(b.part_cell.end(), p.cell.begin(), p.cell.end());
    b.part_volume.insert(b.part_volume.end(), p.volume.begin(), p.volume.end());
    b.part_surface.insert(b.part_surface.end(), p.surface.begin(), p.surface.end());
    if (rule == FinesBookingRule::Overlap) {
      const int voffset = static_cast<int>(b.visit_cell.size());
      for (int st : p.visit_start) b.visit_start.push_back(voffset + st);
      b.visit_cell.insert(b.visit_cell.end(), p.visit_cell.begin(), p.visit_cell.end());
    }
    b.reused += p.reused;
  }
  b.part_start.push_back(static_cast<int>(b.part_cell.size()));
  if (rule == FinesBookingRule::Overlap) b.visit_start.push_back(static_cast<int>(b.visit_cell.size()));
  return b;
}

double kozeny_carman(double d, double phi) {
  const double s = 1.0 - phi;
  return d * d * phi * phi * phi / (180.0 * s * s);
}

double ergun_inertial(double b, double rho, double d, double phi) {
  return b * rho * (1.0 - phi) / (phi * phi * phi * d);
}

Medium compute_medium(const TetMesh& m, const CellGeometry& cg, const FinesBooking* fines, const FluidOptions& o) {
  const int nc = m.cell_count();
  Medium md;
  md.pore_volume.resize(nc);
  md.porosity.resize(nc);
  md.grain_diameter.resize(nc);
  md.permeability.resize(nc);
  md.inertial.resize(nc);
  // Fallback diameter for cells without solids.
  double vs_all = 0, ss_all = 0;
  for (int c = 0; c < nc; ++c) {
    vs_all += cg.solid_volume[c] + (fines ? fines->volume[c] : 0.0);
    ss_all += cg.solid_surface[c] + (fines ? fines->surface[c] : 0.0);
  }
  const double d_fallback = o.fines_diameter > 0 ? o.fines_diameter : (ss_all > 0 ? 6 * vs_all / ss_all : 1e-3);
  // A cell inside a grain holds solid without (much) sphere surface: its
  // Sauter diameter is bounded by the largest vertex sphere's diameter.
  double d_max = 0;
  for (int v = 0; v < m.vertex_count(); ++v) d_max = std::max(d_max, 2.0 * m.radius[v]);
  if (fines) d_max = std::max(d_max, d_fallback);
  // Side-wall area of each cell (its hull faces on Surface::Side) [m^2].
  const bool wall_on = o.wall_surface;
  std::vector<double> wall(wall_on ? nc : 0, 0.0);
  if (wall_on) {
    for (int f = m.interior_faces; f < m.face_count(); ++f) {
      if (m.faces[f].surface != Surface::Side) continue;
      const int c = m.faces[f].cell[0];
      const auto loc = face_locals(m.faces[f].local[0]);
      const Vec3 &a = m.x[m.cells[c][loc[0]]], &b = m.x[m.cells[c][loc[1]]], &d = m.x[m.cells[c][loc[2]]];
      wall[c] += 0.5 * norm(cross(b - a, d - a));
    }
  }
  for (int c = 0; c < nc; ++c) {
    const double vt = std::max(cg.volume[c], 0.0);
    const double vf = fines ? fines->volume[c] : 0.0;
    double vp = vt - cg.solid_volume[c] - vf;
    const double floor = o.porosity_min * vt;
    if (vp < floor || vt <= 0) {
      vp = floor;
      ++md.floored;
    }
    md.pore_volume[c] = vt > 0 ? vp : o.porosity_min * std::abs(cg.volume[c]) + 1e-300;
    const double phi = vt > 0 ? vp / vt : o.porosity_min;
    md.porosity[c] = phi;
    double d = d_fallback;
    if (o.grain_diameter == GrainDiameter::Sauter) {
      const double vs = cg.solid_volume[c] + vf, ss = cg.solid_surface[c] + (fines ? fines->surface[c] : 0.0);
      if (vs > 0 && ss > 0) d = std::min(6.0 * vs / ss, d_max > 0 ? d_max : 6.0 * vs / ss);
    }
    md.grain_diameter[c] = d;
    // Kozeny-Carman's porosity: the cell's, or (KcPorosity::CoarsePores) that
    // of the space between the coarse, filled by the fines.
    double phi_k = phi;
    if (o.kc_porosity == KcPorosity::CoarsePores) {
      const double vc = vt - cg.solid_volume[c];  // the coarse pore space
      phi_k = vc > 0 ? std::max(vp, floor) / std::max(vc, floor) : o.porosity_min;
    }
    const double phi_kc = std::min(phi_k, o.porosity_max_kc);
    // Mehta & Hawley's wall factor: the solid surface that d and phi_kc
    // imply, 6 (1 - phi_kc) V / d, plus the wall's area.
    double wall_factor = 1.0;
    if (!wall.empty() && wall[c] > 0 && vt > 0)
      wall_factor = std::min(1.0 + wall[c] * d / (6.0 * (1.0 - phi_kc) * vt), kMaxWallFactor);
    md.permeability[c] = kozeny_carman(d, phi_kc) / (wall_factor * wall_factor);
    md.inertial[c] = ergun_inertial(o.ergun_inertial, o.density, d, phi_kc) * wall_factor;
  }
  return md;
}

Medium uniform_medium(const CellGeometry& cg, double porosity, double permeability) {
  const std::size_t nc = cg.volume.size();
  Medium md;
  md.pore_volume.resize(nc);
  md.porosity.assign(nc, porosity);
  md.grain_diameter.assign(nc, 0.0);
  md.permeability.assign(nc, permeability);
  md.inertial.assign(nc, 0.0);  // linear (Darcy) unless set
  for (std::size_t c = 0; c < nc; ++c) md.pore_volume[c] = porosity * cg.volume[c];
  return md;
}

namespace {

void fill_conductances(FlowNetwork& net, const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                       const Medium& md, const FluidOptions& o) {
  const bool open = o.face_area == FaceArea::Open;
  const bool inertia = o.flow_law == FlowLaw::Forchheimer && md.inertial.size() == md.permeability.size();
  if (inertia) {
    net.inertia.resize(net.g.size());
    net.binertia.resize(net.bg.size());
  } else {
    net.inertia.clear();
    net.binertia.clear();
  }
  for (int f = 0; f < m.interior_faces; ++f) {
    const int a = m.faces[f].cell[0], b = m.faces[f].cell[1];
    const double ka = md.permeability[a], kb = md.permeability[b];
    const double kf = ka + kb > 0 ? 2.0 * ka * kb / (ka + kb) : 0.0;
    const Vec3 d = cg.centroid[b] - cg.centroid[a];
    const double len = o.face_distance == FaceDistance::Normal ? std::abs(dot(d, fg.normal[f])) : norm(d);
    const double area = open ? fg.open_area[f] : fg.area[f];
    net.g[f] = len > 0 ? kf * area / (o.viscosity * len) : 0.0;
    if (inertia) net.inertia[f] = area > 0 ? 0.5 * (md.inertial[a] + md.inertial[b]) * kf / (o.viscosity * area) : 0.0;
  }
  for (int f = m.interior_faces; f < m.face_count(); ++f) {
    const int b = f - m.interior_faces, c = m.faces[f].cell[0];
    // Floor: flat wall cells put their centroid almost on the face, and an
    // unbounded K A / (mu L) makes the inlet flux a difference of nearly
    // equal pressures times a huge conductance (round-off in the balance).
    const double len = std::max(distance_to_face(m, f, cg.centroid[c]), 0.05 * std::cbrt(std::abs(cg.volume[c])));
    const double area = open ? fg.open_area[f] : fg.area[f];
    net.bg[b] = len > 0 ? md.permeability[c] * area / (o.viscosity * len) : 0.0;
    if (inertia) net.binertia[b] = area > 0 ? md.inertial[c] * md.permeability[c] / (o.viscosity * area) : 0.0;
  }
  net.pore_volume = md.pore_volume;
  if (inertia) {
    net.g_darcy = net.g;
    net.bg_darcy = net.bg;
  } else {
    net.g_darcy.clear();
    net.bg_darcy.clear();
  }
}

}  // namespace

FlowNetwork build_network(const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg, const Medium& md,
                          const FluidOptions& o) {
  FlowNetwork net;
  net.cells = m.cell_count();
  const int ni = m.interior_faces, nb = m.face_count() - ni;
  net.face_a.resize(ni);
  net.face_b.resize(ni);
  net.g.resize(ni);
  for (int f = 0; f < ni; ++f) {
    net.face_a[f] = m.faces[f].cell[0];
    net.face_b[f] = m.faces[f].cell[1];
  }
  net.bcell.resize(nb);
  net.bsurface.resize(nb);
  net.bg.resize(nb);
  for (int b = 0; b < nb; ++b) {
    net.bcell[b] = m.faces[ni + b].cell[0];
    net.bsurface[b] = m.faces[ni + b].surface;
  }
  fill_conductances(net, m, cg, fg, md, o);
  return net;
}

bool update_network(FlowNetwork& net, const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                    const Medium& md, const FluidOptions& o) {
  if (net.cells != m.cell_count() || net.interior_faces() != m.interior_faces ||
      net.boundary_faces() != m.face_count() - m.interior_faces) {
    return false;
  }
  fill_conductances(net, m, cg, fg, md, o);
  return true;
}

}  // namespace dfmdem::fluid
