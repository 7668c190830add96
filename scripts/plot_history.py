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
    """Four panels of a triaxial series: q with the peak and the E50 secant of every test, volumetric
    strain, broken bonds by cause, and the Mohr circles at peak with the fitted Mohr-Coulomb envelope
    (summary.json `triaxial`, `mohr_coulomb`)."""
    import json
    import math

    hdir = os.path.join(out, "histories")
    names = sorted(n for n in os.listdir(hdir) if n.startswith("triaxial_") and n.endswith(".csv"))
    if not names:
        return
    tests = {}
    summary = {}
    spath = os.path.join(out, "summary.json")
    if os.path.exists(spath):
        with open(spath) as f:
            summary = json.load(f)
        tests = {t["history"]: t for t in summary.get("triaxial", []) if isinstance(t, dict)}
    fig, ax = plt.subplots(2, 2, figsize=(12, 8.5))
    (aq, av), (ab, am) = ax
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    ordered = sorted(names, key=lambda n: float(n[len("triaxial_"):-len("MPa.csv")]))
    for k, n in enumerate(ordered):
        h = read(os.path.join(hdir, n))
        name = n[:-len(".csv")]
        c = colours[k % len(colours)]
        label = "sigma_3 = " + name[len("triaxial_"):]
        ea = [100 * e for e in h["axial_strain"]]
        aq.plot(ea, [q / 1e6 for q in h["deviatoric_stress_Pa"]], color=c, label=label)
        av.plot(ea, [100 * e for e in h["volumetric_strain"]], color=c, label=label)
        ab.plot(ea, h["bonds_broken_tension"], color=c, label=label + " tension")
        ab.plot(ea, h["bonds_broken_shear"], "--", color=c, label=label + " shear")
        t = tests.get(name)
        if t:
            qp, ep = t["peak_deviatoric_stress_Pa"] / 1e6, 100 * t["axial_strain_at_peak"]
            aq.plot([ep], [qp], "o", color=c, mfc="none", ms=8)
            e50 = t["young_modulus_Pa"]
            if e50 > 0:  # the E50 secant, q = E50 * strain, up to the peak stress
                aq.plot([0, 100 * qp * 1e6 / e50], [0, qp], ":", color=c, lw=1)
            s3 = t["confining_stress_Pa"] / 1e6
            s1 = s3 + qp
            centre, radius = 0.5 * (s1 + s3), 0.5 * (s1 - s3)
            th = [math.pi * i / 90 for i in range(91)]
            am.plot([centre + radius * math.cos(x) for x in th], [radius * math.sin(x) for x in th], color=c, label=label)
    aq.plot([], [], "ko", mfc="none", label="peak")
    aq.plot([], [], "k:", label="E50 secant")
    aq.set_xlabel("axial strain (%)")
    aq.set_ylabel("deviatoric stress q (MPa)")
    av.set_xlabel("axial strain (%)")
    av.set_ylabel("volumetric strain (%), compaction +")
    ab.set_xlabel("axial strain (%)")
    ab.set_ylabel("broken bonds (solid tension, dashed shear)")
    mc = summary.get("mohr_coulomb")
    if mc and tests:
        smax = max(t["confining_stress_Pa"] + t["peak_deviatoric_stress_Pa"] for t in tests.values()) / 1e6
        phi = math.radians(mc["friction_angle_deg"])
        coh = mc["cohesion_Pa"] / 1e6
        xs = [0, smax * 1.05]
        am.plot(xs, [coh + x * math.tan(phi) for x in xs], "k--",
                label=f"envelope: c = {coh:.2f} MPa, phi = {mc['friction_angle_deg']:.1f} deg")
    am.set_xlabel("normal stress sigma (MPa)")
    am.set_ylabel("shear stress tau (MPa)")
    am.set_aspect("equal", adjustable="datalim")
    am.set_title("Mohr circles at peak")
    for a in (aq, av, am):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ab.grid(alpha=0.3)
    ab.legend(fontsize=7, ncol=2)
    title = summary.get("title") or ""
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    tmp = os.path.join(out, "triaxial.png.tmp")
    fig.savefig(tmp, dpi=110, format="png")
    os.replace(tmp, os.path.join(out, "triaxial.png"))


if __name__ == "__main__":
    if os.path.exists(os.path.join(sys.argv[1], "histories", "compression.csv")):
        plot_compression(sys.argv[1])
    plot_triaxial(sys.argv[1])
