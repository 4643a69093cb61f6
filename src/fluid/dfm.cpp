#include "fluid/dfm.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "fluid/forces.hpp"
#include "fluid/locate.hpp"

namespace dfmdem::fluid {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// max(V_tet - V_coarse, porosity_min V_tet) per cell [m^3].
std::vector<double> coarse_pores(const CellGeometry& cg, double porosity_min) {
  std::vector<double> v(cg.volume.size());
  for (std::size_t c = 0; c < v.size(); ++c) {
    const double vt = std::max(cg.volume[c], 0.0);
    v[c] = std::max(vt - cg.solid_volume[c], porosity_min * vt);
  }
  return v;
}
}  // namespace

DfmFluid::DfmFluid(DfmSetup setup) : setup_(std::move(setup)), solver_(setup_.options.backend) {
  solver_.carry_orderings_above = setup_.options.carry_orderings_above;
}

void DfmFluid::rebuild(const std::vector<Vec3>& vx, const std::vector<double>& vr, const std::vector<Vec3>& fx,
                       const std::vector<double>& fr) {
  timings_ = {};
  auto t0 = std::chrono::steady_clock::now();
  double mean_r = 0;
  for (double r : vr) mean_r += r;
  mean_r = vr.empty() ? 0 : mean_r / vr.size();
  MeshInput in;
  in.centres = &vx;
  in.radii = &vr;
  in.container = setup_.container;
  in.virtuals = setup_.virtuals;
  in.virtual_radius = setup_.options.virtual_radius_factor * mean_r;
  // The vertices moved since the last triangulation: when they leave it
  // Delaunay (the usual case between rebuilds), CGAL need not run again.
  TetMesh fresh;
  const bool moved = mesh_.cell_count() > 0 && !p_.empty() && delaunay_.try_moved(in, fresh);
  const bool kept = moved && same_topology(fresh);
  // Anything else takes CGAL's fresh triangulation and its cell order.
  if (!kept) fresh = delaunay_.triangulate(in);
  timings_.triangulate = seconds_since(t0);
  std::vector<int> kept_hints;
  std::vector<double> vp_carried, vc_carried;  // pore volumes "at the last solve" carried over a transfer
  if (kept || (mesh_.cell_count() > 0 && !p_.empty() && same_topology(fresh))) {
    // The Delaunay topology is unchanged (the vertices moved too little to
    // flip a cell): keep the cell order, so that the pressure solver sees the
    // same pattern (its analysis and factor stay usable) and no pressure has
    // to be transferred. The result equals the fresh mesh's up to cell order.
    // The virtual vertices that project coarse centres on the container
    // follow those centres along the walls. That redistributes volume among
    // the boundary cells (and, on a cylinder, changes the inscribed hull),
    // which no grain caused: measured first with the particle vertices moved
    // alone (as move() does), the pore volumes' baseline of dV_p/dt is
    // shifted by what the re-placed virtual vertices change. Without it, a
    // specimen at rest in still water fed ~1e-15 m^3 per cell and fluid step
    // into poorly drained wall cells: kPa pressures that shook it apart.
    bool virtual_moved = false;
    for (int v = mesh_.particle_vertices; v < mesh_.vertex_count() && !virtual_moved; ++v)
      virtual_moved = !(fresh.x[v] == mesh_.x[v]) || fresh.radius[v] != mesh_.radius[v];
    std::vector<double> vp_moved, vc_moved;  // vp_moved empty: the coarse pores' shift stands for the whole
    kept_hints = fine_hint_;  // the fines walk from their cells of the last step
    if (virtual_moved && vp_previous_.size() == static_cast<std::size_t>(mesh_.cell_count())) {
      const auto tg = std::chrono::steady_clock::now();
      // Pore volumes only (no faces, no network): the cells' solids and fines.
      for (int i = 0; i < mesh_.particle_vertices && i < static_cast<int>(vx.size()); ++i) mesh_.x[i] = vx[i];
      const CellGeometry cg = cell_geometry(mesh_, setup_.options.porosity_min);
      vc_moved = coarse_pores(cg, setup_.options.porosity_min);
      // Fines booked by overlap shift with the cells continuously and little
      // (the re-placed vertices move as far as the grains they follow): the
      // coarse pores' shift stands for the whole. (Booking the fines next to
      // the re-placed vertices on both meshes cost 60 % more fluid time on
      // S4 and changed nothing measurable: docs/theory/coupling.md §5.) By
      // centre a fine may jump cells, so they are booked again.
      if (setup_.options.fines_booking == FinesBookingRule::Centre && !fx.empty()) {
        std::vector<int> hints = kept_hints;
        const FinesBooking fb = book_fines(mesh_, fx, fr, hints, FinesBookingRule::Centre);
        vp_moved = compute_medium(mesh_, cg, &fb, setup_.options).pore_volume;
      }
      timings_.geometry += seconds_since(tg);
    }
    t0 = std::chrono::steady_clock::now();
    keep_topology(std::move(fresh));
    timings_.geometry += seconds_since(t0);
    refresh_medium(fx, fr, true, true);
    if (!vc_moved.empty()) {
      const std::vector<double> vc_now = coarse_pore_volume();
      for (std::size_t c = 0; c < vc_moved.size(); ++c) {
        vp_previous_[c] += vp_moved.empty() ? vc_now[c] - vc_moved[c] : medium_.pore_volume[c] - vp_moved[c];
        if (c < vc_previous_.size()) vc_previous_[c] += vc_now[c] - vc_moved[c];
      }
    }
    // Nothing transferred: the report is of the mass at the new geometry, unchanged.
    transfer_ = transfer_report(medium_.pore_volume, p_, medium_.pore_volume, p_, setup_.options.compressibility);
    order_kept_ = true;
    ++rebuilds_kept_;
    if (kept) ++rebuilds_untriangulated_;
  } else if (mesh_.cell_count() > 0 && !p_.empty()) {
    // Transfer the state of the old mesh to the new cells. With the same
    // vertex set the old mesh is first moved to the current positions; when
    // particles were removed or added it is taken as it was last moved.
    // The pore volumes of the last solve, so that the change since (the old
    // cells moved to the current positions) still feeds dV_p/dt.
    const std::vector<double> vp_solved = vp_previous_, vc_solved = vc_previous_;
    const bool same_vertices = mesh_.particle_vertices == static_cast<int>(vx.size());
    if (same_vertices) {
      // The old cells at the current positions: their geometry, fines and
      // pore volumes (no faces or network: the new mesh's follow).
      for (int i = 0; i < mesh_.particle_vertices; ++i) mesh_.x[i] = vx[i];
      refresh_medium(fx, fr, false, false, true);
    }
    t0 = std::chrono::steady_clock::now();
    // The old cells the new mesh keeps (same vertices, same places): the
    // fines met only there keep the parts just booked on the old cells
    // (fines booked by overlap only; by centre there is nothing to carry).
    const bool carry = same_vertices && !fx.empty() && setup_.options.fines_booking == FinesBookingRule::Overlap;
    const std::vector<int> kept_cells = carry ? matching_cells(mesh_, fresh) : std::vector<int>{};
    const FinesBooking old_fines = carry ? std::move(fines_) : FinesBooking{};
    const std::vector<double> vp_old = medium_.pore_volume, p_old = p_;
    const std::vector<double> vc_old = coarse_pore_volume();
    const std::vector<Vec3> old_centroids = cells_.centroid;
    // Only the new centroids are needed here (the full geometry follows in
    // refresh_medium); the same expression as cell_geometry's.
    std::vector<Vec3> new_centroids(fresh.cell_count());
    for (int c = 0; c < fresh.cell_count(); ++c) {
      const auto& v = fresh.cells[c];
      new_centroids[c] = (fresh.x[v[0]] + fresh.x[v[1]] + fresh.x[v[2]] + fresh.x[v[3]]) * 0.25;
    }
    std::vector<int> old_cell;  // of each new cell: the old cell the state came from
    p_ = transfer_pressure(mesh_, cells_, p_old, new_centroids, setup_.options.transfer, &old_cell);
    solver_.carry_ordering(old_cell);  // the next pattern's unknowns in the old order
    // The new cell of each old cell's centroid: where the fines of that old
    // cell start their walks on the new mesh (a step or two, instead of a
    // search from scratch), and where its storage change goes (below).
    std::vector<int> into(old_centroids.size(), -1);
    locate_all(fresh, old_centroids, into);
    const bool hinted = fine_hint_.size() == fx.size();
    if (hinted) {
      for (int& h : fine_hint_) h = h >= 0 && h < static_cast<int>(into.size()) ? into[h] : -1;
      kept_hints = fine_hint_;
    }
    mesh_ = std::move(fresh);
    order_kept_ = false;
    timings_.geometry += seconds_since(t0);
    const BookingReuse reuse{&old_fines, &kept_cells};
    refresh_medium(fx, fr, true, hinted, false, carry ? &reuse : nullptr);
    transfer_ = transfer_report(vp_old, p_old, medium_.pore_volume, p_, setup_.options.compressibility);
    // Storage across the rebuild: the pore volume change of each old cell
    // since the last solve (the old cells moved to the current positions)
    // goes to the new cell that contains the old cell's centroid, so that
    // compaction and dilation enter dV_p/dt as on a moved mesh, and their
    // total is carried exactly (cells of the old mesh outside the new hull
    // go to the nearest hull cell, as the walk books them).
    if (vp_solved.size() == vp_old.size()) {
      const auto carried = [&](const std::vector<double>& now_new, const std::vector<double>& solved_old,
                               const std::vector<double>& now_old) {
        std::vector<double> out = now_new;
        if (solved_old.size() != now_old.size()) return out;
        for (std::size_t c = 0; c < into.size(); ++c)
          if (into[c] >= 0) out[into[c]] += solved_old[c] - now_old[c];
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = std::max(out[i], 1e-3 * now_new[i]);
        return out;
      };
      vp_carried = carried(medium_.pore_volume, vp_solved, vp_old);
      vc_carried = carried(coarse_pore_volume(), vc_solved, vc_old);
    }
  } else {
    mesh_ = std::move(fresh);
    order_kept_ = false;
    refresh_medium(fx, fr, true);
    p_.assign(mesh_.cell_count(), 0.0);
    transfer_ = {};
  }
  if (!vp_carried.empty()) {
    vp_previous_ = std::move(vp_carried);
    vc_previous_ = std::move(vc_carried);
  } else if (!order_kept_ || vp_previous_.size() != medium_.pore_volume.size()) {
    vp_previous_ = medium_.pore_volume;
    vc_previous_ = coarse_pore_volume();
  }  // a kept topology keeps the last solve's pore volumes of its (same) cells
  inputs_ = {};
  inputs_.kept_hints = std::move(kept_hints);
  inputs_.rebuild_vx = vx;
  inputs_.rebuild_vr = vr;
  inputs_.rebuild_fx = fx;
  inputs_.rebuild_fr = fr;
}

