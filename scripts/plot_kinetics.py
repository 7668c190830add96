#!/usr/bin/env python3
"""kinetics.png of a reactdem batch run: Ca (and Fe) molality and pH against log time.
Usage: plot_kinetics.py OUT_DIR   (reads OUT_DIR/histories/kinetics.csv)"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "histories", "kinetics.csv"))))
t = [float(r["t_s"]) for r in rows if float(r["t_s"]) > 0]
sel = [r for r in rows if float(r["t_s"]) > 0]
fig, ax = plt.subplots(figsize=(7, 4.5))
for col, style in (("Ca_molal", "-"), ("Fe_molal", "--"), ("Mg_molal", ":")):
    if col in rows[0]:
        y = [float(r[col]) for r in sel]
        if max(y) > 1e-20:
            ax.plot(t, y, style, label=col.replace("_molal", " (mol/kgw)"))
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("time (s)")
ax.set_ylabel("dissolved (mol/kg water)")
ax2 = ax.twinx()
ax2.plot(t, [float(r["pH"]) for r in sel], "k-", lw=1, label="pH")
ax2.set_ylabel("pH")
h1, l1 = ax.get_legend_handles_labels()
h2, l2 = ax2.get_legend_handles_labels()
ax.legend(h1 + h2, l1 + l2, loc="upper left")
ax.set_title("batch kinetics")
fig.tight_layout()
fig.savefig(os.path.join(out, "kinetics.png"), dpi=120)
