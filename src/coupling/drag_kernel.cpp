// Drag forces of many fines at once (SoA), the hot loop of a coupled step.
// Compiled with -ffast-math so that exp/log10 vectorise (src/CMakeLists.txt);
// the zero-velocity limit is reached without a branch (w2 + 1e-300).
#include <algorithm>
#include <cmath>
#include <limits>

#include "coupling/drag.hpp"

namespace dfmdem {

namespace {

constexpr double kMaxLg = 37.0;

template <bool kCap>
void drag_loop(std::size_t n, const DragBatch& in, double* __restrict fx, double* __restrict fy,
               double* __restrict fz, double* __restrict re) {
  const double* __restrict wx = in.wx;
  const double* __restrict wy = in.wy;
  const double* __restrict wz = in.wz;
  const double* __restrict k = in.k;
  const double* __restrict c0 = in.c0;
  const double* __restrict coef = in.coef;
  const double* __restrict ln_phi = in.ln_phi;
  const double* __restrict phi_37 = in.phi_37;
  const double* __restrict s_max = in.s_max;
#pragma omp simd
  for (std::size_t j = 0; j < n; ++j) {
    const double w2 = wx[j] * wx[j] + wy[j] * wy[j] + wz[j] * wz[j] + 1e-300;
    const double speed = std::sqrt(w2);
    const double root = 0.63 * std::sqrt(speed) + c0[j];
    const double r = k[j] * speed;
    // |lg| <= 37 keeps the inner exp above -700: beyond it the vector exp
    // takes its slow scalar path (resting fines, Re ~ 1e-147), while
    // exp(-0.5 * 37^2) ~ 1e-297 already leaves phi_factor exactly phi^-3.7.
    const double lg = std::clamp(1.5 - std::log10(r), -kMaxLg, kMaxLg);
    const double phi_factor = phi_37[j] * std::exp(0.65 * std::exp(-0.5 * lg * lg) * ln_phi[j]);
    double s = coef[j] * root * root * phi_factor;
    // A select of values, not std::min: its reference result (an address
    // chosen per lane) kept GCC 12 from vectorising the capped loop (3x slower).
    if constexpr (kCap) s = s < s_max[j] ? s : s_max[j];
    fx[j] = s * wx[j];
    fy[j] = s * wy[j];
    fz[j] = s * wz[j];
    re[j] = r;
  }
}

template <bool kCap>
void resistance_loop(std::size_t n, const ResistanceBatch& in, double* __restrict fx, double* __restrict fy,
                     double* __restrict fz, double* __restrict re) {
  const double* __restrict wx = in.wx;
  const double* __restrict wy = in.wy;
  const double* __restrict wz = in.wz;
  const double* __restrict a = in.a;
  const double* __restrict b = in.b;
  const double* __restrict k = in.k;
  const double* __restrict s_max = in.s_max;
#pragma omp simd
  for (std::size_t j = 0; j < n; ++j) {
    const double speed = std::sqrt(wx[j] * wx[j] + wy[j] * wy[j] + wz[j] * wz[j]);
    double s = a[j] * (1.0 + b[j] * speed);
    if constexpr (kCap) s = s < s_max[j] ? s : s_max[j];
    fx[j] = s * wx[j];
    fy[j] = s * wy[j];
    fz[j] = s * wz[j];
    re[j] = k[j] * speed;
  }
}

}  // namespace

void resistance_forces(std::size_t n, const ResistanceBatch& in, double* fx, double* fy, double* fz, double* re) {
  if (in.s_max)
    resistance_loop<true>(n, in, fx, fy, fz, re);
  else
    resistance_loop<false>(n, in, fx, fy, fz, re);
}

void drag_forces(std::size_t n, const DragBatch& in, double* fx, double* fy, double* fz, double* re) {
  if (in.s_max)
    drag_loop<true>(n, in, fx, fy, fz, re);
  else
    drag_loop<false>(n, in, fx, fy, fz, re);
}

}  // namespace dfmdem
