#!/usr/bin/env python3
"""Plots the stress profile of a specimen (`dfmdem specimen ... --out DIR`):
vertical and lateral stress from the contact forces per slice of the height,
against the geostatic stress of the (buoyant) weight above each slice.

    /usr/bin/python3 scripts/plot_stress_profile.py DIR/summary.json OUT.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        s = json.load(f)
    z = [1e3 * v for v in s["stress_profile_z_m"]]
    fig, ax = plt.subplots(figsize=(4.5, 5))
    ax.plot(s["stress_profile_geostatic_Pa"], z, "k--", label="geostatic (buoyant weight above)")
    ax.plot(s["stress_profile_vertical_Pa"], z, "o-", label="vertical, from contacts")
    ax.plot(s["stress_profile_lateral_Pa"], z, "s-", label="lateral, from contacts")
    ax.set_xlabel("stress [Pa]")
    ax.set_ylabel("height above the base [mm]")
    ax.set_title(f"{s['name']}: at rest on its plate", fontsize=10)
    ax.set_xlim(left=0)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
