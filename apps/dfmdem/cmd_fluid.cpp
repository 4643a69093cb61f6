// Fluid subcommands: `dfmdem bench fluid` (one full fluid update and one
// re-solve on a benchmark packing, docs/benchmarks.md) and seepage-only
// runs (S1, `[simulation] kind = "seepage"`: profile.csv, summary.json and
// plots/profile.png with the analytic solution).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include "commands.hpp"
#include "dem/engine.hpp"
#include "dfmdem/version.hpp"
#include "fluid/dfm.hpp"
#include "fluid/seepage.hpp"
#include "core/atomic_file.hpp"
#include "core/packing.hpp"
#include "scenario/scenario_reader.hpp"
#include "sim/seepage_run.hpp"

namespace dfmdem::cli {

namespace {

struct BenchFluidArgs {
  std::string packing;
  std::string vertices = "all";
  std::string backend = "auto";
  std::string container = "box";
  double rcut = 0.0;
  double dp = 1e4;
  int threads = 1;
  std::string flow_law = "darcy";
  double remesh_move = 1e-4;  // vertex displacement of the running remesh, in radii
  double wall_spacing = 2.0;     // wall lattice spacing / volume-weighted mean vertex radius
  double wall_projection = 1.5;  // projection distance / wall lattice spacing
};

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int bench_fluid(const BenchFluidArgs& a) {
  using namespace dfmdem::fluid;
  // OpenMP threads, which the OpenMP build of OpenBLAS (CHOLMOD's supernodal
  // BLAS) follows too; left at the runtime's default it would take every core
  // and, on a busy machine, spin against the other jobs.
  set_process_threads(a.threads);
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
  if (a.container == "cylinder") {  // vertical axis through the box centre, radius half its x side
    const Container b = setup.container;
    setup.container = Container::cylinder(0.5 * (b.lo.x + b.hi.x), 0.5 * (b.lo.y + b.hi.y), 0.5 * (b.hi.x - b.lo.x),
                                          b.lo.z, b.hi.z);
  }
  setup.virtuals.spacing_factor = a.wall_spacing;
  setup.virtuals.projection_factor = a.wall_projection;
  setup.options.scheme = Scheme::Steady;
  setup.options.flow_law = a.flow_law == "darcy" ? FlowLaw::Darcy : FlowLaw::Forchheimer;
  setup.options.viscosity = 1e-3;
  setup.options.backend = a.backend == "auto"   ? LinearBackend::Auto
                          : a.backend == "ldlt" ? LinearBackend::EigenLDLT
                          : a.backend == "cg" ? LinearBackend::ConjugateGradient
                                              : LinearBackend::Cholmod;
  auto fluid_owner = std::make_unique<DfmFluid>(setup);
  DfmFluid& fluid = *fluid_owner;
  const BoundaryPressure bc = BoundaryPressure::top_bottom(a.dp, 0.0);
  // First update: triangulation + geometry + fines + permeability + factorization + solve.
  const double t0 = now_s();
  fluid.rebuild(vx, vr, fx, fr);
  const UpdateTimings build = fluid.timings();
  // Initial guess (used by CG only): the linear profile between the plates.
  {
    const auto& b = setup.container;
    for (int c = 0; c < fluid.mesh().cell_count(); ++c) {
      fluid.pressure()[c] = a.dp * (fluid.cells().centroid[c].z - b.lo.z) / b.height();
    }
  }
  const StepResult r1 = fluid.solve(bc, 0.0);
  const double first_s = now_s() - t0;
  const double solve1 = fluid.timings().solve;
  const auto ph = fluid.solver().last_times();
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
  const StepResult r3 = fluid.solve(bc, 0.0);
  const double move_s = now_s() - t2;
  const UpdateTimings mt = fluid.timings();
  const auto mph = fluid.solver().last_times();
  const auto& b = setup.container;
  const double k = setup.options.viscosity * r1.inflow * b.height() / (b.section_area() * a.dp);
  const LinearBackend used = fluid.solver().backend();
  const char* used_name = used == LinearBackend::Cholmod ? "cholmod" : used == LinearBackend::EigenLDLT ? "ldlt" : "cg";
  fmt::print("packing {}: {} spheres, {} vertices ({} + {} virtual), {} fines located, {} cells, {} faces, backend {}\n",
             a.packing, pk.spheres.size(), fluid.mesh().vertex_count(), fluid.mesh().particle_vertices,
             fluid.mesh().vertex_count() - fluid.mesh().particle_vertices, fx.size(), fluid.mesh().cell_count(),
             fluid.mesh().face_count(), used_name);
  fmt::print("first update {:.4f} s: triangulate {:.4f}, geometry {:.4f}, fines {:.4f}, permeability+network {:.4f}, "
             "pressure {:.4f} (analyze {:.4f}, factorize {:.4f}, solve {:.4f})\n",
             first_s, build.triangulate, build.geometry, build.fines, build.network, solve1, ph.analyze, ph.factorize,
             ph.solve);
  if (fluid.solver().factor_nonzeros() >= 0)
    fmt::print("CHOLMOD factor: nnz(L) {} ({} per unknown)\n", fluid.solver().factor_nonzeros(),
               fluid.solver().factor_nonzeros() / std::max(1, fluid.mesh().cell_count()));
  fmt::print("re-solve {:.5f} s (iterations {}); balance {:.1e} / {:.1e}; permeability {:.3e} m^2; clipped cells {}\n",
             resolve_s, r2.iterations, r1.balance_error, r2.balance_error, k, fluid.cells().clipped_count);
  fmt::print("moved-mesh update {:.4f} s: geometry {:.4f}, fines {:.4f}, permeability+network {:.4f}, pressure {:.4f} "
             "(factorize {:.4f}, solve {:.4f}, {} stale-factor CG iterations{}); balance {:.1e}\n",
             move_s, mt.geometry, mt.fines, mt.network, mt.solve, mph.factorize, mph.solve, r3.iterations,
             r3.refactorized ? ", refactorized" : "", r3.balance_error);
  const int cells = fluid.mesh().cell_count();
  // A remesh in a running simulation: the vertices have moved on (by
  // remesh_move radii, in a fixed pseudo-random direction each) and the mesh
  // is rebuilt as a suffusion run rebuilds it at a fluid step: the moved
  // triangulation is tried first, a Delaunay one whose cells are the current
  // ones keeps the cell order, the solver's analysis and its factor (as the
  // stale-factor CG's preconditioner); otherwise CGAL triangulates anew and
  // the state is transferred.
  // Two such remeshes; the second is timed: the first new pattern after the
  // first mesh is ordered by METIS, later ones carry that order over (as in
  // a running simulation after its first rebuild).
  const auto drift = [&](const std::vector<Vec3>& from, int seed) {
    std::vector<Vec3> out = from;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double k = static_cast<double>(i + 1 + seed * 1000003);
      const double u = std::sin(12.9898 * k) * 43758.5453, w = std::sin(78.233 * k) * 12345.6789;
      const double th = 2 * M_PI * (u - std::floor(u)), ph = std::acos(2 * (w - std::floor(w)) - 1);
      out[i] += (a.remesh_move * vr[i]) * Vec3{std::sin(ph) * std::cos(th), std::sin(ph) * std::sin(th), std::cos(ph)};
    }
    return out;
  };
  const std::vector<Vec3> drifted1 = drift(moved, 1);  // from where the moved-mesh step left the vertices
  fluid.rebuild(drifted1, vr, fx, fr);
  fluid.solve(bc, 0.0);
  const std::vector<Vec3> drifted = drift(drifted1, 2);
  const int kept0 = fluid.rebuilds_kept(), fact0 = fluid.solver().factorizations(), an0 = fluid.solver().analyses();
  const double t4 = now_s();
  fluid.rebuild(drifted, vr, fx, fr);
  const StepResult r4 = fluid.solve(bc, 0.0);
  const double running_s = now_s() - t4;
  const UpdateTimings rt = fluid.timings();
  const auto rph = fluid.solver().last_times();
  fmt::print("second remesh in a running simulation (vertices moved {:g} radii each time) {:.4f} s: {}; triangulate {:.4f}, geometry "
             "{:.4f}, fines {:.4f} ({} of {} fines' parts carried from the old cells), permeability+network {:.4f}, pressure {:.4f} (analyses {}, factorizations {}, "
             "{} stale-factor CG iterations; last call: analyze {:.4f}, factorize {:.4f}, solve {:.4f}); balance {:.1e}\n",
             a.remesh_move, running_s, fluid.rebuilds_kept() > kept0 ? "topology kept" : "new topology, state transferred",
             rt.triangulate, rt.geometry, rt.fines, fluid.fines().reused, fx.size(), rt.network, rt.solve, fluid.solver().analyses() - an0,
             fluid.solver().factorizations() - fact0, r4.iterations, rph.analyze, rph.factorize, rph.solve,
             r4.balance_error);
  // The same full update once more in this process, after the first fluid is
  // gone (its memory reused): a rebuild from scratch, without the running
  // mesh's history.
  fluid_owner.reset();
  double warm_s = 0;
  {
    DfmFluid again(setup);
    const double t3 = now_s();
    again.rebuild(vx, vr, fx, fr);
    again.solve(bc, 0.0);
    warm_s = now_s() - t3;
    const UpdateTimings wt = again.timings();
    const auto wph = again.solver().last_times();
    fmt::print("full update from scratch, warm process {:.4f} s: triangulate {:.4f}, geometry {:.4f}, fines {:.4f}, "
               "permeability+network {:.4f}, pressure {:.4f} (analyze {:.4f}, factorize {:.4f}, solve {:.4f})\n",
               warm_s, wt.triangulate, wt.geometry, wt.fines, wt.network, wt.solve, wph.analyze, wph.factorize,
               wph.solve);
  }
  fmt::print("RESULT tool=dfmdem kind=fluid vertices={} cells={} first_s={:.6f} resolve_s={:.6f} warm_update_s={:.6f} "
             "remesh_running_s={:.6f}\n",
             a.vertices, cells, first_s, resolve_s, warm_s, running_s);
  return kExitOk;
}

}  // namespace

