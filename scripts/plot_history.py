#!/usr/bin/python3
"""Plots the curves a person looks at from a reactdem output folder (Debian python3-matplotlib).

usage: plot_history.py OUT_DIR      writes OUT_DIR/compression.png from histories/compression.csv
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def plot_compression(out):
    h = read(os.path.join(out, "histories", "compression.csv"))
    if not h:
        return
    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
    ea = [100 * e for e in h["axial_strain"]]
    ax[0].plot(ea, [q / 1e6 for q in h["deviatoric_stress_Pa"]], label="walls")
    ax[0].plot(ea, [(a - b) / 1e6 for a, b in zip(h["love_zz_Pa"], h["lateral_stress_Pa"])], "--", label="Love-Weber zz - lateral")
    ax[0].set_xlabel("axial strain (%)")
    ax[0].set_ylabel("deviatoric stress (MPa)")
    ax[0].legend()
    ax[1].plot(ea, [100 * e for e in h["volumetric_strain"]])
    ax[1].set_xlabel("axial strain (%)")
    ax[1].set_ylabel("volumetric strain (%), compaction +")
    ax[2].plot(ea, h["bonds_broken_tension"], label="tension")
    ax[2].plot(ea, h["bonds_broken_shear"], label="shear")
    ax[2].set_xlabel("axial strain (%)")
    ax[2].set_ylabel("broken bonds")
    ax[2].legend()
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    tmp = os.path.join(out, "compression.png.tmp")
    fig.savefig(tmp, dpi=110, format="png")
    os.replace(tmp, os.path.join(out, "compression.png"))


def plot_triaxial(out):
    hdir = os.path.join(out, "histories")
    names = sorted(n for n in os.listdir(hdir) if n.startswith("triaxial_") and n.endswith(".csv"))
    if not names:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for n in sorted(names, key=lambda n: float(n[len("triaxial_"):-len("MPa.csv")])):
        h = read(os.path.join(hdir, n))
        label = "sigma_3 = " + n[len("triaxial_"):-len(".csv")]
        ea = [100 * e for e in h["axial_strain"]]
        ax[0].plot(ea, [q / 1e6 for q in h["deviatoric_stress_Pa"]], label=label)
        ax[1].plot(ea, [100 * e for e in h["volumetric_strain"]], label=label)
    ax[0].set_xlabel("axial strain (%)")
    ax[0].set_ylabel("deviatoric stress (MPa)")
    ax[1].set_xlabel("axial strain (%)")
    ax[1].set_ylabel("volumetric strain (%), compaction +")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend()
    fig.tight_layout()
    tmp = os.path.join(out, "triaxial.png.tmp")
    fig.savefig(tmp, dpi=110, format="png")
    os.replace(tmp, os.path.join(out, "triaxial.png"))


if __name__ == "__main__":
    if os.path.exists(os.path.join(sys.argv[1], "histories", "compression.csv")):
        plot_compression(sys.argv[1])
    plot_triaxial(sys.argv[1])
