#!/usr/bin/python3
# Usage: /usr/bin/python3 benchmarks/fluid/make_s4_proxy.py  (writes /tmp/s4/s4.txt; mkdir -p /tmp/s4 first)
# Synthetic S4-sized packing (random sequential addition, no overlaps): cylinder
# D = 25 mm, H = 50 mm; coarse d in [4, 5] mm; fines d = 0.8 mm at 25 % of the mass.
import numpy as np
rng = np.random.default_rng(4)
R, H = 0.0125, 0.05
coarse = []
def free(p, r, pts, rs):
    if not pts: return True
    d = np.linalg.norm(np.array(pts) - p, axis=1)
    return np.all(d >= np.array(rs) + r)
pts, rs = [], []
tries = 0
while len(pts) < 230 and tries < 200000:
    tries += 1
    r = rng.uniform(0.002, 0.0025)
    rho = (R - r) * np.sqrt(rng.uniform()); t = rng.uniform(0, 2*np.pi)
    p = np.array([R + rho*np.cos(t), R + rho*np.sin(t), rng.uniform(r, H - r)])
    if free(p, r, pts, rs): pts.append(p); rs.append(r)
nc = len(pts)
vc = sum(4/3*np.pi*r**3 for r in rs)
rf = 0.0004
nf_target = int(vc / 3 / (4/3*np.pi*rf**3))
cp, cr = np.array(pts), np.array(rs)
# fines: grid hashing for fines-fines checks
cell = 2*rf
grid = {}
fines = []
tries = 0
while len(fines) < nf_target and tries < 3000000:
    tries += 1
    rho = (R - rf) * np.sqrt(rng.uniform()); t = rng.uniform(0, 2*np.pi)
    p = np.array([R + rho*np.cos(t), R + rho*np.sin(t), rng.uniform(rf, H - rf)])
    if np.any(np.linalg.norm(cp - p, axis=1) < cr + rf): continue
    k = tuple((p // cell).astype(int))
    ok = True
    for i in (-1, 0, 1):
        for j in (-1, 0, 1):
            for l in (-1, 0, 1):
                for q in grid.get((k[0]+i, k[1]+j, k[2]+l), ()):
                    if np.sum((q - p)**2) < (2*rf)**2: ok = False; break
                if not ok: break
            if not ok: break
        if not ok: break
    if ok:
        fines.append(p); grid.setdefault(k, []).append(p)
with open("/tmp/s4/s4.txt", "w") as f:
    f.write("# synthetic S4-sized packing: %d coarse, %d fines (target %d)\n" % (nc, len(fines), nf_target))
    for p, r in zip(pts, rs): f.write("%.9e %.9e %.9e %.9e\n" % (p[0], p[1], p[2], r))
    for p in fines: f.write("%.9e %.9e %.9e %.9e\n" % (p[0], p[1], p[2], rf))
print(nc, len(fines), nf_target)
