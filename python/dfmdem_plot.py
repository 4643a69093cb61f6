#!/usr/bin/python3
"""Plots of a dfmdem run directory: reads timeseries.csv (and layers.csv, and the
contacts snapshots for rose diagrams, when
present) and writes PNGs into plots/. Usage: /usr/bin/python3 dfmdem_plot.py RUN_DIR"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for r in rows:
        for k, v in r.items():
            try:
                cols.setdefault(k, []).append(float(v))
            except (TypeError, ValueError):
                cols.setdefault(k, []).append(float("nan"))
    return cols


def label(col):
    """'kinetic_energy_J' -> 'kinetic energy [J]'."""
    units = {"_J": "J", "_m": "m", "_s": "s", "_N": "N", "_Pa": "Pa", "_kg": "kg", "_m2": "m²",
             "_m3_s": "m³/s", "_m_s": "m/s"}
    for suffix, unit in sorted(units.items(), key=lambda kv: -len(kv[0])):
        if col.endswith(suffix):
            return f"{col[:-len(suffix)].replace('_', ' ')} [{unit}]"
    return col.replace("_", " ") + " [-]"


def main(run_dir):
    ts_path = os.path.join(run_dir, "timeseries.csv")
    if not os.path.exists(ts_path):
        sys.exit(f"{ts_path} not found")
    ts = read_csv(ts_path)
    out = os.path.join(run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    t = ts["time_s"]
    wanted = [c for c in ("kinetic_energy_J", "contacts", "coordination", "unbalanced_force_ratio", "height_m",
                          "strain_energy_n_J", "anisotropy", "base_force_N", "eroded_mass_kg", "m_e_fines",
                          "m_e_total", "dp_Pa", "darcy_velocity_m_s", "permeability_m2", "porosity_mean_cell")
              if c in ts]
    n = len(wanted)
    cols = 3
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    for ax, c in zip(axes.flat, wanted):
        y = ts[c]
        positive = [v for v in y if v == v and v > 0]
        ax.plot(t, y, lw=1.2)
        if c in ("kinetic_energy_J", "unbalanced_force_ratio") and positive:
            ax.set_yscale("log")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(label(c))
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "timeseries.png"), dpi=110)
    plt.close(fig)

    layers_path = os.path.join(run_dir, "layers.csv")
    if os.path.exists(layers_path):
        ly = read_csv(layers_path)
        fig, ax = plt.subplots(figsize=(6, 4))
        for k in sorted(set(int(v) for v in ly["layer"])):
            tt = [a for a, b in zip(ly["time_s"], ly["layer"]) if int(b) == k]
            ss = [a for a, b in zip(ly["fines_share"], ly["layer"]) if int(b) == k]
            z0 = next((a for a, b in zip(ly.get("z_min_m", []), ly["layer"]) if int(b) == k), None)
            z1 = next((a for a, b in zip(ly.get("z_max_m", []), ly["layer"]) if int(b) == k), None)
            where = f" (z {1e3 * z0:.3g}-{1e3 * z1:.3g} mm)" if z0 is not None and z1 is not None else ""
            ax.plot(tt, ss, label=f"layer {k}{where}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("fines share [-]")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "layers.png"), dpi=110)
        plt.close(fig)
    rose(run_dir, out)
    print(f"plots in {out}")


def rose(run_dir, out):
    """Contact-normal rose diagrams (all and strong contacts) of the first and
    last contacts snapshot: the angle of each particle-particle normal from
    the vertical, in the x-z plane. Needs python3-vtk9; skipped without it."""
    import glob
    files = sorted(glob.glob(os.path.join(run_dir, "vtk", "contacts_*.vtu")))
    if not files:
        return
    try:
        import math
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
        from vtkmodules.util.numpy_support import vtk_to_numpy
    except ImportError:
        return
    import numpy as np
    fig, axes = plt.subplots(1, 2, subplot_kw={"projection": "polar"}, figsize=(8, 4))
    for ax, f, title in zip(axes, (files[0], files[-1]), ("first snapshot", "last snapshot")):
        r = vtkXMLUnstructuredGridReader()
        r.SetFileName(f)
        r.Update()
        g = r.GetOutput()
        if g.GetNumberOfCells() == 0:
            ax.set_title(f"{title}: no contacts")
            continue
        pts = vtk_to_numpy(g.GetPoints().GetData())
        conn = vtk_to_numpy(g.GetCells().GetConnectivityArray()).reshape(-1, 2)
        kind = vtk_to_numpy(g.GetCellData().GetArray("type"))
        strong = vtk_to_numpy(g.GetCellData().GetArray("strong"))
        d = pts[conn[:, 1]] - pts[conn[:, 0]]
        keep = kind < 3  # particle pairs only
        theta = np.arctan2(d[keep, 0], d[keep, 2]) % math.pi  # from +z, in the x-z plane, folded
        theta = np.concatenate([theta, theta + math.pi])
        bins = np.linspace(0, 2 * math.pi, 37)
        h_all, _ = np.histogram(theta, bins)
        s_theta = np.arctan2(d[keep & (strong > 0), 0], d[keep & (strong > 0), 2]) % math.pi
        h_str, _ = np.histogram(np.concatenate([s_theta, s_theta + math.pi]), bins)
        width = bins[1] - bins[0]
        ax.bar(bins[:-1], h_all / max(1, h_all.sum()), width=width, align="edge", alpha=0.5, label="all")
        ax.bar(bins[:-1], h_str / max(1, h_str.sum()), width=width, align="edge", alpha=0.6, label="strong")
        ax.set_theta_zero_location("N")
        ax.set_title(f"{title}: {int(keep.sum())} contacts", fontsize=9)
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(-0.25, 1.12))
    fig.suptitle("contact-normal orientation (x-z plane, 0 = vertical)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "rose.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
