"""The figures of a run's monitors over time (timeseries.csv, layers.csv) and
of a seepage run's pressure profiles (profile.csv).

One function per figure, `fig_<name>(run, out)`: it returns without drawing
when its columns are absent. Each series is kept with its `source`, the
recipe that gives it from the CSV file (checked by tests/python/test_plot_run.py):

  file          the CSV file of the run directory
  x, y          a column, or a list of columns combined by `combine` ("sum" or "mean")
  filter        {column: value}: only the rows with that value
  y_over        a column the y column is divided by (row by row)
  ref_row       y divided by its own value at this row (of the filtered rows)
  minus_row     y less its own value at this row (of the filtered rows)
  x_over_filter {column: value}: x divided by x of the rows with that value (same order)
  rows          the row indices (of the filtered rows) plotted
  op            "rate": x the midpoints, y the differences over the time differences [1/s]
  x_factor, y_factor  unit conversion applied last
"""
import functools
import os

import numpy as np

import dfmdem_plot_style as style
from dfmdem_plot_output import Record

TS = "timeseries.csv"
LAYERS = "layers.csv"


# ---------------------------------------------------------------- helpers

def source(file, x, y, x_factor=1.0, y_factor=1.0, **extra):
    return {"file": file, "x": x, "y": y, "x_factor": x_factor, "y_factor": y_factor, **extra}


def time_record(run, name, title, caption, panels, panel_height=1.25):
    """A Record of `panels` panels over the run's time (one shared axis)."""
    fig, axes = style.figure(panels, 1, panel_height=panel_height)
    return Record(name, title, caption, fig, axes[:, 0])


def ts_line(rec, ax, run, column, y_factor=1.0, label=None, **kw):
    """Plot a timeseries.csv column over time (in the run's time unit)."""
    ts = run.timeseries
    rec.line(ax, ts["time_s"] * run.time_factor, ts[column] * y_factor, label=label,
             source=source(TS, "time_s", column, run.time_factor, y_factor), **kw)


def finish_time(rec, run, out):
    """Shared time axis, flow markers, panel letters, legends; save."""
    axes = rec.axes
    axes[-1].set_xlabel(f"time $t$ [{run.time_unit}]")
    axes[0].set_xlim(0, run.t_end * run.time_factor if run.t_end > 0 else None)
    style.mark_flow(axes, run.events, run.time_factor, key_axis=axes[0])
    style.panel_letters(axes)
    shown = set()   # a legend once per set of labels (the panels below repeat it)
    for ax in axes:
        labels = tuple(lb for lb in ax.get_legend_handles_labels()[1] if lb and not lb.startswith("_"))
        if len(labels) > 1 and labels not in shown:
            if ax.get_yscale() == "linear" and rec.name != "contacts":   # headroom for the legend
                lo, hi = ax.get_ylim()
                ax.set_ylim(lo, hi + 0.3 * (hi - lo))
            ax.legend(loc="best", handlelength=1.5,
                      ncol=3 if rec.name == "contacts" else (2 if len(labels) >= 4 else 1),
                      columnspacing=1.0)
            shown.add(labels)
    out.save(rec)


def strain_scale(values):
    """(factor, unit) of a strain: % from 0.1 %, else 10^-6."""
    top = np.nanmax(np.abs(values)) if np.isfinite(values).any() else 0.0
    return (100.0, "%") if top >= 1e-3 else (1e6, "$10^{-6}$")


def first_flow_row(ts, column):
    """The first row with a finite, positive value of `column` (or None)."""
    ok = np.flatnonzero(np.isfinite(ts[column]) & (ts[column] > 0))
    return int(ok[0]) if ok.size else None


def timeseries_figure(draw):
    """A figure of timeseries.csv: nothing when the run has none."""
    @functools.wraps(draw)
    def guarded(run, out):
        if run.timeseries is not None and run.timeseries.has("time_s"):
            draw(run, out)
    return guarded


