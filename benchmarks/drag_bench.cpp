// Micro-benchmark of the batched drag kernel (src/coupling/drag_kernel.cpp),
// the per-DEM-step cost of every fine in a coupled run: an S4-sized batch of
// 13,733 fines, with and without the explicit-step cap (runs use the cap),
// with a share of the fines at rest relative to the fluid (w = 0).
//   build/benchmarks/dfmdem_microbench --benchmark_filter=Drag
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "coupling/drag.hpp"

namespace {

void BM_DragKernel(benchmark::State& state) {
  const bool cap = state.range(0) != 0;
  const int resting_percent = static_cast<int>(state.range(1));
  const std::size_t n = 13733;
  const dfmdem::FluidProperties water{999.75, 1.0e-3};
  const dfmdem::DragCoefficients c = dfmdem::drag_coefficients(dfmdem::DragModel::DiFelice, water, 8e-4, 0.4);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1e-2, 1e-2);
  std::vector<double> wx(n), wy(n), wz(n), k(n, c.k), c0(n, c.c0), coef(n, c.coef), lp(n, c.ln_phi),
      p37(n, c.phi_37), s_max(n, 1e300), fx(n), fy(n), fz(n), re(n);
  for (std::size_t j = 0; j < n; ++j) {
    const bool rest = static_cast<int>(j % 100) < resting_percent;
    wx[j] = rest ? 0.0 : U(rng);
    wy[j] = rest ? 0.0 : U(rng);
    wz[j] = rest ? 0.0 : U(rng);
  }
  const dfmdem::DragBatch in{wx.data(), wy.data(), wz.data(), k.data(),   c0.data(),
                             coef.data(), lp.data(), p37.data(), cap ? s_max.data() : nullptr};
  for (auto _ : state) {
    dfmdem::drag_forces(n, in, fx.data(), fy.data(), fz.data(), re.data());
    benchmark::DoNotOptimize(fx.data());
    benchmark::DoNotOptimize(fy.data());
    benchmark::DoNotOptimize(fz.data());
    benchmark::DoNotOptimize(re.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

}  // namespace

BENCHMARK(BM_DragKernel)->ArgNames({"cap", "resting%"})->Args({0, 0})->Args({1, 0})->Args({1, 50});
