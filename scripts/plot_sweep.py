#!/usr/bin/python3
"""Plots a reactdem sweep (OUT/sweep.json): every recorded property against each parameter
(DEM: peak strength, E50, BIp, Poisson ratio per test, the Mohr-Coulomb fit; batch chemistry:
t50, t99, amount dissolved, final pH). Labels in words with units; every point shown (a failed
point as a red x at the foot of the panel); the baseline (the scenario itself) marked; the
parameter in the unit the user gave it in.

usage: plot_sweep.py OUT_DIR     writes OUT_DIR/sweep_<param>.png
"""
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(v):
    return v if isinstance(v, (int, float)) and v is not None and not math.isnan(v) else None


def describe(prop):
    """(scale, label in words with unit) of a sweep column."""
    m = re.match(r"(peak_q_Pa|E50_Pa|BIp|poisson)_sigma3_(.+)MPa$", prop)
    if m:
        what, s3 = m.groups()
        words = {"peak_q_Pa": (1e-6, "peak deviatoric stress (MPa)"), "E50_Pa": (1e-9, "E50 (GPa)"),
                 "BIp": (1.0, "brittleness index BIp (-)"), "poisson": (1.0, "Poisson ratio (-)")}[what]
        return words[0], f"{words[1]}\nat sigma_3 = {s3} MPa"
    fixed = {"cohesion_Pa": (1e-6, "cohesion (MPa)"), "friction_angle_deg": (1.0, "friction angle (deg)"),
             "final_pH": (1.0, "final pH (-)")}
    if prop in fixed:
        return fixed[prop]
    m = re.match(r"(t50|t99)_(.+)_s$", prop)
    if m:
        return 1.0, f"{m.group(1)} of {m.group(2)} (s)"
    m = re.match(r"dissolved_(.+)_mol$", prop)
    if m:
        return 1.0, f"{m.group(1)} dissolved (mol)"
    return 1.0, prop


def user_unit(key, rows):
    """(factor, unit) to show a parameter as the user gave it ('5 MPa' -> 1e6, 'MPa'), else (1, '')."""
    for r in rows:
        for o in r["overrides"]:
            if o.startswith(key + "="):
                m = re.match(r"\s*([-+0-9.eE]+)\s*([^\s\d].*)$", o.split("=", 1)[1])
                si = number(r.get(key))
                if m and si is not None and float(m.group(1)) != 0.0:
                    return si / float(m.group(1)), m.group(2).strip()
    return 1.0, ""


def main(out):
    rep = json.load(open(os.path.join(out, "sweep.json")))
    rows = rep["rows"]
    keys = [p["key"] for p in rep["params"]]
    skip = set(keys) | {"run", "ok", "overrides", "error", "baseline"}
    good = [r for r in rows if r["ok"]]
    props = [k for k in (good[0] if good else {}) if k not in skip]
    for key in keys:
        # One at a time: the points that move this key, and the baseline (the scenario itself).
        sel = [r for r in rows if rep["mode"] == "grid" or r.get("baseline")
               or any(o.startswith(key + "=") for o in r["overrides"])]
        if not sel or not props:
            continue
        factor, unit = user_unit(key, sel)
        labels = [next((o.split("=", 1)[1] for o in r["overrides"] if o.startswith(key + "=")), "scenario") for r in sel]
        numeric = all(number(r.get(key)) is not None for r in sel)
        xs = [r[key] / factor for r in sel] if numeric else list(range(len(sel)))
        order = sorted(range(len(sel)), key=lambda i: xs[i])
        n = len(props)
        cols = min(n, 4)
        nrows = (n + cols - 1) // cols
        fig, axes = plt.subplots(nrows, cols, figsize=(3.6 * cols, 3.2 * nrows), squeeze=False)
        for a, prop in zip([a for row in axes for a in row], props):
            scale, lab = describe(prop)
            pts = [(xs[i], number(sel[i].get(prop)), sel[i]) for i in order]
            ok = [(x, y * scale) for x, y, r in pts if r["ok"] and y is not None]
            a.plot([p[0] for p in ok], [p[1] for p in ok], "o-", ms=4)
            base = [(x, y * scale) for x, y, r in pts if r.get("baseline") and y is not None]
            if base:
                a.plot([base[0][0]], [base[0][1]], "*", color="tab:orange", ms=12, label="baseline (the scenario)")
            failed = [x for x, y, r in pts if not r["ok"] or y is None]
            if failed:
                lo = min((p[1] for p in ok), default=0.0)
                a.plot(failed, [lo] * len(failed), "rx", ms=8, label="failed or no value")
            a.set_ylabel(lab, fontsize=8)
            a.set_xlabel(f"{key} ({unit})" if unit else key, fontsize=8)
            if not numeric:
                a.set_xticks([xs[i] for i in order])
                a.set_xticklabels([labels[i] for i in order], rotation=20, fontsize=7)
            a.grid(alpha=0.3)
        handles, labs = [], []
        for a in [a for row in axes for a in row]:
            for h, l in zip(*a.get_legend_handles_labels()):
                if l not in labs:
                    handles.append(h)
                    labs.append(l)
        for a in [a for row in axes for a in row][n:]:
            a.axis("off")
        if handles:
            fig.legend(handles, labs, loc="lower right", fontsize=8)
        fig.suptitle(f"sweep of {key}", fontsize=10)
        fig.tight_layout()
        name = os.path.join(out, "sweep_" + key.replace(".", "_").replace("[", "_").replace("]", "") + ".png")
        fig.savefig(name + ".tmp", dpi=100, format="png")
        os.replace(name + ".tmp", name)


if __name__ == "__main__":
    main(sys.argv[1])
