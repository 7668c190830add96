#!/usr/bin/python3
"""Plots a reactdem sweep (OUT/sweep.json): peak strength, E50 and BIp against each parameter.

usage: plot_sweep.py OUT_DIR     writes OUT_DIR/sweep_<param>.png (one-at-a-time sweeps)
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out):
    rep = json.load(open(os.path.join(out, "sweep.json")))
    rows = rep["rows"]
    ntests = sum(1 for k in rows[0] if k.startswith("peak_q_Pa_"))
    for p in rep["params"]:
        key = p["key"]
        # rows where only this parameter was set (one at a time), or every row (grid)
        sel = [r for r in rows if r["ok"] and (rep["mode"] == "grid" or any(o.startswith(key + "=") for o in r["overrides"]))]
        sel.sort(key=lambda r: r[key])
        if not sel:
            continue
        fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
        for k in range(ntests):
            xs = [r[key] for r in sel]
            for a, col, scale, lab in ((ax[0], "peak_q_Pa_", 1e-6, "peak q (MPa)"), (ax[1], "E50_Pa_", 1e-9, "E50 (GPa)"),
                                       (ax[2], "BIp_", 1.0, "BIp")):
                ys = [r[col + str(k)] * scale if r[col + str(k)] is not None and not math.isnan(r[col + str(k)]) else float("nan") for r in sel]
                a.plot(xs, ys, "o-", label=f"test {k}")
                a.set_xlabel(key)
                a.set_ylabel(lab)
        for a in ax:
            a.grid(alpha=0.3)
            a.legend()
        fig.tight_layout()
        name = os.path.join(out, "sweep_" + key.replace(".", "_") + ".png")
        fig.savefig(name + ".tmp", dpi=100, format="png")
        os.replace(name + ".tmp", name)


if __name__ == "__main__":
    main(sys.argv[1])
