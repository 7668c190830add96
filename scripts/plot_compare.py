#!/usr/bin/python3
"""Overlays the alteration histories of a `reactdem compare` folder (Debian python3-matplotlib).

usage: plot_compare.py DIR    reads DIR/compare.json and each run's histories/alteration.csv;
writes DIR/compare.png: axial strain, k0, bonds intact and dissolved moles against time.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_util import read_history, save_png  # noqa: E402


def main(out):
    runs = json.load(open(os.path.join(out, "compare.json")))["scenarios"]
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    for r in runs:
        h = read_history(os.path.join(r["out"], "histories", "alteration.csv"))
        if not h:
            continue
        label = os.path.basename(r["scenario"])
        t = h["t_s"]
        ax[0][0].plot(t, [100 * v for v in h["axial_strain"]], label=label)
        ax[0][1].plot(t, h["k0"], label=label)
        ax[1][0].plot(t, h["bonds_intact"], label=label)
        for key in h:
            if key.startswith("dissolved_") and key.endswith("_mol"):
                ax[1][1].plot(t, h[key], label=f"{label}: {key[len('dissolved_'):-len('_mol')]}")
    for a, y in zip((ax[0][0], ax[0][1], ax[1][0], ax[1][1]),
                    ("axial strain (%), compression +", "k0 = sigma_h / sigma_v (-)", "bonds intact", "dissolved (mol)")):
        a.set_xlabel("time (s)")
        a.set_ylabel(y)
        a.legend(fontsize=8)
    fig.suptitle("alteration scenarios compared")
    fig.tight_layout()
    save_png(fig, os.path.join(out, "compare.png"))


if __name__ == "__main__":
    main(sys.argv[1])
