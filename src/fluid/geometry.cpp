// Cell and face geometry (SPEC §5.2).
#include "fluid/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dfmdem::fluid {

double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double lu = norm(u), lv = norm(v), lw = norm(w);
  const double num = std::abs(dot(u, cross(v, w)));
  const double den = lu * lv * lw + dot(u, v) * lw + dot(u, w) * lv + dot(v, w) * lu;
  return 2.0 * std::atan2(num, den);
}

double corner_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, v = c - a;
  return std::atan2(norm(cross(u, v)), dot(u, v));
}

CellGeometry cell_geometry(const TetMesh& m, double porosity_min) {
  const int nc = m.cell_count();
  CellGeometry g;
  g.volume.resize(nc);
  g.centroid.resize(nc);
  g.solid_angle.resize(nc);
  g.solid_volume.resize(nc);
  g.solid_surface.resize(nc);
  g.vertex_surface.assign(nc, {0.0, 0.0, 0.0, 0.0});
  g.clipped.assign(nc, 0);
  for (int c = 0; c < nc; ++c) {
    const auto& v = m.cells[c];
    const Vec3 p[4] = {m.x[v[0]], m.x[v[1]], m.x[v[2]], m.x[v[3]]};
    const double vol = signed_volume(p[0], p[1], p[2], p[3]);
    g.volume[c] = vol;
    g.centroid[c] = (p[0] + p[1] + p[2] + p[3]) * 0.25;
    if (vol <= 0) ++g.inverted_count;
    double vs = 0, ss = 0;
    bool clip = false;
    for (int k = 0; k < 4; ++k) {
      const double om = solid_angle(p[k], p[(k + 1) % 4], p[(k + 2) % 4], p[(k + 3) % 4]);
      g.solid_angle[c][k] = om;
      const double r = m.radius[v[k]];
      if (r <= 0) continue;
      vs += om * r * r * r / 3.0;
      ss += om * r * r;
      g.vertex_surface[c][k] = om * r * r;
      // Height of vertex k over the opposite face: 3 V / area.
      const Vec3 a = p[(k + 1) % 4], b = p[(k + 2) % 4], d = p[(k + 3) % 4];
      const double area = 0.5 * norm(cross(b - a, d - a));
      const double h = area > 0 ? 3.0 * std::abs(vol) / area : 0.0;
      if (r > h) {
        // The sphere reaches past the opposite face: remove the cap beyond
        // that plane, pi (r - h)^2 (2 r + h) / 3, scaled by the share of the
        // cap's base circle the face can cover (approximation, see docs).
        const double cap = std::numbers::pi * (r - h) * (r - h) * (2 * r + h) / 3.0;
        const double base = std::numbers::pi * (r * r - h * h);
        const double removed = cap * std::min(1.0, base > 0 ? area / base : 1.0);
        vs -= std::min(removed, om * r * r * r / 3.0);
        clip = true;
      }
    }
    const double cap = (1.0 - porosity_min) * std::max(vol, 0.0);
    if (vs > cap) clip = true;
    if (clip) {
      vs = std::min(vs, cap);
      g.clipped[c] = 1;
      ++g.clipped_count;
    }
    g.solid_volume[c] = vs;
    g.solid_surface[c] = ss;
  }
  return g;
}

FaceGeometry face_geometry(const TetMesh& m, double open_area_min_fraction) {
  const int nf = m.face_count();
  FaceGeometry g;
  g.area.resize(nf);
  g.open_area.resize(nf);
  g.centroid.resize(nf);
  g.normal.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const Face& face = m.faces[f];
    const auto& cv = m.cells[face.cell[0]];
    const auto loc = face_locals(face.local[0]);
    const int ia = cv[loc[0]], ib = cv[loc[1]], id = cv[loc[2]];
    const Vec3 a = m.x[ia], b = m.x[ib], d = m.x[id];
    Vec3 n = cross(b - a, d - a);
    const double twice = norm(n);
    g.area[f] = 0.5 * twice;
    g.centroid[f] = (a + b + d) / 3.0;
    n = twice > 0 ? n / twice : Vec3{};
    // Orient out of cell[0]: away from its opposite vertex.
    if (dot(n, m.x[cv[face.local[0]]] - a) > 0) n = -n;
    g.normal[f] = n;
    double sectors = 0;
    const double ra = m.radius[ia], rb = m.radius[ib], rd = m.radius[id];
    if (ra > 0) sectors += 0.5 * corner_angle(a, b, d) * ra * ra;
    if (rb > 0) sectors += 0.5 * corner_angle(b, d, a) * rb * rb;
    if (rd > 0) sectors += 0.5 * corner_angle(d, a, b) * rd * rd;
    g.open_area[f] = std::max(g.area[f] - sectors, open_area_min_fraction * g.area[f]);
  }
  return g;
}

double distance_to_face(const TetMesh& m, int f, const Vec3& x) {
  const Face& face = m.faces[f];
  const auto& cv = m.cells[face.cell[0]];
  const auto loc = face_locals(face.local[0]);
  const Vec3 a = m.x[cv[loc[0]]], b = m.x[cv[loc[1]]], d = m.x[cv[loc[2]]];
  const Vec3 n = cross(b - a, d - a);
  const double l = norm(n);
  return l > 0 ? std::abs(dot(x - a, n)) / l : 0.0;
}

}  // namespace dfmdem::fluid