# ---------------------------------------------------------------- figures

@timeseries_figure
def fig_erosion(run, out):
    ts = run.timeseries
    defs = [(c, lb) for c, lb in (("m_e_fines", r"$M_e/(M_e+M_u)$ (of the fines)"),
                                  ("m_e_total", r"$M_e/M_0$ (of all solids)")) if ts.has(c)]
    if not defs:
        return
    rec = time_record(run, "erosion", "Mass migration rate",
                      "Eroded mass fraction m_e in both definitions (timeseries.csv m_e_fines, m_e_total) "
                      "and its rate, the difference between monitor rows over their interval.", 2)
    for i, (c, lb) in enumerate(defs):
        ts_line(rec, rec.axes[0], run, c, label=lb, color=f"C{i}")
    rec.axes[0].set_ylabel("$m_e$ [-]")
    t = ts["time_s"]
    for i, (c, lb) in enumerate(defs):
        rate = np.diff(ts[c]) / np.diff(t)
        mid = 0.5 * (t[1:] + t[:-1])
        rec.line(rec.axes[1], mid * run.time_factor, rate, label=lb, color=f"C{i}", drawstyle="steps-mid",
                 source=source(TS, "time_s", c, run.time_factor, 1.0, op="rate"))
    rec.axes[1].set_ylabel(r"$\mathrm{d}m_e/\mathrm{d}t$ [s$^{-1}$]")
    finish_time(rec, run, out)


@timeseries_figure
def fig_eroded_mass(run, out):
    ts = run.timeseries
    if not ts.has("eroded_mass_kg"):
        return
    counts = [c for c in ("eroded_count", "coarse_escaped") if ts.varies(c)]
    rec = time_record(run, "eroded_mass", "Eroded mass",
                      "Mass of the grains that left the specimen (eroded_mass_kg) and their number "
                      "(eroded_count; coarse_escaped when any coarse grain left).", 1 + bool(counts))
    mf, mu = style.si_unit(ts["eroded_mass_kg"], "kg")
    ts_line(rec, rec.axes[0], run, "eroded_mass_kg", mf, color="C3")
    rec.axes[0].set_ylabel(f"$M_e$ [{mu}]")
    if counts:
        names = {"eroded_count": "all grains", "coarse_escaped": "coarse grains"}
        for i, c in enumerate(counts):
            ts_line(rec, rec.axes[1], run, c, label=names[c], color=f"C{i}", drawstyle="steps-post")
        rec.axes[1].set_ylabel("grains out $N_e$ [-]")
        rec.axes[1].yaxis.get_major_locator().set_params(integer=True)
    finish_time(rec, run, out)


def fig_layers(run, out):
    ly = run.layers
    if ly is None or not ly.has("time_s", "layer", "fines_mass_kg"):
        return
    rec = time_record(run, "layers", "Fines per layer",
                      "Fines mass of each layer relative to its initial value (layers.csv fines_mass_kg), "
                      "layer 1 as [run] layer_numbering says.", 1, panel_height=2.0)
    ax = rec.axes[0]
    for k in sorted(set(int(v) for v in ly["layer"] if np.isfinite(v))):
        sel = ly["layer"] == k
        m = ly["fines_mass_kg"][sel]
        if not (m.size and m[0] > 0):
            continue
        where = ""
        if ly.has("z_min_m", "z_max_m"):
            where = f" ($z$ = {1e3 * ly['z_min_m'][sel][0]:.3g}–{1e3 * ly['z_max_m'][sel][0]:.3g} mm)"
        rec.line(ax, ly["time_s"][sel] * run.time_factor, m / m[0], label=f"layer {k}{where}",
                 source=source(LAYERS, "time_s", "fines_mass_kg", run.time_factor, 1.0, filter={"layer": k},
                               ref_row=0))
    ax.axhline(1.0, color="0.5", lw=0.5)
    ax.set_ylabel(r"$M_{f}/M_{f,0}$ [-]")
    finish_time(rec, run, out)


