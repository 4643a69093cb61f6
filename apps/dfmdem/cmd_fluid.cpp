// Fluid subcommands: `dfmdem bench fluid` (one full fluid update and one
// re-solve on a shared packing, shared/bench/PROTOCOL.md) and seepage-only
// runs (S1, `[simulation] kind = "seepage"`, see seepage_run.cpp).
#include <fmt/format.h>

#include <chrono>
#include <exception>
#include <string>

#include "commands.hpp"
#include "fluid/dfm.hpp"
#include "io/packing.hpp"

namespace dfmdem::cli {

namespace {

struct BenchFluidArgs {
  std::string packing;
  std::string vertices = "all";
  std::string backend = "cholmod";
  double rcut = 0.0;
  double dp = 1e4;
};

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int bench_fluid(const BenchFluidArgs& a) {
  using namespace dfmdem::fluid;
  const Packing pk = read_packing(a.packing);
  const double cut = a.rcut > 0 ? a.rcut : bimodal_radius_cut(pk.spheres);
  std::vector<Vec3> vx, fx;
  std::vector<double> vr, fr;
  double fines_d = 0;
  for (const auto& s : pk.spheres) {
    const bool fine = cut > 0 && s.r <= cut;
    if (a.vertices == "all" || !fine) {
      vx.push_back(s.x);
      vr.push_back(s.r);
    } else {
      fx.push_back(s.x);
      fr.push_back(s.r);
    }
    if (fine) fines_d += 2 * s.r;
  }
  DfmSetup setup;
  setup.container = Container::snapped_box(pk.lo, pk.hi);
  setup.options.scheme = Scheme::Steady;
  setup.options.viscosity = 1e-3;
  setup.options.backend = a.backend == "ldlt" ? LinearBackend::EigenLDLT
                          : a.backend == "cg" ? LinearBackend::ConjugateGradient
                                              : LinearBackend::Cholmod;
  DfmFluid fluid(setup);
  const BoundaryPressure bc = BoundaryPressure::top_bottom(a.dp, 0.0);
  // First update: triangulation + geometry + fines + permeability + factorization + solve.
  const double t0 = now_s();
  fluid.rebuild(vx, vr, fx, fr);
  const UpdateTimings build = fluid.timings();
  const StepResult r1 = fluid.solve(bc, 0.0);
  const double first_s = now_s() - t0;
  const double solve1 = fluid.timings().solve;
  // Re-solve on the same mesh and matrix: new boundary pressure, factor reused.
  const BoundaryPressure bc2 = BoundaryPressure::top_bottom(2 * a.dp, 0.0);
  const double t1 = now_s();
  const StepResult r2 = fluid.solve(bc2, 0.0);
  const double resolve_s = now_s() - t1;
  // Moving-mesh step (same topology, new geometry): geometry + fines + network + refactorization + solve.
  std::vector<Vec3> moved = vx;
  for (std::size_t i = 0; i < moved.size(); ++i) moved[i].z += 1e-3 * vr[i] * ((i % 7) / 7.0 - 0.5);
  const double t2 = now_s();
  fluid.move(moved, fx, fr);
  fluid.solve(bc, 0.0);
  const double move_s = now_s() - t2;
  const auto& b = setup.container;
  const double k = setup.options.viscosity * r1.inflow * b.height() / (b.section_area() * a.dp);
  fmt::print("packing {}: {} spheres, {} vertices ({} + {} virtual), {} fines located, {} cells, {} faces, backend {}\n",
             a.packing, pk.spheres.size(), fluid.mesh().vertex_count(), fluid.mesh().particle_vertices,
             fluid.mesh().vertex_count() - fluid.mesh().particle_vertices, fx.size(), fluid.mesh().cell_count(),
             fluid.mesh().face_count(), a.backend);
  fmt::print("first update {:.4f} s: triangulate {:.4f}, geometry {:.4f}, fines {:.4f}, permeability+network {:.4f}, "
             "factorize+solve {:.4f}\n",
             first_s, build.triangulate, build.geometry, build.fines, build.network, solve1);
  fmt::print("re-solve {:.5f} s (iterations {}); moved-mesh update {:.4f} s; balance {:.1e} / {:.1e}; "
             "permeability {:.3e} m^2; clipped cells {}\n",
             resolve_s, r2.iterations, move_s, r1.balance_error, r2.balance_error, k, fluid.cells().clipped_count);
  fmt::print("RESULT tool=dfmdem kind=fluid vertices={} cells={} first_s={:.6f} resolve_s={:.6f}\n", a.vertices,
             fluid.mesh().cell_count(), first_s, resolve_s);
  return kExitOk;
}

}  // namespace

void register_bench_fluid(CLI::App& bench, int* exit_code) {
  auto* sub = bench.add_subcommand("fluid", "one full fluid update and one re-solve on a packing (shared/bench/PROTOCOL.md)");
  auto args = std::make_shared<BenchFluidArgs>();
  sub->add_option("--packing", args->packing, "packing file (x y z r per line, metres)")->required()->check(CLI::ExistingFile);
  sub->add_option("--vertices", args->vertices, "all: every sphere is a vertex (YADE FlowEngine's work); coarse: coarse only, fines located and booked")
      ->check(CLI::IsMember({"all", "coarse"}));
  sub->add_option("--rcut", args->rcut, "radius cut between fines and coarse [m] (default: the bimodal gap)")->check(CLI::NonNegativeNumber);
  sub->add_option("--backend", args->backend, "linear solver: cholmod, ldlt or cg")->check(CLI::IsMember({"cholmod", "ldlt", "cg"}));
  sub->add_option("--dp", args->dp, "pressure difference top - bottom [Pa]")->check(CLI::PositiveNumber);
  sub->callback([args, exit_code] {
    try {
      *exit_code = bench_fluid(*args);
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "dfmdem bench fluid: {}\n", e.what());
      *exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      fmt::print(stderr, "dfmdem bench fluid: {}\n", e.what());
      *exit_code = kExitRuntime;
    }
  });
}

}  // namespace dfmdem::cli
