#!/usr/bin/python3
"""Medians of a benchmarks/fluid/side_by_side.sh log, and the YADE/dfmdem ratios.
   /usr/bin/python3 benchmarks/fluid/medians.py LOG"""
import collections
import re
import statistics
import sys

KEYS = ("first_s", "resolve_s", "warm_update_s", "remesh_running_s")
runs = collections.defaultdict(lambda: collections.defaultdict(list))
case = None
for line in open(sys.argv[1]):
    m = re.match(r"# (\S+) (\S+) run", line)
    if m:
        case = f"{m.group(1)} {m.group(2)}"
        continue
    m = re.match(r"(\S+)\s+RESULT", line)
    if m and case:
        vals = dict(re.findall(r"(\w+)=([-\d.e+]+)", line))
        runs[case][m.group(1)].append({k: float(vals[k]) for k in KEYS if k in vals})
for case, tools in runs.items():
    med = {t: {k: statistics.median(r[k] for r in rs) for k in KEYS if all(k in r for r in rs)} for t, rs in tools.items()}
    print(f"{case}:")
    for t, m in med.items():
        print(f"  {t:10s} " + "  ".join(f"{k} {v:.4g}" for k, v in m.items()) + f"  (n={len(tools[t])})")
    for y, d in (("yade", "dfmdem"), ("yade-huge", "dfmdem"), ("yade", "dfmdem-4k")):
        if y in med and d in med:
            print(f"  {y}/{d}: " + "  ".join(f"{k} {med[y][k] / med[d][k]:.2f}x" for k in KEYS if k in med[y] and k in med[d]))
            # A remesh in a running simulation: YADE re-triangulates and
            # refactorizes (its warm update) where dfmdem rebuilds a mesh whose
            # vertices moved on (remesh_running_s).
            if "warm_update_s" in med[y] and "remesh_running_s" in med[d]:
                print(f"  {y} warm_update_s / {d} remesh_running_s: "
                      f"{med[y]['warm_update_s'] / med[d]['remesh_running_s']:.2f}x")