def fig_fines_profile(run, out):
    ly = run.layers
    if ly is None or not ly.has("time_s", "layer", "fines_mass_kg", "z_min_m", "z_max_m"):
        return
    t = ly["time_s"]
    t0, t1 = float(np.nanmin(t)), float(np.nanmax(t))
    first, last = t == t0, t == t1
    if first.sum() != last.sum() or not np.array_equal(ly["layer"][first], ly["layer"][last]):
        return
    mf, mu = style.si_unit(ly["fines_mass_kg"][first], "kg")
    fig, axes = style.figure(1, 2, width=style.SINGLE, panel_height=2.4, sharex=False, sharey=True)
    rec = Record("fines_profile", "Fines profile",
                 "Fines mass per layer over the height at the start and at the end (layers.csv), and their "
                 "ratio; the horizontal lines are the layer bounds.", fig, axes[0])
    zsrc = ["z_min_m", "z_max_m"]
    zmid = 0.5 * (ly["z_min_m"][first] + ly["z_max_m"][first]) * 1e3
    for tt, sel, colour, mark in ((t0, first, "C0", "o"), (t1, last, "C3", "s")):
        rec.line(axes[0, 0], ly["fines_mass_kg"][sel] * mf, zmid, label=f"$t$ = {tt * run.time_factor:.3g} "
                 f"{run.time_unit}", color=colour, marker=mark,
                 source=source(LAYERS, "fines_mass_kg", zsrc, mf, 1e3, combine="mean", filter={"time_s": tt}))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = ly["fines_mass_kg"][last] / ly["fines_mass_kg"][first]
    rec.line(axes[0, 1], ratio, zmid, color="C3", marker="s",
             source=source(LAYERS, "fines_mass_kg", zsrc, 1.0, 1e3, combine="mean", filter={"time_s": t1},
                           x_over_filter={"time_s": t0}))
    axes[0, 1].axvline(1.0, color="0.5", lw=0.5)
    for ax in axes[0]:
        for z in np.unique(np.concatenate([ly["z_min_m"][first], ly["z_max_m"][first]])):
            ax.axhline(z * 1e3, color="0.7", lw=0.4, zorder=0.5)
    axes[0, 0].set_xlabel(f"$M_f$ per layer [{mu}]")
    axes[0, 1].set_xlabel(r"$M_f(t_\mathrm{end})/M_f(0)$ [-]")
    axes[0, 0].set_ylabel("height $z$ [mm]")
    axes[0, 0].legend(loc="best")
    style.panel_letters(axes[0])
    out.save(rec)


@timeseries_figure
def fig_porosity(run, out):
    ts = run.timeseries
    cols = [(c, lb) for c, lb in (("porosity_mean_cell", r"mean of the cells $\bar n$"),
                                  ("porosity_volume", r"by volume $n_V$")) if ts.has(c)]
    if not cols:
        return
    rec = time_record(run, "porosity", "Porosity",
                      "Porosity of the fluid cells: their mean (porosity_mean_cell, thesis eq. IV.3) and "
                      "pore over total volume (porosity_volume).", 1, panel_height=1.8)
    for i, (c, lb) in enumerate(cols):
        ts_line(rec, rec.axes[0], run, c, label=lb, color=f"C{i}")
    rec.axes[0].set_ylabel("porosity $n$ [-]")
    finish_time(rec, run, out)


@timeseries_figure
def fig_fines_displacement(run, out):
    ts = run.timeseries
    if not ts.varies("mean_fine_displacement_m"):
        return
    rec = time_record(run, "fines_displacement", "Mean fines displacement",
                      "Mean displacement of the fines still in the specimen since t = 0 "
                      "(mean_fine_displacement_m).", 1, panel_height=1.8)
    f, u = style.si_unit(ts["mean_fine_displacement_m"], "m", allowed="mµn")
    ts_line(rec, rec.axes[0], run, "mean_fine_displacement_m", f, color="C2")
    rec.axes[0].set_ylabel(rf"$\bar u_f$ [{u}]")
    finish_time(rec, run, out)


