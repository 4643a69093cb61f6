#!/usr/bin/python3
"""Example 04 — a suffusion run driven from Python, the gradient raised from a callback.

What it shows: dfmdem.Simulation on the embedded default scenario; a
callback every 2,500 DEM steps (0.25 ms) that reads the latest monitors and
raises the hydraulic gradient by 1 whenever the Darcy velocity has settled
(changed by less than 5 % since the last call), up to i = 10; at the end,
the gradient and Darcy velocity history as numpy arrays, and the run
directory with its summary.json, timeseries.csv and ParaView files.
How to run it:  PYTHONPATH=build/python /usr/bin/python3 examples/04_python_gradient/run.py [--duration "10 ms"] [--out DIR]
How long: about 20 s on one core for 10 ms; ctest runs 1 ms of it.
"""
import argparse

import numpy as np

import dfmdem

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--duration", default="10 ms", help='simulated time, e.g. "10 ms"')
parser.add_argument("--out", default=None, help="run directory (default: a new temporary one)")
args = parser.parse_args()

sim = dfmdem.Simulation(overrides={"run.duration": args.duration, "run.plots": False}, out=args.out,
                       overwrite=True)  # repeatable: clears its own earlier run in --out
last = {"q": None}


def raise_when_steady(s):
    m = s.monitors()
    if len(m["time_s"]) == 0 or m["gradient"][-1] == 0:  # still water before the flow starts
        return
    q = m["darcy_velocity_m_s"][-1]
    if last["q"] is not None and abs(q - last["q"]) < 0.05 * abs(last["q"]) and s.gradient < 10:
        s.gradient = s.gradient + 1
        print(f"t = {s.time * 1e3:.2f} ms: q = {q:.4f} m/s steady, i -> {s.gradient:g}")
    last["q"] = q


sim.run(every=2500, callback=raise_when_steady)
outcome = sim.finish()
m = sim.monitors()
i, q = np.asarray(m["gradient"]), np.asarray(m["darcy_velocity_m_s"])
print(f"{len(i)} monitor rows; final i = {i[-1]:g}, Darcy velocity {q[-1]:.4f} m/s; "
      f"m_e = {outcome['m_e_fines']:.4f} of the fines; results in {sim.out_dir}")
