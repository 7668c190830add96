#!/usr/bin/env python3
"""effluent.png of a reactdem transport run: effluent Ca (and Fe) molality and pH against pore volumes.
Usage: plot_effluent.py OUT_DIR   (reads OUT_DIR/histories/effluent.csv)"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "histories", "effluent.csv"))))
pv = [float(r["pore_volumes"]) for r in rows]
fig, ax = plt.subplots(figsize=(7, 4.5))
for col, style in (("Ca_molal", "-"), ("Fe_molal", "--"), ("Mg_molal", ":")):
    if col in rows[0]:
        y = [float(r[col]) for r in rows]
        if max(y) > 1e-20:
            ax.plot(pv, y, style, label=col.replace("_molal", " (mol/kgw)"))
ax.set_xlabel("pore volumes injected")
ax.set_ylabel("effluent (mol/kg water)")
ax2 = ax.twinx()
ax2.plot(pv, [float(r["pH"]) for r in rows], "k-", lw=1, label="pH")
ax2.set_ylabel("pH")
h1, l1 = ax.get_legend_handles_labels()
h2, l2 = ax2.get_legend_handles_labels()
ax.legend(h1 + h2, l1 + l2, loc="center right")
ax.set_title("effluent of the column")
fig.tight_layout()
tmp = os.path.join(out, "effluent.png.tmp.png")
fig.savefig(tmp, dpi=120)
os.replace(tmp, os.path.join(out, "effluent.png"))