@timeseries_figure
def fig_contacts(run, out):
    ts = run.timeseries
    groups = [(g, [f"{g}_{t}" for t in ("cc", "cf", "ff")]) for g in ("strong", "weak")]
    groups = [(g, cols) for g, cols in groups if ts.has(*cols)]
    if not groups:
        return
    share = ts.has("fines_in_strong_share")
    rec = time_record(run, "contacts", "Contact network",
                      "Strong and weak grain contacts (normal force above / below the mean) by type, "
                      "stacked: coarse-coarse, coarse-fine, fine-fine (strong_cc ... weak_ff); the fines' "
                      "share of the strong network (fines_in_strong_share).", len(groups) + share)
    t = ts["time_s"] * run.time_factor
    names = ("C–C", "C–F", "F–F")
    for ax, (g, cols) in zip(rec.axes, groups):
        rec.stack(ax, t, [ts[c] for c in cols], names,
                  [source(TS, "time_s", c, run.time_factor, 1.0) for c in cols], style.TYPE_COLOURS)
        ax.set_ylabel(f"{g} contacts [-]")
        top = np.nanmax(sum(ts[c] for c in cols))
        ax.set_ylim(0, 1.3 * top if np.isfinite(top) and top > 0 else None)   # room for the legend
    if share:
        ts_line(rec, rec.axes[-1], run, "fines_in_strong_share", 100.0, color="C1")
        rec.axes[-1].set_ylabel("fines in strong [%]")
    finish_time(rec, run, out)


@timeseries_figure
def fig_strain_energy(run, out):
    ts = run.timeseries
    parts = [c for c in ("strain_energy_n_J", "strain_energy_t_J") if ts.has(c)]
    if not parts:
        return
    rate = ts.has("strain_energy_rate_W")
    rec = time_record(run, "strain_energy", "Strain energy",
                      "Elastic energy stored in the contacts, normal and tangential (strain_energy_n_J, "
                      "strain_energy_t_J) and its rate (strain_energy_rate_W).", 1 + rate)
    ax = rec.axes[0]
    total = sum(ts[c] for c in parts)
    ef, eu = style.si_unit(total, "J")
    names = {"strain_energy_n_J": "normal $E_n$", "strain_energy_t_J": "tangential $E_t$"}
    for i, c in enumerate(parts):
        ts_line(rec, ax, run, c, ef, label=names[c], color=f"C{i}")
    if len(parts) == 2:
        rec.line(ax, ts["time_s"] * run.time_factor, total * ef, label="total $E_s$", color="k",
                 source=source(TS, "time_s", parts, run.time_factor, ef, combine="sum"))
    ax.set_ylabel(f"$E_s$ [{eu}]")
    if rate:
        pf, pu = style.si_unit(ts["strain_energy_rate_W"], "W")
        ts_line(rec, rec.axes[1], run, "strain_energy_rate_W", pf, color="C3", lw=0.9)
        rec.axes[1].axhline(0, color="0.5", lw=0.5)
        rec.axes[1].set_ylabel(rf"$\mathrm{{d}}E_s/\mathrm{{d}}t$ [{pu}]")
    finish_time(rec, run, out)


@timeseries_figure
def fig_volumetric_strain(run, out):
    ts = run.timeseries
    cols = [(c, lb) for c, lb in (("volumetric_strain", "of the packing"),
                                  ("wall_volumetric_strain", "of the walls")) if ts.varies(c)]
    if not cols:
        return
    rec = time_record(run, "volumetric_strain", "Volumetric strain",
                      "Volumetric strain of the specimen (volumetric_strain; wall_volumetric_strain of a "
                      "confined one), positive in compression as the run writes it.", 1, panel_height=1.8)
    f, u = strain_scale(np.concatenate([ts[c] for c, _ in cols]))
    for i, (c, lb) in enumerate(cols):
        ts_line(rec, rec.axes[0], run, c, f, label=lb, color=f"C{i}")
    rec.axes[0].set_ylabel(rf"$\varepsilon_v$ [{u}] (compression > 0)")
    finish_time(rec, run, out)