namespace {
// The cells of a mesh as sorted vertex quadruples, sorted.
std::vector<std::array<int, 4>> cell_set(const std::vector<std::array<int, 4>>& cells) {
  std::vector<std::array<int, 4>> k = cells;
  for (auto& c : k) std::sort(c.begin(), c.end());
  std::sort(k.begin(), k.end());
  return k;
}
}  // namespace

bool DfmFluid::same_topology(const TetMesh& fresh) const {
  if (fresh.vertex_count() != mesh_.vertex_count() || fresh.cell_count() != mesh_.cell_count() ||
      fresh.particle_vertices != mesh_.particle_vertices || fresh.particle != mesh_.particle)
    return false;
  for (const auto& c : mesh_.cells)
    if (!(signed_volume(fresh.x[c[0]], fresh.x[c[1]], fresh.x[c[2]], fresh.x[c[3]]) > 0)) return false;
  return cell_set(fresh.cells) == cell_set(mesh_.cells);
}

void DfmFluid::keep_topology(TetMesh&& fresh) {
  mesh_.x = std::move(fresh.x);
  mesh_.radius = std::move(fresh.radius);
  build_faces(mesh_, setup_.container);
}

std::vector<double> DfmFluid::coarse_pore_volume() const { return coarse_pores(cells_, setup_.options.porosity_min); }

