#!/usr/bin/python3
"""Example 05 — reading a run directory for analysis.

What it shows: a run directory's files as tables: timeseries.csv (one row
per monitor time, units in the column names), eroded.csv (one row per
particle that left) and summary.json; the flow phase's mean Darcy velocity,
the fluid force on the grains over the seepage force dp A, and the eroded
mass over time. With pandas installed (python3-pandas, not a dfmdem
dependency) the tables are DataFrames; without it, numpy record arrays.
How to run it:  /usr/bin/python3 examples/05_read_a_run/read_run.py RUN_DIR
  (e.g. after build/dfmdem run examples/03_short_suffusion/scenario.toml --out runs/example03)
How long: instant.
"""
import json
import sys
from pathlib import Path

import numpy as np

run = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/example03")
summary = json.loads((run / "summary.json").read_text())
try:
    import pandas as pd
    ts = pd.read_csv(run / "timeseries.csv")
    eroded = pd.read_csv(run / "eroded.csv")
    col = lambda name: ts[name].to_numpy()
    n_eroded = len(eroded)
except ImportError:
    ts = np.genfromtxt(run / "timeseries.csv", delimiter=",", names=True)
    eroded = np.genfromtxt(run / "eroded.csv", delimiter=",", names=True, ndmin=1)
    col = lambda name: ts[name]
    n_eroded = eroded.size

flowing = col("seepage_force_N") > 0
t = col("time_s")
print(f"{run}: {summary['name']}, {summary['steps']} steps, {summary['sim_time'] * 1e3:.2f} ms simulated "
      f"in {summary['wall_time']:.1f} s")
if flowing.any():
    q = col("darcy_velocity_m_s")[flowing]
    share = (col("fluid_force_coarse_N") + col("fluid_force_fines_N"))[flowing] / col("seepage_force_N")[flowing]
    print(f"flow phase ({flowing.sum()} rows from t = {t[flowing][0] * 1e3:.2f} ms): Darcy velocity "
          f"{q.mean():.4f} m/s (min {q.min():.4f}, max {q.max():.4f}); fluid force on the grains "
          f"{share.mean():.3f} x dp A")
print(f"eroded: {n_eroded} particles, m_e = {summary['m_e_fines']:.4f} of the fines "
      f"({col('eroded_mass_kg')[-1] * 1e6:.3f} mg by t = {t[-1] * 1e3:.2f} ms)")