@timeseries_figure
def fig_wall_stress(run, out):
    """Servo walls of a confined run: the rows' mean stresses (over the steps
    since the last row) against p', with each row's own step faint."""
    ts = run.timeseries
    target = run.summary.get("confinement_stress_Pa")
    if not target or not ts.has("wall_stress_axial_mean_Pa"):
        return
    rec = time_record(run, "wall_stress", "Wall stresses",
                      "Stress on the servo walls over the confining stress p' (wall_stress_axial_mean_Pa and "
                      "wall_stress_lateral_mean_Pa: means over the steps since the previous row; faint: "
                      "wall_stress_axial_Pa and wall_stress_lateral_Pa, each row's own step); the band is "
                      "+/- 5 %.", 1, panel_height=1.8)
    ax = rec.axes[0]
    ax.axhspan(0.95, 1.05, color="0.9", lw=0)
    ax.axhline(1.0, color="0.5", lw=0.6)
    for i, (wall, lb) in enumerate((("axial", "platen"), ("lateral", "sides"))):
        if wall == "lateral" and run.summary.get("wall_stress_lateral_max_error") is None:   # K0: sides fixed
            continue
        ts_line(rec, ax, run, f"wall_stress_{wall}_Pa", 1.0 / target, label=f"_{lb}, one step",
                color=f"C{i}", lw=0.5, alpha=0.4)
        ts_line(rec, ax, run, f"wall_stress_{wall}_mean_Pa", 1.0 / target, label=f"{lb}, row mean",
                color=f"C{i}")
    ax.set_ylabel(r"$\sigma_{wall} / p'$ [-]")
    finish_time(rec, run, out)


@timeseries_figure
def fig_flow(run, out):
    ts = run.timeseries
    k_row = first_flow_row(ts, "permeability_m2") if ts.has("permeability_m2") else None
    panels = [p for p, ok in (("dp", ts.varies("dp_Pa")), ("v", ts.varies("darcy_velocity_m_s")),
                              ("k", k_row is not None),
                              ("re", any(ts.varies(c) for c in ("re_max", "re_pore_mean", "re_pore_max"))))
              if ok]
    if not panels or panels == ["dp"]:
        return
    rec = time_record(run, "flow", "Flow",
                      "Pressure drop over the specimen (dp_Pa), Darcy velocity (darcy_velocity_m_s), "
                      "intrinsic permeability relative to its first value after the flow start "
                      "(permeability_m2), Reynolds numbers: largest and mean of the fines (re_max, re_mean), "
                      "pore Reynolds number of the cells (re_pore_mean, re_pore_max).", len(panels))
    ax = dict(zip(panels, rec.axes))
    if "dp" in ax:
        f, u = style.si_unit(ts["dp_Pa"], "Pa", allowed="k")
        ts_line(rec, ax["dp"], run, "dp_Pa", f, color="C0")
        ax["dp"].set_ylabel(rf"$\Delta p$ [{u}]")
    if "v" in ax:
        f, u = style.si_unit(ts["darcy_velocity_m_s"], "m/s", allowed="mµ")
        ts_line(rec, ax["v"], run, "darcy_velocity_m_s", f, color="C0")
        ax["v"].set_ylabel(f"$v_D$ [{u}]")
    if "k" in ax:
        t, k = ts["time_s"], ts["permeability_m2"]
        rec.line(ax["k"], t * run.time_factor, k / k[k_row], color="C2",
                 source=source(TS, "time_s", "permeability_m2", run.time_factor, 1.0, ref_row=k_row))
        ax["k"].set_ylabel("$k/k_0$ [-]")
        ax["k"].text(0.99, 0.05, f"$k_0$ = {k[k_row]:.3g} m$^2$", transform=ax["k"].transAxes, ha="right",
                     va="bottom", fontsize=6.5)
    if "re" in ax:
        names = (("re_max", r"fines, max"), ("re_mean", "fines, mean"), ("re_pore_max", "pore, max"),
                 ("re_pore_mean", "pore, mean"))
        for i, (c, lb) in enumerate(n for n in names if ts.varies(n[0])):
            ts_line(rec, ax["re"], run, c, label=lb, color=f"C{i}", ls="-" if "max" in c else "--")
        ax["re"].set_ylabel("$Re$ [-]")
    finish_time(rec, run, out)