void DfmFluid::move(const std::vector<Vec3>& vx, const std::vector<Vec3>& fx, const std::vector<double>& fr) {
  timings_ = {};
  inputs_.moved = true;
  inputs_.move_vx = vx;
  inputs_.move_fx = fx;
  inputs_.move_fr = fr;
  inputs_.move_hints = fine_hint_;
  for (int i = 0; i < mesh_.particle_vertices && i < static_cast<int>(vx.size()); ++i) mesh_.x[i] = vx[i];
  refresh_medium(fx, fr, false);
}

DfmState DfmFluid::export_state() const {
  DfmState s = inputs_;
  s.fine_cells = fine_hint_;
  s.cells = mesh_.cell_count();
  if (order_kept_) {
    s.kept_cells = mesh_.cells;
    s.kept_neighbour = mesh_.neighbour;
  }
  s.rebuilds_kept = rebuilds_kept_;
  s.p = p_;
  s.vp_previous = vp_previous_;
  s.vc_previous = vc_previous_;
  if (net_.nonlinear()) {
    s.g_solved = net_.g;
    s.bg_solved = net_.bg;
  }
  s.transfer = transfer_;
  s.solver = solver_.export_state();
  if (s.solver.cells == net_.cells && s.solver.face_a == net_.face_a && s.solver.face_b == net_.face_b) {
    s.solver_pattern_is_network = true;
    s.solver.face_a.clear();
    s.solver.face_b.clear();
  }
  return s;
}

