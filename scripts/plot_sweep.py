#!/usr/bin/python3
"""Plots a reactdem sweep (OUT/sweep.json): every recorded property against each parameter
(DEM: peak strength, E50, BIp per test; batch chemistry: t50, t99, amount dissolved, final pH).

usage: plot_sweep.py OUT_DIR     writes OUT_DIR/sweep_<param>.png
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCALE = {"peak_q_Pa_": (1e-6, "peak q (MPa)"), "E50_Pa_": (1e-9, "E50 (GPa)"), "cohesion_Pa": (1e-6, "cohesion (MPa)")}


def number(v):
    return v if isinstance(v, (int, float)) and v is not None and not math.isnan(v) else None


def main(out):
    rep = json.load(open(os.path.join(out, "sweep.json")))
    rows = [r for r in rep["rows"] if r["ok"]]
    keys = [p["key"] for p in rep["params"]]
    props = [k for k in (rows[0] if rows else {}) if k not in keys and k not in ("run", "ok", "overrides", "error")]
    for key in keys:
        sel = [r for r in rows if rep["mode"] == "grid" or any(o.startswith(key + "=") for o in r["overrides"])]
        if not sel:
            continue
        # x: the parameter's value, or its label when it is not a number (a preset, a convention)
        labels = [next((o.split("=", 1)[1] for o in r["overrides"] if o.startswith(key + "=")), "scenario") for r in sel]
        numeric = all(number(r.get(key)) is not None for r in sel)
        xs = [r[key] for r in sel] if numeric else list(range(len(sel)))
        order = sorted(range(len(sel)), key=lambda i: xs[i])
        n = len(props)
        cols = min(n, 4)
        nrows = (n + cols - 1) // cols
        fig, axes = plt.subplots(nrows, cols, figsize=(3.4 * cols, 3.0 * nrows), squeeze=False)
        for a, prop in zip([a for row in axes for a in row], props):
            scale, lab = next(((s, l.replace(" (", f" {prop[len(p):]} (")) for p, (s, l) in SCALE.items() if prop.startswith(p)), (1.0, prop))
            ys = [number(sel[i].get(prop)) for i in order]
            a.plot([xs[i] for i in order], [y * scale if y is not None else float("nan") for y in ys], "o-")
            a.set_ylabel(lab, fontsize=8)
            a.set_xlabel(key, fontsize=8)
            if not numeric:
                a.set_xticks([xs[i] for i in order])
                a.set_xticklabels([labels[i] for i in order], rotation=20, fontsize=7)
            a.grid(alpha=0.3)
        for a in [a for row in axes for a in row][n:]:
            a.axis("off")
        fig.tight_layout()
        name = os.path.join(out, "sweep_" + key.replace(".", "_").replace("[", "_").replace("]", "") + ".png")
        fig.savefig(name + ".tmp", dpi=100, format="png")
        os.replace(name + ".tmp", name)


if __name__ == "__main__":
    main(sys.argv[1])
