#include "fluid/velocity.hpp"

#include <algorithm>
#include <cmath>

#include "fluid/solver.hpp"

namespace dfmdem::fluid {

namespace {

// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations:
// a is overwritten (its diagonal holds the eigenvalues), column k of e is the
// eigenvector of a[k][k].
void jacobi_eigen(double a[3][3], double e[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e[i][j] = i == j ? 1.0 : 0.0;
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (!(off > 1e-30 * diag)) return;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {  // a <- a J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // a <- J^T a
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double ekp = e[k][p], ekq = e[k][q];
          e[k][p] = c * ekp - s * ekq;
          e[k][q] = s * ekp + c * ekq;
        }
      }
    }
  }
}

}  // namespace

CellVelocities cell_velocities(const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                               const std::vector<double>& porosity, const FlowNetwork& net,
                               const BoundaryPressure& bc, const std::vector<double>& p) {
  return velocities_from_fluxes(m, cg, fg, porosity, face_fluxes(net, p), boundary_fluxes(net, bc, p));
}

CellVelocities velocities_from_fluxes(const TetMesh& m, const CellGeometry& cg, const FaceGeometry& fg,
                                      const std::vector<double>& porosity, const std::vector<double>& q,
                                      const std::vector<double>& qb, double ratio) {
  const int nc = m.cell_count();
  // sum[c] = sum_f Q_f (x_f - x_c): the volume integral of the Darcy flux of
  // any field with these face fluxes (no division by the volume yet).
  std::vector<Vec3> sum(nc);
  for (int f = 0; f < m.interior_faces; ++f) {
    const int a = m.faces[f].cell[0], b = m.faces[f].cell[1];
    sum[a] += (fg.centroid[f] - cg.centroid[a]) * q[f];
    sum[b] -= (fg.centroid[f] - cg.centroid[b]) * q[f];
  }
  for (int b = 0; b < static_cast<int>(qb.size()); ++b) {
    const int f = m.interior_faces + b, c = m.faces[f].cell[0];
    sum[c] += (fg.centroid[f] - cg.centroid[c]) * qb[b];
  }
  CellVelocities v;
  v.interstitial.resize(nc);
  v.darcy.resize(nc);
  for (int c = 0; c < nc; ++c) {
    v.darcy[c] = cg.volume[c] > 0 ? sum[c] / cg.volume[c] : Vec3{};
    v.interstitial[c] = porosity[c] > 0 ? v.darcy[c] / porosity[c] : Vec3{};
  }
  if (ratio <= 0) return v;
  // Directions a cell's own faces cannot resolve. With a_f = A_f n_f the
  // face fluxes of a uniform q are a_f . q, so M = sum_f a_f a_f^T tells how
  // well they determine q; a flat cell (all n_f nearly parallel) has a tiny
  // eigenvalue for the in-plane directions, along which the divergence
  // formula divides flux errors by the tiny volume. Along those directions
  // the velocity is the pore-volume mean interstitial velocity of the face
  // neighbours, sum_nb sum[nb] / sum_nb phi_nb V_nb (exact for uniform flow).
  for (int c = 0; c < nc; ++c) {
    double M[3][3] = {};
    for (int i = 0; i < 4; ++i) {
      const int f = m.cell_face[c][i];
      const Vec3 a = fg.normal[f] * fg.area[f];
      for (int r = 0; r < 3; ++r)
        for (int s = 0; s < 3; ++s) M[r][s] += a[r] * a[s];
    }
    const double tr = M[0][0] + M[1][1] + M[2][2];
    const double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                       M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                       M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    // mu_min / mu_max >= 4 det / tr^3 (mu_mid mu_max <= (tr / 2)^2, mu_max <= tr):
    // most cells pass this test without an eigen-decomposition.
    if (cg.volume[c] > 0 && 4 * det >= ratio * tr * tr * tr) continue;
    Vec3 nb_sum;
    double nb_pore = 0;
    for (int i = 0; i < 4; ++i) {
      const int nb = m.neighbour[c][i];
      if (nb < 0 || cg.volume[nb] <= 0) continue;
      nb_sum += sum[nb];
      nb_pore += std::max(porosity[nb], 0.0) * cg.volume[nb];
    }
    const Vec3 v_nb = nb_pore > 0 ? nb_sum / nb_pore : Vec3{};
    double e[3][3];
    jacobi_eigen(M, e);
    const double mu_max = std::max({M[0][0], M[1][1], M[2][2]});
    const Vec3 q_own = v.darcy[c], q_nb = v_nb * porosity[c];
    Vec3 qc;
    bool replaced = false;
    for (int k = 0; k < 3; ++k) {
      const Vec3 ek{e[0][k], e[1][k], e[2][k]};
      const bool resolved = cg.volume[c] > 0 && M[k][k] >= ratio * mu_max;
      qc += ek * dot(ek, resolved ? q_own : q_nb);
      replaced = replaced || !resolved;
    }
    if (!replaced) continue;
    ++v.degenerate;
    v.darcy[c] = qc;
    v.interstitial[c] = porosity[c] > 0 ? qc / porosity[c] : Vec3{};
  }
  // Bound: a cell's Darcy speed is at most kMaxOverFaceFlux times the
  // largest flux density through the faces of the cell and of its face
  // neighbours (a uniform q puts at least |q| / sqrt(3) through one face of a
  // well-shaped tetrahedron; a flat cell's own faces may all lie along q,
  // its neighbours' do not). Degenerate cells of running meshes, whose tiny
  // volume divides the flux errors, reached pore Reynolds numbers of 9e8 in
  // S3 and dragged their fines at 49 m/s.
  std::vector<double> face_max(nc, 0.0);
  for (int c = 0; c < nc; ++c) {
    for (int i = 0; i < 4; ++i) {
      const int f = m.cell_face[c][i];
      const int b = f - m.interior_faces;
      const double flux = b < 0 ? q[f] : (b < static_cast<int>(qb.size()) ? qb[b] : 0.0);
      if (fg.area[f] > 0) face_max[c] = std::max(face_max[c], std::abs(flux) / fg.area[f]);
    }
  }
  for (int c = 0; c < nc; ++c) {
    double around = face_max[c];
    for (int i = 0; i < 4; ++i)
      if (m.neighbour[c][i] >= 0) around = std::max(around, face_max[m.neighbour[c][i]]);
    const double speed = norm(v.darcy[c]), cap = kMaxOverFaceFlux * around;
    if (speed > cap) {
      const double k = cap / speed;
      v.darcy[c] *= k;
      v.interstitial[c] *= k;
      ++v.capped;
    }
  }
  return v;
}

}  // namespace dfmdem::fluid