void DfmFluid::restore(const DfmState& s) {
  if (s.rebuild_vx.size() != s.rebuild_vr.size() || s.rebuild_fx.size() != s.rebuild_fr.size() ||
      s.move_fx.size() != s.move_fr.size())
    throw std::runtime_error("DfmFluid::restore: input arrays of unequal length");
  mesh_ = {};  // a fresh start: no pressure transfer from an old mesh
  p_.clear();
  reset_solver();
  rebuild(s.rebuild_vx, s.rebuild_vr, s.rebuild_fx, s.rebuild_fr);
  if (!s.kept_cells.empty()) {
    if (s.kept_neighbour.size() != s.kept_cells.size() || cell_set(s.kept_cells) != cell_set(mesh_.cells))
      throw std::runtime_error("DfmFluid::restore: the checkpoint's cell order is not of the replayed mesh");
    mesh_.cells = s.kept_cells;
    mesh_.neighbour = s.kept_neighbour;
    build_faces(mesh_, setup_.container);
    fine_hint_ = s.kept_hints;
    refresh_medium(s.rebuild_fx, s.rebuild_fr, true, true);
    order_kept_ = true;
    inputs_.kept_hints = s.kept_hints;
  } else if (!s.kept_hints.empty()) {
    // A rebuild that transferred from an older mesh booked its fines by walks
    // from their cells there: book them from the same cells (a walk's end
    // outside the hull depends on where it started).
    if (s.kept_hints.size() != s.rebuild_fx.size())
      throw std::runtime_error("DfmFluid::restore: the checkpoint's fine hints do not match its fines");
    fine_hint_ = s.kept_hints;
    refresh_medium(s.rebuild_fx, s.rebuild_fr, true, true);
    inputs_.kept_hints = s.kept_hints;
  }
  if (s.moved) {
    fine_hint_ = s.move_hints;
    move(s.move_vx, s.move_fx, s.move_fr);
  }
  if (mesh_.cell_count() != s.cells || fine_hint_ != s.fine_cells)
    throw std::runtime_error(
        "DfmFluid::restore: the replayed mesh differs from the checkpoint's (" +
        std::to_string(mesh_.cell_count()) + " cells, checkpoint " + std::to_string(s.cells) +
        (fine_hint_ != s.fine_cells ? "; fines booked to other cells)" : ")"));
  const std::size_t nc = static_cast<std::size_t>(s.cells);
  if (s.p.size() != nc || s.vp_previous.size() != nc || s.vc_previous.size() != nc)
    throw std::runtime_error("DfmFluid::restore: pressure or pore-volume arrays do not match the mesh");
  p_ = s.p;
  rebuilds_kept_ = s.rebuilds_kept;
  vp_previous_ = s.vp_previous;
  vc_previous_ = s.vc_previous;
  transfer_ = s.transfer;
  if (!s.g_solved.empty() || !s.bg_solved.empty()) {
    if (!net_.nonlinear() || s.g_solved.size() != net_.g.size() || s.bg_solved.size() != net_.bg.size())
      throw std::runtime_error("DfmFluid::restore: the checkpoint's Forchheimer conductances do not fit the network");
    net_.g = s.g_solved;
    net_.bg = s.bg_solved;
  }
  try {
    if (s.solver_pattern_is_network) {
      if (s.solver.cells != net_.cells) throw std::runtime_error("the solver's pattern is not the replayed network's");
      SolverState st = s.solver;
      st.face_a = net_.face_a;
      st.face_b = net_.face_b;
      solver_.restore(st);
    } else {
      solver_.restore(s.solver);
    }
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("DfmFluid::restore: ") + e.what());
  }
}