@timeseries_figure
def fig_force_balance(run, out):
    ts = run.timeseries
    parts = [c for c in ("fluid_force_coarse_N", "fluid_force_fines_N") if ts.has(c)]
    if not parts or not ts.varies("seepage_force_N"):
        return
    rec = time_record(run, "force_balance", "Fluid force balance",
                      "Fluid force on the coarse grains and on the fines along the flow (buoyancy excluded: "
                      "fluid_force_coarse_N, fluid_force_fines_N), their sum and the seepage force "
                      "dp A (seepage_force_N); their ratio while the flow acts.", 2)
    ax = rec.axes[0]
    total = sum(ts[c] for c in parts)
    f, u = style.si_unit(np.concatenate([total, ts["seepage_force_N"]]), "N", allowed="kmµn")
    names = {"fluid_force_coarse_N": "on the coarse $F_c$", "fluid_force_fines_N": "on the fines $F_f$"}
    for i, c in enumerate(parts):
        ts_line(rec, ax, run, c, f, label=names[c], color=f"C{i}")
    t = ts["time_s"]
    rec.line(ax, t * run.time_factor, total * f, label="sum $F_c+F_f$", color="k",
             source=source(TS, "time_s", parts, run.time_factor, f, combine="sum"))
    ts_line(rec, ax, run, "seepage_force_N", f, label=r"$\Delta p\,A$", color="C3", ls="--")
    ax.set_ylabel(f"force $F$ [{u}]")
    rows = np.flatnonzero(np.isfinite(ts["seepage_force_N"]) & (ts["seepage_force_N"] > 0))
    rec.line(rec.axes[1], t[rows] * run.time_factor, total[rows] / ts["seepage_force_N"][rows], color="k",
             source=source(TS, "time_s", parts, run.time_factor, 1.0, combine="sum", y_over="seepage_force_N",
                           rows=[int(r) for r in rows]))
    rec.axes[1].axhline(1.0, color="C3", lw=0.6, ls="--")
    rec.axes[1].set_ylabel(r"$(F_c+F_f)/\Delta p\,A$ [-]")
    finish_time(rec, run, out)


