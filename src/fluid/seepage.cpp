#include "fluid/seepage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "fluid/solver.hpp"

namespace dfmdem::fluid {

SeepageResult run_seepage(const SeepageSpec& spec) {
  const auto t_start = std::chrono::steady_clock::now();
  const ColumnSpec& cs = spec.column;
  FlowNetwork net;
  std::vector<double> z_cell;
  std::vector<double> volume;
  if (spec.mesh_3d) {
    Column3d c = column_3d(cs);
    net = std::move(c.network);
    for (int i = 0; i < net.cells; ++i) {
      z_cell.push_back(c.cells.centroid[i].z);
      volume.push_back(c.cells.volume[i]);
    }
  } else {
    net = column_1d(cs, &z_cell);
    volume.assign(net.cells, cs.dx);
  }
  BoundaryPressure bc = BoundaryPressure::top_bottom(spec.p_top, spec.p_bottom);
  if (spec.bottom_impermeable) bc.prescribed[static_cast<int>(Surface::Bottom)] = false;
  const double beta = spec.compressibility;
  const double load = spec.p_top - spec.p_initial;
  std::vector<double> p(net.cells, spec.p_initial);
  SeepageResult res;
  res.cells = net.cells;
  res.diffusivity = cs.permeability / (cs.viscosity * cs.porosity * beta);
  PressureSolver solver;
  double t = 0;
  const auto analytic = [&](double z, double time) {
    return spec.p_initial + column_analytic(z, time, load, cs, beta);
  };
  for (double target : spec.output_times) {
    if (target < t) throw std::invalid_argument("seepage: output times must be ascending");
    if (spec.scheme == Scheme::Steady) {
      solver.steady(net, bc, p);
    } else {
      const int n = static_cast<int>(std::lround((target - t) / spec.dt));
      for (int k = 0; k < n; ++k) {
        const StepResult r = spec.scheme == Scheme::Implicit ? solver.implicit_step(net, bc, beta, spec.dt, p)
                                                             : explicit_step(net, bc, beta, spec.dt, p);
        res.worst_balance = std::max(res.worst_balance, r.balance_error);
        res.substeps += r.substeps;
        ++res.steps;
      }
    }
    t = target;
    ProfileBlock b;
    b.time = t;
    for (int i = 0; i < net.cells; ++i) {
      b.max_error = std::max(b.max_error, std::abs(p[i] - analytic(z_cell[i], t)) / std::abs(load));
    }
    if (spec.mesh_3d) {  // layer means, layers of thickness dx
      const int nl = static_cast<int>(std::lround(cs.length / cs.dx));
      std::vector<double> pv(nl, 0.0), vv(nl, 0.0);
      for (int i = 0; i < net.cells; ++i) {
        const int l = std::clamp(static_cast<int>(z_cell[i] / cs.dx), 0, nl - 1);
        pv[l] += p[i] * volume[i];
        vv[l] += volume[i];
      }
      for (int l = 0; l < nl; ++l) {
        if (vv[l] <= 0) continue;
        b.z.push_back((l + 0.5) * cs.dx);
        b.pressure.push_back(pv[l] / vv[l]);
      }
    } else {
      b.z = z_cell;
      b.pressure = p;
    }
    for (double z : b.z) b.analytic.push_back(analytic(z, t));
    res.blocks.push_back(std::move(b));
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace dfmdem::fluid