void DfmFluid::reset_solver() {
  PressureSolver fresh(setup_.options.backend);
  fresh.cg_tolerance = solver_.cg_tolerance;
  fresh.stale_factor_iterations = solver_.stale_factor_iterations;
  fresh.carry_orderings_above = solver_.carry_orderings_above;
  solver_ = std::move(fresh);
}

void DfmFluid::refresh_medium(const std::vector<Vec3>& fx, const std::vector<double>& fr, bool new_topology,
                              bool keep_hints, bool pores_only, const BookingReuse* reuse) {
  const FluidOptions& o = setup_.options;
  auto t0 = std::chrono::steady_clock::now();
  cells_ = cell_geometry(mesh_, o.porosity_min);
  if (!pores_only) faces_ = face_geometry(mesh_, o.open_area_min_fraction);
  timings_.geometry += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  if (new_topology && !keep_hints) fine_hint_.assign(fx.size(), -1);
  if (!fx.empty()) {
    fines_ = book_fines(mesh_, fx, fr, fine_hint_, setup_.options.fines_booking, reuse);
  } else {
    fines_ = {};
  }
  timings_.fines += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  medium_ = compute_medium(mesh_, cells_, fx.empty() ? nullptr : &fines_, o);
  if (pores_only) {
    timings_.network += seconds_since(t0);
    return;
  }
  if (new_topology || !update_network(net_, mesh_, cells_, faces_, medium_, o)) {
    net_ = build_network(mesh_, cells_, faces_, medium_, o);
  }
  timings_.network += seconds_since(t0);
}

StepResult DfmFluid::solve(const BoundaryPressure& bc, double dt) {
  const FluidOptions& o = setup_.options;
  auto t0 = std::chrono::steady_clock::now();
  StepResult r;
  // Forchheimer faces: the conductances of the current pressure (the last
  // step's, or the one transferred to a new mesh); the implicit and steady
  // schemes iterate from there (nonlinear_solve), the explicit one keeps
  // this lag for the whole step.
  if (net_.nonlinear()) apply_flow_law(net_, bc, p_);
  if (o.scheme == Scheme::Steady) {
    r = nonlinear_solve(bc, [&](std::vector<double>& p, const std::vector<double>* source) {
      return solver_.steady(net_, bc, p, source);
    });
  } else {
    // Pore volumes at the start of the step: the last solve's, or, when the
    // fines are left out of dV_p/dt, shifted so that only the coarse part of
    // the change remains.
    std::vector<double> vp_begin = net_.pore_volume;
    const bool have = vp_previous_.size() == vp_begin.size();
    std::vector<double> vc_now;
    if (have && o.fines_in_storage_change) {
      vp_begin = vp_previous_;
    } else if (have) {
      vc_now = coarse_pore_volume();
      for (std::size_t i = 0; i < vp_begin.size(); ++i) {
        vp_begin[i] = std::max(vp_begin[i] - (vc_now[i] - vc_previous_[i]), 1e-3 * vp_begin[i]);
      }
    }
    if (o.scheme == Scheme::Implicit) {
      std::vector<double> dvp(net_.cells);
      for (int i = 0; i < net_.cells; ++i) dvp[i] = (net_.pore_volume[i] - vp_begin[i]) / dt;
      const std::vector<double> p_start = p_;
      r = nonlinear_solve(bc, [&](std::vector<double>& p, const std::vector<double>* source) {
        if (!source) return solver_.implicit_step(net_, bc, o.compressibility, dt, p, &dvp, &p_start);
        std::vector<double> rhs = dvp;
        for (int i = 0; i < net_.cells; ++i) rhs[i] += (*source)[i];
        return solver_.implicit_step(net_, bc, o.compressibility, dt, p, &rhs, &p_start);
      });
    } else {
      r = explicit_step(net_, bc, o.compressibility, dt, p_, &vp_begin, o.explicit_safety);
    }
  }
  vp_previous_ = net_.pore_volume;
  vc_previous_ = coarse_pore_volume();
  timings_.solve = seconds_since(t0);
  return r;
}