@timeseries_figure
def fig_dem_state(run, out):
    ts = run.timeseries
    panels = [p for p, cols in (("ek", ["kinetic_energy_J"]), ("ufr", ["unbalanced_force_ratio"]),
                                ("z", ["coordination"]), ("h", ["height_m"])) if ts.varies(cols[0])]
    if not panels:
        return
    rec = time_record(run, "dem_state", "State of the packing",
                      "Kinetic energy (kinetic_energy_J), unbalanced force ratio (unbalanced_force_ratio), "
                      "coordination number of all grains and of the coarse (coordination, "
                      "coordination_coarse) and the change of the specimen height (height_m).", len(panels))
    ax = dict(zip(panels, rec.axes))
    if "ek" in ax:
        f, u = style.si_unit(ts["kinetic_energy_J"], "J")
        ts_line(rec, ax["ek"], run, "kinetic_energy_J", f, color="C0")
        ax["ek"].set_yscale("log")
        ax["ek"].set_ylabel(f"$E_k$ [{u}]")
    if "ufr" in ax:
        ts_line(rec, ax["ufr"], run, "unbalanced_force_ratio", color="C1")
        ax["ufr"].set_yscale("log")
        ax["ufr"].set_ylabel("UFR [-]")
    if "z" in ax:
        ts_line(rec, ax["z"], run, "coordination", label="all grains", color="C2")
        if ts.has("coordination_coarse"):
            ts_line(rec, ax["z"], run, "coordination_coarse", label="coarse", color="C2", ls="--")
        ax["z"].set_ylabel("$Z$ [-]")
    if "h" in ax:
        # The change of height: H itself would need 7 digits per tick.
        h = ts["height_m"]
        row = int(np.flatnonzero(np.isfinite(h))[0])
        f, u = style.si_unit(h - h[row], "m", allowed="mµn")
        rec.line(ax["h"], ts["time_s"] * run.time_factor, (h - h[row]) * f, color="C4",
                 source=source(TS, "time_s", "height_m", run.time_factor, f, minus_row=row))
        ax["h"].set_ylabel(f"$H - H_0$ [{u}]")
        ax["h"].text(0.99, 0.05, f"$H_0$ = {h[row] * 1e3:.4g} mm", transform=ax["h"].transAxes, ha="right",
                     va="bottom", fontsize=6.5)
    finish_time(rec, run, out)


def fig_seepage_profile(run, out):
    """Numerical against analytic pressure profiles of a seepage run, read
    with plot_seepage_profile.py's reader."""
    if not (os.path.exists(run.file("profile.csv")) and os.path.exists(run.file("profile_analytic.csv"))):
        return
    from plot_seepage_profile import blocks
    num, ana = blocks(run.file("profile.csv")), blocks(run.file("profile_analytic.csv"))
    fig, axes = style.figure(1, 1, panel_height=2.6)
    rec = Record("seepage_profile", "Seepage: numerical and analytic pressure",
                 "Excess pore pressure over the height at the output times: dfmdem (profile.csv, points) "
                 "and the analytic solution (profile_analytic.csv, lines).", fig, axes[0])
    ax = axes[0, 0]
    pmax = max(max(p) for _, p in num.values())
    pf, pu = style.si_unit([pmax], "Pa", allowed="kM")
    tf, tu = style.si_unit(list(num), "s", allowed="mµn")
    zmax = max(max(z) for z, _ in num.values())
    zf, zu = style.si_unit([zmax], "m", allowed="cm")
    for i, t in enumerate(sorted(num)):
        z, p = num[t]
        rec.line(ax, np.array(p) * pf, np.array(z) * zf, label=f"$t$ = {t * tf:.3g} {tu}", ls="none",
                 marker="o", ms=2.5, color=f"C{i}",
                 source=source("profile.csv", "pressure_Pa", "z_m", pf, zf, filter={"time_s": t}))
        if t in ana:
            za, pa = ana[t]
            rec.line(ax, np.array(pa) * pf, np.array(za) * zf, color=f"C{i}", lw=0.9,
                     source=source("profile_analytic.csv", "pressure_Pa", "z_m", pf, zf, filter={"time_s": t}))
    # The front stays near the loaded top at these times: show its part.
    zs = np.concatenate([np.array(z)[np.array(p) > 1e-3 * pmax] for z, p in num.values()])
    if zs.size:
        ax.set_ylim(max(0.0, zs.min() - 0.05 * zmax) * zf, zmax * 1.005 * zf)
    ax.set_xlabel(f"excess pressure $p$ [{pu}]")
    ax.set_ylabel(f"height $z$ [{zu}]")
    ax.legend(loc="lower right", title="points: dfmdem, lines: analytic", title_fontsize=6.5)
    out.save(rec)


# In the order of plots/index.html.
TIME_FIGURES = (fig_erosion, fig_eroded_mass, fig_layers, fig_fines_profile, fig_porosity, fig_fines_displacement,
                fig_contacts, fig_strain_energy, fig_volumetric_strain, fig_wall_stress, fig_flow, fig_force_balance,
                fig_dem_state)