int run_seepage_scenario(const std::string& scenario_path, const std::string& out_dir, bool overwrite) {
  try {
    const std::string script = data_file("plot_seepage_profile.py");
    return dfmdem::run_seepage_scenario(scenario_path, out_dir, script, overwrite).plotted ? kExitOk : kExitRuntime;
  } catch (const ScenarioError& e) {
    fmt::print(stderr, "dfmdem run: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "dfmdem run: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dfmdem run {}: {}\n", scenario_path, e.what());
    return kExitRuntime;
  }
}

void register_bench_fluid(CLI::App& bench, int* exit_code) {
  auto* sub = bench.add_subcommand("fluid", "one full fluid update and one re-solve on a packing (docs/benchmarks.md)");
  auto args = std::make_shared<BenchFluidArgs>();
  sub->add_option("--packing", args->packing, "packing file (x y z r per line, metres)")->required()->check(CLI::ExistingFile);
  sub->add_option("--vertices", args->vertices, "all: every sphere is a vertex (YADE FlowEngine's work); coarse: coarse only, fines located and booked")
      ->check(CLI::IsMember({"all", "coarse"}));
  sub->add_option("--rcut", args->rcut, "radius cut between fines and coarse [m] (default: the bimodal gap)")->check(CLI::NonNegativeNumber);
  sub->add_option("--backend", args->backend, "linear solver: auto (ldlt below 20,000 cells, cholmod above), cholmod, ldlt or cg")
      ->check(CLI::IsMember({"auto", "cholmod", "ldlt", "cg"}));
  sub->add_option("--container", args->container, "box (default) or cylinder (vertical, inscribed in the box)")
      ->check(CLI::IsMember({"box", "cylinder"}));
  sub->add_option("--dp", args->dp, "pressure difference top - bottom [Pa]")->check(CLI::PositiveNumber);
  sub->add_option("--threads", args->threads, "OpenMP threads (the mesh and fines loops; CHOLMOD runs on one)")->check(CLI::Range(1, 256));
  sub->add_option("--flow-law", args->flow_law, "darcy (default: the protocol's linear problem, as YADE's FlowEngine) or forchheimer")
      ->check(CLI::IsMember({"darcy", "forchheimer"}));
  sub->add_option("--remesh-move", args->remesh_move, "vertex displacement before the running remesh [radii] (default 1e-4)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--wall-spacing", args->wall_spacing,
                  "virtual wall vertices: lattice spacing / volume-weighted mean vertex radius (default 2)")
      ->check(CLI::Range(0.5, 100.0));
  sub->add_option("--wall-projection", args->wall_projection,
                  "virtual wall vertices: centres closer than this x the spacing to a wall are projected onto it (default 1.5)")
      ->check(CLI::Range(0.0, 10.0));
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