StepResult DfmFluid::nonlinear_solve(const BoundaryPressure& bc, const SolveOnce& solve_once) {
  if (!net_.nonlinear()) return solve_once(p_, nullptr);
  // Newton's method on the face fluxes (Todini & Pilati 1988, the "global
  // gradient algorithm" of pipe networks). Each face's law, written as the
  // pressure drop it needs, dp = (Q + c |Q| Q) / g0, is convex and smooth in
  // Q; linearized about the flux iterate Q_k it gives
  //   Q = g_t dp + s,  g_t = g0 / (1 + 2 c |Q_k|),  s = c |Q_k| Q_k / (1 + 2 c |Q_k|),
  // and one pressure solve with these conductances and face sources yields
  // the next iterate Q_{k+1} = g_t dp_{k+1} + s, which balances every cell.
  // (Newton on the pressures instead linearizes Q(dp) ~ sqrt|dp|, whose
  // tangent swings from g0 to 0, and took 13-47 solves per step on S4.) From
  // the fluxes of the pressure the step starts from (the last step's, or the
  // one transferred to a new mesh) one or two solves meet the tolerance in a
  // flow that changes little per step; from rest, the first solve is
  // Darcy's and the error about halves per solve while the inertial term
  // dominates, then falls quadratically. Convergence: the relative distance
  // between the last solve's fluxes and the face law at its pressure,
  // sum_f |Q_law(dp) - Q| / sum_f |Q| (FluidOptions::forchheimer_tolerance).
  // The network keeps the conductances Q / dp of the last solve's fluxes.
  const FluidOptions& o = setup_.options;
  const int max_it = std::max(1, o.forchheimer_max_iterations);
  const int nf = net_.interior_faces(), nb = net_.boundary_faces();
  std::vector<double> q(nf), bq(nb, 0.0), s_face(nf), bs_face(nb, 0.0), source(net_.cells);
  for (int f = 0; f < nf; ++f) q[f] = net_.g[f] * (p_[net_.face_a[f]] - p_[net_.face_b[f]]);
  for (int b = 0; b < nb; ++b)
    if (bc.is_prescribed(net_.bsurface[b])) bq[b] = net_.bg[b] * (p_[net_.bcell[b]] - bc.at(net_.bsurface[b]));
  StepResult r;
  int it = 0;
  double change = 0, sources = 0;
  // Every Newton solve has new conductances: the CG preconditioned by the
  // last factor (PressureSolver::stale_factor_iterations) rarely meets the
  // round-off balance then, and its failed tries cost more than factorizing
  // (S4 window: fluid 8.3 s with it, 5.4 s without).
  const int stale = solver_.stale_factor_iterations;
  solver_.stale_factor_iterations = 0;
  // A Newton iteration factorizes its new tangent conductances. Once the
  // fluxes are close (change below kChordBelow), the next iterations keep
  // the last Newton tangents and move only the face sources (the chord
  // method): the same matrix, so the solve reuses its factor (two triangular
  // solves instead of a factorization), and every iterate still balances
  // every cell exactly. Its error contracts by about the relative change of
  // the tangents (1 - g_t(Q_k) / g_t(Q_newton)), small near the solution;
  // where a chord iteration does not halve the change, Newton resumes.
  constexpr double kChordBelow = 0.05;
  bool chord = false;
  double last_change = 0;
  const auto law_drop = [](double g0, double c, double flux) {  // dp of the face law for a flux [Pa]
    return flux * (1.0 + c * std::abs(flux)) / g0;
  };
  while (true) {
    std::fill(source.begin(), source.end(), 0.0);
    for (int f = 0; f < nf; ++f) {
      if (chord) {  // Q = Q_k + g_t (dp - dp_law(Q_k)), g_t kept
        s_face[f] = net_.g_darcy[f] > 0 ? q[f] - net_.g[f] * law_drop(net_.g_darcy[f], net_.inertia[f], q[f]) : 0.0;
      } else {
        const double cq = net_.inertia[f] * std::abs(q[f]);
        net_.g[f] = net_.g_darcy[f] / (1.0 + 2.0 * cq);
        s_face[f] = cq * q[f] / (1.0 + 2.0 * cq);  // from face_a to face_b
      }
      source[net_.face_a[f]] += s_face[f];
      source[net_.face_b[f]] -= s_face[f];
    }
    sources = 0;
    for (int b = 0; b < nb; ++b) {
      if (!bc.is_prescribed(net_.bsurface[b])) continue;
      if (chord) {
        bs_face[b] =
            net_.bg_darcy[b] > 0 ? bq[b] - net_.bg[b] * law_drop(net_.bg_darcy[b], net_.binertia[b], bq[b]) : 0.0;
      } else {
        const double cq = net_.binertia[b] * std::abs(bq[b]);
        net_.bg[b] = net_.bg_darcy[b] / (1.0 + 2.0 * cq);
        bs_face[b] = cq * bq[b] / (1.0 + 2.0 * cq);  // out of the domain
      }
      source[net_.bcell[b]] += bs_face[b];
      sources += bs_face[b];
    }
    r = solve_once(p_, &source);
    ++it;
    double dev = 0, total = 0;
    for (int f = 0; f < nf; ++f) {
      const double dp = p_[net_.face_a[f]] - p_[net_.face_b[f]];
      q[f] = net_.g[f] * dp + s_face[f];
      dev += std::abs(secant_conductance(net_.g_darcy[f], net_.inertia[f], std::abs(dp)) * dp - q[f]);
      total += std::abs(q[f]);
    }
    for (int b = 0; b < nb; ++b) {
      if (!bc.is_prescribed(net_.bsurface[b])) continue;
      const double dp = p_[net_.bcell[b]] - bc.at(net_.bsurface[b]);
      bq[b] = net_.bg[b] * dp + bs_face[b];
      dev += std::abs(secant_conductance(net_.bg_darcy[b], net_.binertia[b], std::abs(dp)) * dp - bq[b]);
      total += std::abs(bq[b]);
    }
    change = total > 0 ? dev / total : 0.0;
    if (change <= o.forchheimer_tolerance || it >= max_it) break;
    chord = o.forchheimer_chord && change < kChordBelow && (!chord || change < 0.5 * last_change);
    last_change = change;
  }
  solver_.stale_factor_iterations = stale;
  // The last solve's fluxes as conductances of its drops (a face without a
  // drop keeps the law's), and its boundary sources counted as boundary flow.
  double in = 0, out = 0;
  for (int f = 0; f < nf; ++f) {
    const double dp = p_[net_.face_a[f]] - p_[net_.face_b[f]];
    net_.g[f] = dp != 0.0 ? q[f] / dp : secant_conductance(net_.g_darcy[f], net_.inertia[f], 0.0);
  }
  for (int b = 0; b < nb; ++b) {
    if (!bc.is_prescribed(net_.bsurface[b])) continue;
    const double dp = p_[net_.bcell[b]] - bc.at(net_.bsurface[b]);
    net_.bg[b] = dp != 0.0 ? bq[b] / dp : net_.bg_darcy[b];
    if (bq[b] > 0) out += bq[b]; else in -= bq[b];
  }
  r.inflow = in;
  r.outflow = out;
  r.storage_rate -= sources;
  const double scale = std::max({std::abs(in), std::abs(out), std::abs(r.storage_rate), 1e-300});
  r.balance_error = std::abs(in - out - r.storage_rate) / scale;
  r.flow_iterations = it;
  r.flow_change = change;
  return r;
}

