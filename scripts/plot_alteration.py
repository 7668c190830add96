#!/usr/bin/python3
"""Plots a coupled alteration run (Debian python3-matplotlib).

usage: plot_alteration.py OUT_DIR    writes OUT_DIR/alteration.png from histories/alteration.csv:
strains, k0 and boundary stresses, bonds (intact, dissolved, broken) and dissolved moles vs time.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_util import read_history, save_png  # noqa: E402


def main(out):
    h = read_history(os.path.join(out, "histories", "alteration.csv"))
    if not h:
        return
    t = h["t_s"]
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    a = ax[0][0]
    for key, label in (("axial_strain", "axial"), ("lateral_strain", "lateral"), ("volumetric_strain", "volumetric")):
        a.plot(t, [100 * v for v in h[key]], label=label)
    a.set_xlabel("time (s)")
    a.set_ylabel("strain since the start (%), compression +")
    a.legend()
    a = ax[0][1]
    a.plot(t, h["k0"], "k-", label="k0")
    a.set_xlabel("time (s)")
    a.set_ylabel("k0 = sigma_h / sigma_v (-)")
    b = a.twinx()
    b.plot(t, [s / 1e6 for s in h["sigma_axial_Pa"]], "C0--", label="sigma_v")
    b.plot(t, [s / 1e6 for s in h["sigma_lateral_Pa"]], "C1--", label="sigma_h")
    b.set_ylabel("boundary stress (MPa)")
    a.legend(loc="upper left")
    b.legend(loc="lower right")
    a = ax[1][0]
    for key in ("bonds_intact", "bonds_dissolved", "bonds_broken_tension", "bonds_broken_shear", "grains_removed"):
        a.plot(t, h[key], label=key)
    a.set_xlabel("time (s)")
    a.set_ylabel("count")
    a.legend()
    a = ax[1][1]
    for key in h:
        if key.startswith("dissolved_") and key.endswith("_mol"):
            a.plot(t, h[key], label=key[len("dissolved_"):-len("_mol")])
    a.set_xlabel("time (s)")
    a.set_ylabel("dissolved (mol, cumulative)")
    a.legend()
    fig.suptitle("coupled alteration under constant boundary stress")
    fig.tight_layout()
    save_png(fig, os.path.join(out, "alteration.png"))


if __name__ == "__main__":
    main(sys.argv[1])
