#!/usr/bin/python3
"""Plots a seepage run's pressure profiles (profile.csv) against the analytic
solution (profile_analytic.csv): RUN_DIR/plots/profile.png.

Usage: /usr/bin/python3 python/plot_seepage_profile.py RUN_DIR
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def blocks(path):
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t = float(row["time_s"])
            out.setdefault(t, ([], []))
            out[t][0].append(float(row["z_m"]))
            out[t][1].append(float(row["pressure_Pa"]))
    return out


def main():
    run = sys.argv[1]
    num = blocks(os.path.join(run, "profile.csv"))
    ana = blocks(os.path.join(run, "profile_analytic.csv"))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for i, t in enumerate(sorted(num)):
        color = "C%d" % i
        z, p = num[t]
        ax.plot(p, z, "o", ms=3, color=color, label="dfmdem t = %.3g s" % t)
        za, pa = ana[t]
        ax.plot(pa, za, "-", color=color, lw=1, label="analytic t = %.3g s" % t)
    zmax = max(max(z) for z, _ in num.values())
    ax.set_ylim(zmax - 0.25 * zmax, zmax * 1.005)
    ax.set_xlabel("excess pressure p [Pa]")
    ax.set_ylabel("z from the bottom [m]")
    ax.set_title("S1 seepage: numerical vs analytic (p1 erfc)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "plots", "profile.png"), dpi=120)


if __name__ == "__main__":
    main()