CellVelocities DfmFluid::velocities(const BoundaryPressure& bc) const {
  return cell_velocities(mesh_, cells_, faces_, medium_.porosity, net_, bc, p_);
}

std::vector<Vec3> DfmFluid::coarse_forces(const BoundaryPressure& bc) const {
  std::vector<Vec3> grad;
  if (setup_.options.force != ForceModel::Plain) grad = cell_gradients(bc);
  return pressure_forces(mesh_, cells_, p_, grad, setup_.options.force);
}

std::vector<Vec3> DfmFluid::coarse_forces(const BoundaryPressure&, const std::vector<Vec3>& grad,
                                         std::vector<Vec3>* by_cell) const {
  return pressure_forces(mesh_, cells_, p_, grad, setup_.options.force, by_cell);
}

std::vector<Vec3> DfmFluid::drag_exchange(const BoundaryPressure& bc, const std::vector<Vec3>& grad,
                                          const std::vector<Vec3>& coarse_by_cell) const {
  const FluidOptions& o = setup_.options;
  const int nc = mesh_.cell_count();
  std::vector<Vec3> d(nc);
  const bool inertia = o.flow_law == FlowLaw::Forchheimer;
  const auto& K = medium_.permeability;
  const auto& B = medium_.inertial;
  for (int f = 0; f < mesh_.interior_faces; ++f) {
    const int a = mesh_.faces[f].cell[0], b = mesh_.faces[f].cell[1];
    const double dp = p_[a] - p_[b], area = faces_.area[f];
    const double q = area > 0 ? std::abs(net_.g[f] * dp) / area : 0.0;  // |Darcy velocity| through the face
    const double ra = o.viscosity / K[a] + (inertia ? B[a] * q : 0.0);
    const double rb = o.viscosity / K[b] + (inertia ? B[b] * q : 0.0);
    const Vec3 t = (dp * area) * faces_.normal[f];  // pressure drop over the whole path, a -> b
    d[a] += (ra / (ra + rb)) * t;
    d[b] += (rb / (ra + rb)) * t;
  }
  for (int f = mesh_.interior_faces; f < mesh_.face_count(); ++f) {
    const Surface s = mesh_.faces[f].surface;
    if (!bc.is_prescribed(s)) continue;  // a wall: no flow across, no drop
    const int c = mesh_.faces[f].cell[0];
    d[c] += ((p_[c] - bc.at(s)) * faces_.area[f]) * faces_.normal[f];
  }
  for (int c = 0; c < nc; ++c) {
    d[c] -= c < static_cast<int>(coarse_by_cell.size()) ? coarse_by_cell[c] : Vec3{};
    if (!fines_.volume.empty() && c < static_cast<int>(grad.size())) d[c] += fines_.volume[c] * grad[c];
  }
  return d;
}

std::vector<Vec3> DfmFluid::cell_gradients(const BoundaryPressure& bc) const {
  return fluid::cell_gradients(mesh_, cells_, faces_, p_, bc);
}

DfmFluid::Resistance DfmFluid::resistance() const {
  const FluidOptions& o = setup_.options;
  const int nc = mesh_.cell_count();
  Resistance r;
  r.linear.resize(nc);
  r.inertial.resize(nc);
  r.surface.resize(nc);
  const bool inertia = o.flow_law == FlowLaw::Forchheimer;
  for (int c = 0; c < nc; ++c) {
    const double phi = medium_.porosity[c], k = medium_.permeability[c];
    const double v = std::max(cells_.volume[c], 0.0);
    r.linear[c] = k > 0 ? phi * phi * v * o.viscosity / k : 0.0;
    r.inertial[c] = inertia ? medium_.inertial[c] * k * phi / o.viscosity : 0.0;
    r.surface[c] = cells_.solid_surface[c] + (fines_.surface.empty() ? 0.0 : fines_.surface[c]);
  }
  return r;
}

}  // namespace dfmdem::fluid
